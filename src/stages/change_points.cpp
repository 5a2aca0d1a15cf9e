// SPDX-License-Identifier: MIT
#include "mocapseg/stages/change_points.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace mocapseg {

std::vector<Eigen::Index> change_points(const KernelBand& kernel, const ChangePointClips& settings) {
    const Eigen::Index n = kernel.clips;
    const Eigen::Index lo = settings.min_clips;
    const Eigen::Index hi = settings.max_clips;
    if (lo < 1) throw Error("change points: the minimum segment must be at least one clip");
    // No segment is longer than the recording, so a band as wide as the recording serves any longer maximum.
    if (std::min(hi, n) > kernel.width + 1)
        throw Error("change points: segments of " + std::to_string(hi) + " clips do not fit a band of width " +
                    std::to_string(kernel.width));
    if (n < 2 * lo || hi < lo) return {};

    constexpr double unreachable = std::numeric_limits<double>::infinity();
    // best[b]: least cost of clips [0, b) cut into allowed segments, each cut paying the penalty.
    std::vector<double> best(static_cast<std::size_t>(n + 1), unreachable);
    std::vector<Eigen::Index> start(static_cast<std::size_t>(n + 1), 0);
    best[0] = -settings.penalty;   // the first segment has no cut before it
    for (Eigen::Index b = lo; b <= n; ++b) {
        double off = 0.0;   // sum of K(i, j), a <= i < j < b, grown one row at a time as a moves down
        const Eigen::Index first = std::max<Eigen::Index>(0, b - hi);
        for (Eigen::Index a = b - 1; a >= first; --a) {
            off += kernel.row(a, b - 1 - a);
            const Eigen::Index len = b - a;
            if (len < lo || best[static_cast<std::size_t>(a)] == unreachable) continue;
            const double cost = static_cast<double>(len) - (static_cast<double>(len) + 2.0 * off) / static_cast<double>(len);
            const double total = best[static_cast<std::size_t>(a)] + settings.penalty + cost;
            if (total <= best[static_cast<std::size_t>(b)]) {   // <=: among equals the earliest start wins
                best[static_cast<std::size_t>(b)] = total;
                start[static_cast<std::size_t>(b)] = a;
            }
        }
    }
    if (best[static_cast<std::size_t>(n)] == unreachable) return {};   // only when n < lo, handled above
    std::vector<Eigen::Index> cuts;
    for (Eigen::Index b = n; b > 0; b = start[static_cast<std::size_t>(b)])
        if (start[static_cast<std::size_t>(b)] > 0) cuts.push_back(start[static_cast<std::size_t>(b)]);
    return {cuts.rbegin(), cuts.rend()};
}

double segmentation_cost(const KernelBand& kernel, const std::vector<Eigen::Index>& cuts) {
    double cost = 0.0;
    Eigen::Index a = 0;
    for (std::size_t c = 0; c <= cuts.size(); ++c) {
        const Eigen::Index b = c < cuts.size() ? cuts[c] : kernel.clips;
        const auto len = static_cast<double>(b - a);
        cost += len - kernel.block_sum(a, b) / len;
        a = b;
    }
    return cost;
}

}  // namespace mocapseg
