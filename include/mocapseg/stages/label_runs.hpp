// SPDX-License-Identifier: MIT
#pragma once
// Runs of equal labels: how a per-clip label sequence becomes segments. The paper's filters
// (stages/filters.hpp), its cut count (stages/cut_count.hpp), the pipeline and the report all speak
// in runs.
//
//   std::vector<mocapseg::LabelRun> runs = mocapseg::label_runs({4, 4, 7, 7, 7});
//   // runs[1].first == 2, runs[1].size == 3, runs[1].label == 7
#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// A run of equal labels: clips [first, first + size).
struct LabelRun {
    Eigen::Index first = 0;
    Eigen::Index size = 0;
    int label = 0;
};

/// The maximal runs of equal labels, in order.
std::vector<LabelRun> label_runs(const std::vector<int>& labels);

}  // namespace mocapseg
