// SPDX-License-Identifier: MIT
#include "mocapseg/stages/interruptions.hpp"

#include "stages/least_discrepancy.hpp"

#include <algorithm>
#include <utility>

namespace mocapseg {

namespace {

using detail::least_discrepancy;

// The largest discrepancy between two blocks of the flank [a, a + flank), which its blocks tile: as
// many as blocks of `block` clips fit (each then a little longer), but at least 3, since the two
// halves of a flank that is A | B | A (a periodic behaviour) are alike, and at most 8, so a long flank
// costs no more than 8 blocks.
double unsteadiness(const KernelBand& kernel, Eigen::Index a, const InterruptionClips& s) {
    const Eigen::Index blocks = std::min({s.flank, Eigen::Index{8}, std::max<Eigen::Index>(3, s.flank / s.block)});
    const auto start = [&](Eigen::Index i) { return a + i * s.flank / blocks; };
    double most = 0.0;
    for (Eigen::Index i = 0; i < blocks; ++i)
        for (Eigen::Index j = i + 1; j < blocks; ++j) most = std::max(most, discrepancy(kernel, start(i), start(i + 1), start(j), start(j + 1)));
    return most;
}

// The most unlike interruption of the segment [s, e), as its two cuts, or {-1, -1}. Piece lengths and
// starts step by length / 16 past 16 clips, and each flank offers at most 32 stretches, so a very
// long piece or flank (a long --max-segment-s) stays a bounded amount of work per clip.
std::pair<Eigen::Index, Eigen::Index> interruption(const KernelBand& kernel, Eigen::Index s, Eigen::Index e, const InterruptionClips& c) {
    const Eigen::Index flank = c.flank;
    std::pair<Eigen::Index, Eigen::Index> found{-1, -1};
    // Nothing to test where no piece fits the segment, or the band, with both flanks.
    if (2 * flank + c.shortest > std::min<Eigen::Index>(e - s, kernel.width)) return found;
    std::vector<double> unsteady(static_cast<std::size_t>(e - flank - s + 1));
    for (Eigen::Index a = s; a + flank <= e; ++a) unsteady[static_cast<std::size_t>(a - s)] = unsteadiness(kernel, a, c);
    const auto steady_from = [&](Eigen::Index a) { return unsteady[static_cast<std::size_t>(a - s)] < c.steady; };
    double best = c.contrast;
    for (Eigen::Index length = c.shortest; length <= c.longest && 2 * flank + length <= std::min<Eigen::Index>(e - s, kernel.width);
         length += std::max<Eigen::Index>(1, length / 16)) {
        for (Eigen::Index p = s + flank; p + length + flank <= e; p += std::max<Eigen::Index>(1, length / 16)) {
            const Eigen::Index q = p + length;
            if (!steady_from(p - flank) || !steady_from(q) || discrepancy(kernel, p - flank, p, q, q + flank) >= c.steady) continue;
            const double left = least_discrepancy(kernel, p, length, p - flank, p, best, 32);
            if (left < best) continue;
            const double least = std::min(left, least_discrepancy(kernel, p, length, q, q + flank, best, 32));
            if (least > best || (least == best && found.first < 0)) best = least, found = {p, q};
        }
    }
    return found;
}

}  // namespace

std::vector<Eigen::Index> split_interruptions(const KernelBand& kernel, std::vector<Eigen::Index> cuts, const InterruptionClips& settings) {
    if (settings.shortest < 1 || settings.longest < settings.shortest || settings.flank < 1 || settings.block < 1) return cuts;
    std::vector<std::pair<Eigen::Index, Eigen::Index>> todo;   // segments still to test
    Eigen::Index start = 0;
    for (const Eigen::Index cut : cuts) todo.emplace_back(start, cut), start = cut;
    todo.emplace_back(start, kernel.clips);
    while (!todo.empty()) {
        const auto [s, e] = todo.back();
        todo.pop_back();
        const auto [p, q] = interruption(kernel, s, e, settings);
        if (p < 0) continue;
        cuts.push_back(p);
        cuts.push_back(q);
        todo.emplace_back(s, p);   // the piece itself is too short to hold two flanks
        todo.emplace_back(q, e);
    }
    std::sort(cuts.begin(), cuts.end());
    return cuts;
}

}  // namespace mocapseg
