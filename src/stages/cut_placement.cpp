// SPDX-License-Identifier: MIT
#include "mocapseg/stages/cut_placement.hpp"

#include <algorithm>
#include <cmath>

namespace mocapseg {
namespace {

// One side of a cut: the frame-weighted mean of its standardised clip means, and their summed
// frame-weighted variance around it.
struct SidePose {
    Eigen::VectorXd mean;
    double variance = 0;
    Eigen::Index clips = 0;
};

// Clip `clip`'s mean pose, each feature divided by its scale.
Eigen::VectorXd standardised(const ClipMeans& means, const Eigen::VectorXd& scale, Eigen::Index clip) {
    Eigen::VectorXd x(means.dimension());
    for (int d = 0; d < means.dimension(); ++d) x[d] = means.sum(clip)[d] / scale[d] / std::max(1, means.frames(clip));
    return x;
}

SidePose side_pose(const ClipMeans& means, const Eigen::VectorXd& scale, Eigen::Index first, Eigen::Index last) {
    SidePose side{Eigen::VectorXd::Zero(means.dimension()), 0.0, last - first};
    double frames = 0, squares = 0;
    for (Eigen::Index i = first; i < last; ++i) {
        const Eigen::VectorXd x = standardised(means, scale, i);
        side.mean += x * means.frames(i);
        squares += x.squaredNorm() * means.frames(i);
        frames += means.frames(i);
    }
    frames = std::max(1.0, frames);
    side.mean /= frames;
    side.variance = std::max(0.0, squares / frames - side.mean.squaredNorm());
    return side;
}

}  // namespace

std::vector<Eigen::Index> place_cuts(const ClipMeans& means, const std::vector<Eigen::Index>& cuts,
                                     const PlacementClips& settings) {
    if (settings.window < 1 || cuts.empty()) return cuts;
    const Eigen::Index n = means.clips();
    const int dim = means.dimension();

    // Per-feature standard deviation of the clip means over the whole recording.
    Eigen::VectorXd s1 = Eigen::VectorXd::Zero(dim), s2 = Eigen::VectorXd::Zero(dim);
    for (Eigen::Index i = 0; i < n; ++i)
        for (int c = 0; c < dim; ++c) {
            const double m = means.sum(i)[c] / std::max(1, means.frames(i));
            s1[c] += m;
            s2[c] += m * m;
        }
    const double count = static_cast<double>(std::max<Eigen::Index>(1, n));
    Eigen::VectorXd scale(dim);
    for (int c = 0; c < dim; ++c) scale[c] = std::sqrt(std::max(0.0, s2[c] / count - (s1[c] / count) * (s1[c] / count))) + 1e-3;

    std::vector<Eigen::Index> placed;
    placed.reserve(cuts.size());
    std::vector<double> before, after;   // prefix sums of the two sides' costs over the search range
    for (std::size_t k = 0; k < cuts.size(); ++k) {
        const Eigen::Index a = k == 0 ? 0 : cuts[k - 1];
        const Eigen::Index c = cuts[k];
        const Eigen::Index b = k + 1 == cuts.size() ? n : cuts[k + 1];
        const Eigen::Index lo = std::max(a + 1, c - settings.window);
        const Eigen::Index hi = std::min(b - 1, c + settings.window);
        if (hi <= lo) {
            placed.push_back(c);
            continue;
        }
        const SidePose left = side_pose(means, scale, a, std::max(a + 1, c - settings.guard));
        const SidePose right = side_pose(means, scale, std::min(b - 1, c + settings.guard), b);
        // A side of one clip has no spread to weigh the change against, so it is no evidence either
        // (unless separation 0 asks every cut to move).
        const double change = (left.mean - right.mean).squaredNorm();
        const bool measurable = left.clips >= 2 && right.clips >= 2;
        if (!(change > 0) || (settings.separation > 0 && (!measurable || change < settings.separation * 0.5 *
                                                                           (left.variance + right.variance)))) {
            placed.push_back(c);   // no clear change of posture: the search's cut stands
            continue;
        }
        before.assign(1, 0.0);
        after.assign(1, 0.0);
        for (Eigen::Index i = lo; i < hi; ++i) {
            const Eigen::VectorXd x = standardised(means, scale, i);
            before.push_back(before.back() + (x - left.mean).squaredNorm() * means.frames(i));
            after.push_back(after.back() + (x - right.mean).squaredNorm() * means.frames(i));
        }
        // Cut at lo + s: clips lo .. lo+s-1 go with the segment before, the rest with the one after.
        Eigen::Index best = 0;
        double least = 0.0;
        for (std::size_t s = 0; s < before.size(); ++s) {
            const double total = before[s] + (after.back() - after[s]);
            if (s == 0 || total < least) {
                least = total;
                best = static_cast<Eigen::Index>(s);
            }
        }
        placed.push_back(lo + best);
    }
    std::sort(placed.begin(), placed.end());
    placed.erase(std::unique(placed.begin(), placed.end()), placed.end());
    return placed;
}

}  // namespace mocapseg
