// SPDX-License-Identifier: MIT
#pragma once
// For the MotionSource tests: every row a source delivers, as one matrix.
#include <mocapseg/features/motion_source.hpp>

#include <Eigen/Core>

#include <vector>

namespace test_support {

/// Every row `source` delivers, as a matrix (frames x dimension).
inline Eigen::MatrixXd all_rows(mocapseg::MotionSource& source) {
    std::vector<double> values;
    std::vector<double> row(static_cast<std::size_t>(source.dimension()));
    while (source.next(row.data())) values.insert(values.end(), row.begin(), row.end());
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    return Eigen::Map<const RowMajor>(values.data(), static_cast<Eigen::Index>(values.size()) / source.dimension(),
                                      source.dimension());
}

}  // namespace test_support
