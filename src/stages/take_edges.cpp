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

// Whether the piece [p, p + length) that the search set off at the take's start or end passes the
// test against its neighbouring segment [a, b). Pieces the stage does not test (shorter than the
// shortest, longer than the longest, next to a segment shorter than the shortest, or with no stretch
// in the band) stay as the search left them.
bool edge_piece_stands(const KernelBand& kernel, Eigen::Index p, Eigen::Index length, Eigen::Index a, Eigen::Index b,
                       const TakeEdgeClips& settings) {
    if (length < settings.shortest || length > settings.longest || b - a < settings.shortest) return true;
    const double d = least_discrepancy(kernel, p, length, a, b);
    return d < 0.0 || d >= settings.contrast;
}

}  // namespace

std::vector<Eigen::Index> split_take_edges(const KernelBand& kernel, std::vector<Eigen::Index> cuts, const TakeEdgeClips& settings) {
    if (settings.shortest < 1 || settings.longest < settings.shortest) return cuts;
    // The search's own first and last pieces of a length tested here answer to the same test: at a lower
    // penalty the search sets off a take's run-out (the last 2.5 s of 14_14's twist, as the subject
    // stops), which recurs in the segment before it.
    if (!cuts.empty() && !edge_piece_stands(kernel, 0, cuts.front(), cuts.front(), cuts.size() > 1 ? cuts[1] : kernel.clips, settings))
        cuts.erase(cuts.begin());
    if (!cuts.empty() && !edge_piece_stands(kernel, cuts.back(), kernel.clips - cuts.back(), cuts.size() > 1 ? cuts.rbegin()[1] : 0,
                                            cuts.back(), settings))
        cuts.pop_back();
    if (const Eigen::Index cut = edge_cut(kernel, 0, cuts.empty() ? kernel.clips : cuts.front(), true, settings); cut >= 0)
        cuts.insert(cuts.begin(), cut);
    if (const Eigen::Index cut = edge_cut(kernel, cuts.empty() ? 0 : cuts.back(), kernel.clips, false, settings); cut >= 0)
        cuts.push_back(cut);
    return cuts;
}

}  // namespace mocapseg
