// SPDX-License-Identifier: MIT
#include "eval/assignment.hpp"

#include <algorithm>
#include <limits>

namespace mocapseg {

// ---------------------------------------------------------------------------------------------
// Hungarian algorithm (shortest augmenting paths with row and column potentials) for rows <= cols,
// every row assigned: O(rows^2 cols), so a few predicted labels against thousands of true ones stay
// cheap. Indices are 1-based inside; column 0 is the virtual start of each augmenting path.

namespace {

std::vector<Eigen::Index> assign_every_row(const CountMatrix& cost) {
    const Eigen::Index rows = cost.rows();
    const Eigen::Index cols = cost.cols();
    const long infinity = std::numeric_limits<long>::max() / 4;
    const auto row_size = static_cast<std::size_t>(rows + 1);
    const auto col_size = static_cast<std::size_t>(cols + 1);
    std::vector<long> row_potential(row_size, 0), col_potential(col_size, 0);
    std::vector<Eigen::Index> row_of_col(col_size, 0), previous_col(col_size, 0);
    std::vector<long> slack(col_size);
    std::vector<bool> visited(col_size);
    for (Eigen::Index i = 1; i <= rows; ++i) {
        row_of_col[0] = i;
        Eigen::Index col = 0;
        std::fill(slack.begin(), slack.end(), infinity);
        std::fill(visited.begin(), visited.end(), false);
        do {  // grow the tree of tight edges until it reaches a free column
            visited[static_cast<std::size_t>(col)] = true;
            const Eigen::Index row = row_of_col[static_cast<std::size_t>(col)];
            long delta = infinity;
            Eigen::Index next_col = 0;
            for (Eigen::Index j = 1; j <= cols; ++j) {
                const auto js = static_cast<std::size_t>(j);
                if (visited[js]) continue;
                const long reduced = cost(row - 1, j - 1) - row_potential[static_cast<std::size_t>(row)] - col_potential[js];
                if (reduced < slack[js]) {
                    slack[js] = reduced;
                    previous_col[js] = col;
                }
                if (slack[js] < delta) {
                    delta = slack[js];
                    next_col = j;
                }
            }
            for (Eigen::Index j = 0; j <= cols; ++j) {
                const auto js = static_cast<std::size_t>(j);
                if (visited[js]) {
                    row_potential[static_cast<std::size_t>(row_of_col[js])] += delta;
                    col_potential[js] -= delta;
                } else {
                    slack[js] -= delta;
                }
            }
            col = next_col;
        } while (row_of_col[static_cast<std::size_t>(col)] != 0);
        do {  // flip the augmenting path back to its start
            const Eigen::Index back = previous_col[static_cast<std::size_t>(col)];
            row_of_col[static_cast<std::size_t>(col)] = row_of_col[static_cast<std::size_t>(back)];
            col = back;
        } while (col != 0);
    }
    std::vector<Eigen::Index> assignment(static_cast<std::size_t>(rows), -1);
    for (Eigen::Index j = 1; j <= cols; ++j)
        if (const Eigen::Index row = row_of_col[static_cast<std::size_t>(j)]; row > 0)
            assignment[static_cast<std::size_t>(row - 1)] = j - 1;
    return assignment;
}

}  // namespace

std::vector<Eigen::Index> min_cost_assignment(const CountMatrix& cost) {
    if (cost.rows() <= cost.cols()) return assign_every_row(cost);
    // More rows than columns: assign every column to a row instead.
    const std::vector<Eigen::Index> row_of_col = assign_every_row(cost.transpose());
    std::vector<Eigen::Index> assignment(static_cast<std::size_t>(cost.rows()), -1);
    for (std::size_t j = 0; j < row_of_col.size(); ++j) assignment[static_cast<std::size_t>(row_of_col[j])] = static_cast<Eigen::Index>(j);
    return assignment;
}

std::vector<Eigen::Index> max_weight_assignment(const CountMatrix& weight) {
    // Every assignment of a rectangular matrix pairs min(rows, cols) real cells, so subtracting
    // from the largest weight turns the maximum into a minimum without changing the optimum.
    const long largest = weight.size() > 0 ? weight.maxCoeff() : 0;
    return min_cost_assignment((CountMatrix::Constant(weight.rows(), weight.cols(), largest) - weight).eval());
}

}  // namespace mocapseg
