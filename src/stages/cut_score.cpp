// SPDX-License-Identifier: MIT
#include "mocapseg/stages/cut_score.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <string>

namespace mocapseg {

double cut_score(const KernelBand& kernel, Eigen::Index before, Eigen::Index cut, Eigen::Index after, Eigen::Index window) {
    const Eigen::Index first = std::max(before, cut - window);
    const Eigen::Index last = std::min(after, cut + window);
    if (cut - first < 1 || last - cut < 1) return 0.0;
    return discrepancy(kernel, first, cut, cut, last);
}

std::vector<Eigen::Index> drop_short_segments(const KernelBand& kernel, std::vector<Eigen::Index> cuts, Eigen::Index window,
                                              long min_frames, int clip_length, long frames) {
    const auto start = [&](std::size_t s) { return s == 0 ? 0L : static_cast<long>(cuts[s - 1]) * clip_length; };
    const auto end = [&](std::size_t s) { return s == cuts.size() ? frames : static_cast<long>(cuts[s]) * clip_length; };
    const auto score_of = [&](std::size_t k) {
        const Eigen::Index before = k == 0 ? 0 : cuts[k - 1];
        const Eigen::Index after = k + 1 == cuts.size() ? kernel.clips : cuts[k + 1];
        return cut_score(kernel, before, cuts[k], after, window);
    };
    for (std::size_t s = 0; s <= cuts.size() && !cuts.empty();) {   // segment s lies between cuts s - 1 and s
        if (end(s) - start(s) >= min_frames) {
            ++s;
            continue;
        }
        std::size_t drop = s == cuts.size() ? s - 1 : s;   // the last segment has only the cut before it
        if (s > 0 && s < cuts.size() && score_of(s - 1) < score_of(s)) drop = s - 1;
        cuts.erase(cuts.begin() + static_cast<std::ptrdiff_t>(drop));
        s = drop;   // the merged segment is looked at again; those before it are unchanged
    }
    return cuts;
}

ScoredCuts score_cuts(const KernelBand& kernel, const std::vector<Eigen::Index>& cuts, const CutScoreClips& settings) {
    // A window reaches no further than the recording: a band as wide as the recording serves any larger one.
    if (settings.window < 1 || std::min(2 * settings.window - 1, kernel.clips - 1) > kernel.width)
        throw Error("cut score: a window of " + std::to_string(settings.window) + " clips either side does not fit a band of width " +
                    std::to_string(kernel.width));
    ScoredCuts s;
    s.cuts = cuts;
    auto score_at = [&](std::size_t k) {
        const Eigen::Index before = k == 0 ? 0 : s.cuts[k - 1];
        const Eigen::Index after = k + 1 == s.cuts.size() ? kernel.clips : s.cuts[k + 1];
        return cut_score(kernel, before, s.cuts[k], after, settings.window);
    };
    for (std::size_t k = 0; k < s.cuts.size(); ++k) s.scores.push_back(score_at(k));
    while (!s.scores.empty()) {
        const auto weakest = static_cast<std::size_t>(std::min_element(s.scores.begin(), s.scores.end()) - s.scores.begin());
        if (s.scores[weakest] >= settings.floor) break;
        s.cuts.erase(s.cuts.begin() + static_cast<std::ptrdiff_t>(weakest));
        s.scores.erase(s.scores.begin() + static_cast<std::ptrdiff_t>(weakest));
        if (weakest > 0) s.scores[weakest - 1] = score_at(weakest - 1);   // its neighbours see a new side
        if (weakest < s.cuts.size()) s.scores[weakest] = score_at(weakest);
    }
    return s;
}

}  // namespace mocapseg
