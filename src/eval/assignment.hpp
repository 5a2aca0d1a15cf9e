// SPDX-License-Identifier: MIT
#pragma once
// Private to src/ (and its tests): optimal one-to-one assignment, for frame accuracy.
#include <Eigen/Core>

#include <vector>

namespace mocapseg {

using CountMatrix = Eigen::Matrix<long, Eigen::Dynamic, Eigen::Dynamic>;

/// Hungarian algorithm, O(min^2 max) for a min x max matrix: for each row the column assigned to it
/// (-1 when there are more rows than columns and the row is left out) so that the summed cost of
/// the min(rows, cols) pairs is smallest.
std::vector<Eigen::Index> min_cost_assignment(const CountMatrix& cost);
/// The same maximising the summed weight.
std::vector<Eigen::Index> max_weight_assignment(const CountMatrix& weight);

}  // namespace mocapseg
