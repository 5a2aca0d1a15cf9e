// SPDX-License-Identifier: MIT
#include "mocapseg/stages/cycle_merge.hpp"

namespace mocapseg {

std::vector<Eigen::Index> merge_cycles(const KernelBand& kernel, const std::vector<Eigen::Index>& cuts,
                                       const CycleClips& settings) {
    // Piece p is clips [bounds[p], bounds[p + 1]).
    std::vector<Eigen::Index> bounds{0};
    bounds.insert(bounds.end(), cuts.begin(), cuts.end());
    bounds.push_back(kernel.clips);
    const auto short_piece = [&](std::size_t p) { return bounds[p + 1] - bounds[p] <= settings.longest; };
    std::vector<bool> inside(cuts.size(), false);   // cut c ends piece c
    for (std::size_t p = 0; p + 3 < bounds.size(); ++p) {
        if (!short_piece(p) || !short_piece(p + 1) || !short_piece(p + 2)) continue;
        if (bounds[p + 3] - bounds[p] > kernel.width + 1) continue;   // not all pairs are in the band
        if (discrepancy(kernel, bounds[p], bounds[p + 1], bounds[p + 2], bounds[p + 3]) < settings.similarity)
            inside[p] = inside[p + 1] = true;
    }
    std::vector<Eigen::Index> kept;
    for (std::size_t c = 0; c < cuts.size(); ++c)
        if (!inside[c]) kept.push_back(cuts[c]);
    return kept;
}

}  // namespace mocapseg
