// SPDX-License-Identifier: MIT
#include "mocapseg/stages/similarity.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mocapseg {
namespace {

// Remaining weight at or below this is rounding left by subtracting shares, not weight of the axis.
constexpr double kNoWeightLeft = 1e-12;

void require_consistent(const ClipBasis& basis, const char* which) {
    if (basis.weights.size() != basis.axes.cols())
        throw Error(std::string("clip_similarity: expected basis ") + which + " to have one weight per axis, found " +
                    std::to_string(basis.weights.size()) + " weights and " + std::to_string(basis.axes.cols()) +
                    " axes");
}

/// Weight of `basis` not yet shared out: what is left of axis `current` and all axes after it.
double weight_left(const ClipBasis& basis, Eigen::Index current, double left_of_current) {
    if (current >= basis.weights.size()) return 0.0;
    return left_of_current + basis.weights.tail(basis.weights.size() - current - 1).sum();
}

}  // namespace

double clip_similarity(const ClipBasis& a, const ClipBasis& b) {
    require_consistent(a, "a");
    require_consistent(b, "b");
    const Eigen::Index rank_a = a.axes.cols();
    const Eigen::Index rank_b = b.axes.cols();
    if (rank_a == 0 || rank_b == 0) return rank_a == rank_b ? 1.0 : 0.0;   // held poses are alike only to each other
    if (a.axes.rows() != b.axes.rows())
        throw Error("clip_similarity: expected bases of the same dimension, found " + std::to_string(a.axes.rows()) +
                    " and " + std::to_string(b.axes.rows()));

    Eigen::Index i = 0;
    Eigen::Index j = 0;
    double left_a = a.weights[0];
    double left_b = b.weights[0];
    double last_alignment = 0.0;
    double similarity = 0.0;
    while (i < rank_a && j < rank_b) {
        const double share = std::min(left_a, left_b);
        last_alignment = std::abs(a.axes.col(i).dot(b.axes.col(j)));
        similarity += share * last_alignment;
        left_a -= share;
        left_b -= share;
        if (left_a <= kNoWeightLeft && ++i < rank_a) left_a = a.weights[i];
        if (left_b <= kNoWeightLeft && ++j < rank_b) left_b = b.weights[j];
    }
    // Weights sum to 1 in both bases, so anything left is rounding; give it the last pair's alignment.
    similarity += (weight_left(a, i, left_a) + weight_left(b, j, left_b)) * last_alignment;
    return std::clamp(similarity, 0.0, 1.0);
}

}  // namespace mocapseg
