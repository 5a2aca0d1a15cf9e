// SPDX-License-Identifier: MIT
#include "mocapseg/stages/take_edges.hpp"

#include "stages/least_discrepancy.hpp"

#include <algorithm>

namespace mocapseg {

namespace {

using detail::least_discrepancy;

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
