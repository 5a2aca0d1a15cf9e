// SPDX-License-Identifier: MIT
#include "mocapseg/stages/take_edges.hpp"

#include <algorithm>

namespace mocapseg {

namespace {

// The least discrepancy between the piece [p, p + length) and the stretches of `length` clips of
// [a, b) (all of [a, b) when it is no longer) that the band holds together with the piece; -1 if none.
// Stretches start every clip up to 16 clips long, then every length / 16 clips: the defaults' pieces
// (at most 28 clips) see every stretch, and a piece of a very wide band (a long --max-segment-s) costs
// at most about 16 x width sums of `length` rows instead of width x length.
double least_discrepancy(const KernelBand& kernel, Eigen::Index p, Eigen::Index length, Eigen::Index a, Eigen::Index b) {
    const Eigen::Index q = p + length;
    const auto against = [&](Eigen::Index first, Eigen::Index last) {
        return first < p ? discrepancy(kernel, first, last, p, q) : discrepancy(kernel, p, q, first, last);
    };
    if (b - a <= length) return std::max(b, q) - std::min(a, p) <= kernel.width ? against(a, b) : -1.0;
    // Stretches [w, w + length) that fit the band with the piece: max(w + length, q) - min(w, p) <= width.
    const Eigen::Index first = std::max(a, q - kernel.width), last = std::min(b - length, p + kernel.width - length);
    const Eigen::Index step = std::max<Eigen::Index>(1, length / 16);
    double least = -1.0;
    for (Eigen::Index w = first; w <= last; w += step)
        if (const double d = against(w, w + length); least < 0.0 || d < least) least = d;
    return least;
}

// The cut that sets off the first (at_start) or the last piece of the segment [s, e) as a behaviour of
// its own, or -1; among equal scores the longer piece.
Eigen::Index edge_cut(const KernelBand& kernel, Eigen::Index s, Eigen::Index e, bool at_start, const TakeEdgeClips& settings) {
    double best = settings.contrast;
    Eigen::Index cut = -1;
    for (Eigen::Index length = settings.shortest; length <= settings.longest && e - s - length >= settings.shortest; ++length) {
        const double d = at_start ? least_discrepancy(kernel, s, length, s + length, e)
                                  : least_discrepancy(kernel, e - length, length, s, e - length);
        if (d >= best) best = d, cut = at_start ? s + length : e - length;
    }
    return cut;
}

}  // namespace

std::vector<Eigen::Index> split_take_edges(const KernelBand& kernel, std::vector<Eigen::Index> cuts, const TakeEdgeClips& settings) {
    if (settings.shortest < 1 || settings.longest < settings.shortest) return cuts;
    if (const Eigen::Index cut = edge_cut(kernel, 0, cuts.empty() ? kernel.clips : cuts.front(), true, settings); cut >= 0)
        cuts.insert(cuts.begin(), cut);
    if (const Eigen::Index cut = edge_cut(kernel, cuts.empty() ? 0 : cuts.back(), kernel.clips, false, settings); cut >= 0)
        cuts.push_back(cut);
    return cuts;
}

}  // namespace mocapseg
