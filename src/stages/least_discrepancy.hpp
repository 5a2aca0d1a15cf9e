// SPDX-License-Identifier: MIT
#pragma once
// Private to the stages that ask whether a piece is unlike every stretch of its surroundings
// (take_edges, interruptions): the least kernel discrepancy between a piece and the stretches of the
// same length in a range.
#include "mocapseg/stages/clip_kernel.hpp"

#include <algorithm>
#include <limits>

namespace mocapseg::detail {

// The least discrepancy between the piece [p, p + length) and the stretches of `length` clips of
// [a, b) (all of [a, b) when it is no longer) that the band holds together with the piece; -1 if none.
// Stretches start every clip up to 16 clips long, then every length / 16 clips: the defaults' pieces
// (at most 28 clips) see every stretch, and a piece of a very wide band (a long --max-segment-s) costs
// at most about 16 x width sums of `length` rows instead of width x length; `most` caps the stretches
// further (spread evenly). The search stops at the first stretch below `enough` (the caller only needs
// to know that one is).
inline double least_discrepancy(const KernelBand& kernel, Eigen::Index p, Eigen::Index length, Eigen::Index a, Eigen::Index b,
                                double enough = -std::numeric_limits<double>::infinity(),
                                Eigen::Index most = std::numeric_limits<Eigen::Index>::max()) {
    const Eigen::Index q = p + length;
    const auto against = [&](Eigen::Index first, Eigen::Index last) {
        return first < p ? discrepancy(kernel, first, last, p, q) : discrepancy(kernel, p, q, first, last);
    };
    if (b - a <= length) return std::max(b, q) - std::min(a, p) <= kernel.width ? against(a, b) : -1.0;
    // Stretches [w, w + length) that fit the band with the piece: max(w + length, q) - min(w, p) <= width.
    const Eigen::Index first = std::max(a, q - kernel.width), last = std::min(b - length, p + kernel.width - length);
    const Eigen::Index step = std::max({Eigen::Index{1}, length / 16, (last - first) / std::max<Eigen::Index>(1, most)});
    double least = -1.0;
    for (Eigen::Index w = first; w <= last; w += step) {
        if (const double d = against(w, w + length); least < 0.0 || d < least) least = d;
        if (least < enough) break;
    }
    return least;
}

}  // namespace mocapseg::detail
