#include "eval/assignment.hpp"

#include <algorithm>
#include <limits>

namespace mocapseg {

// ---------------------------------------------------------------------------------------------
// Hungarian algorithm (shortest augmenting paths with row and column potentials) on the matrix
// padded to square with zeros. Indices are 1-based inside; column 0 is the virtual start of each
// augmenting path.

std::vector<Eigen::Index> min_cost_assignment(const CountMatrix& cost) {
    const Eigen::Index rows = cost.rows();
    const Eigen::Index cols = cost.cols();
    const Eigen::Index n = std::max(rows, cols);
    const auto padded = [&](Eigen::Index i, Eigen::Index j) {
        return i <= rows && j <= cols ? cost(i - 1, j - 1) : 0L;
    };
    const long infinity = std::numeric_limits<long>::max() / 4;
    const auto size = static_cast<std::size_t>(n + 1);
    std::vector<long> row_potential(size, 0), col_potential(size, 0);
    std::vector<Eigen::Index> row_of_col(size, 0), previous_col(size, 0);
    for (Eigen::Index i = 1; i <= n; ++i) {
        row_of_col[0] = i;
        Eigen::Index col = 0;
        std::vector<long> slack(size, infinity);
        std::vector<bool> visited(size, false);
        do {  // grow the tree of tight edges until it reaches a free column
            visited[static_cast<std::size_t>(col)] = true;
            const Eigen::Index row = row_of_col[static_cast<std::size_t>(col)];
            long delta = infinity;
            Eigen::Index next_col = 0;
            for (Eigen::Index j = 1; j <= n; ++j) {
                const auto js = static_cast<std::size_t>(j);
                if (visited[js]) continue;
                const long reduced = padded(row, j) - row_potential[static_cast<std::size_t>(row)] - col_potential[js];
                if (reduced < slack[js]) {
                    slack[js] = reduced;
                    previous_col[js] = col;
                }
                if (slack[js] < delta) {
                    delta = slack[js];
                    next_col = j;
                }
            }
            for (Eigen::Index j = 0; j <= n; ++j) {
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
    for (Eigen::Index j = 1; j <= cols; ++j) {
        const Eigen::Index row = row_of_col[static_cast<std::size_t>(j)];
        if (row <= rows) assignment[static_cast<std::size_t>(row - 1)] = j - 1;
    }
    return assignment;
}

std::vector<Eigen::Index> max_weight_assignment(const CountMatrix& weight) {
    // Every assignment of a rectangular matrix pairs min(rows, cols) real cells, so subtracting
    // from the largest weight turns the maximum into a minimum without changing the optimum.
    const long largest = weight.size() > 0 ? weight.maxCoeff() : 0;
    return min_cost_assignment((CountMatrix::Constant(weight.rows(), weight.cols(), largest) - weight).eval());
}

}  // namespace mocapseg
