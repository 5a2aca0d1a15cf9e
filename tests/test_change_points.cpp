// SPDX-License-Identifier: MIT
// The penalised kernel change-point search: its optimum against an exhaustive search over every
// segmentation of small random kernels, and cuts that land on block boundaries.
#include "test_support.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/stages/change_points.hpp>

#include <limits>
#include <random>

namespace {

using Cuts = std::vector<Eigen::Index>;

// Every segmentation of n clips into segments of lo..hi clips, by recursion; the least penalised cost.
void exhaustive(const mocapseg::KernelBand& k, Eigen::Index lo, Eigen::Index hi, double penalty, Cuts& cuts, Eigen::Index from,
                double& best, Cuts& best_cuts) {
    const Eigen::Index n = k.clips;
    for (Eigen::Index to = from + lo; to <= std::min(n, from + hi); ++to) {
        if (to == n) {
            const double total = mocapseg::segmentation_cost(k, cuts) + penalty * static_cast<double>(cuts.size());
            if (total < best - 1e-9) {
                best = total;
                best_cuts = cuts;
            }
        } else {
            cuts.push_back(to);
            exhaustive(k, lo, hi, penalty, cuts, to, best, best_cuts);
            cuts.pop_back();
        }
    }
}

}  // namespace

TEST_CASE("the search finds the least penalised cost of every allowed segmentation") {
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int trial = 0; trial < 60; ++trial) {
        const Eigen::Index n = 4 + trial % 9;                 // 4..12 clips
        const Eigen::Index lo = 1 + trial % 3;                 // 1..3
        const Eigen::Index hi = std::min<Eigen::Index>(n, lo + 2 + trial % 5);
        const double penalty = 0.05 + 0.3 * uniform(random);
        std::vector<double> values(static_cast<std::size_t>(n * n));
        for (double& v : values) v = uniform(random);
        const mocapseg::KernelBand k = test_support::make_kernel(n, static_cast<int>(n - 1), [&](Eigen::Index i, int d) {
            return values[static_cast<std::size_t>(i * n + d)];
        });
        INFO("trial " << trial << ": " << n << " clips, segments " << lo << ".." << hi << ", penalty " << penalty);
        double best = std::numeric_limits<double>::infinity();
        Cuts cuts, best_cuts;
        exhaustive(k, lo, hi, penalty, cuts, 0, best, best_cuts);
        const Cuts found = mocapseg::change_points(k, {lo, hi, penalty});
        if (n < 2 * lo) {
            CHECK(found.empty());   // one segment is the only one allowed
            continue;
        }
        REQUIRE(best < std::numeric_limits<double>::infinity());
        CHECK(mocapseg::segmentation_cost(k, found) + penalty * static_cast<double>(found.size()) == Approx(best).epsilon(1e-5));
        for (std::size_t c = 0; c <= found.size(); ++c) {
            const Eigen::Index a = c == 0 ? 0 : found[c - 1];
            const Eigen::Index b = c == found.size() ? n : found[c];
            CHECK(b - a >= lo);
            CHECK(b - a <= hi);
        }
    }
}

TEST_CASE("blocks of alike clips are cut at their edges, a uniform kernel is not cut") {
    // Clips 0-9, 10-24 and 25-39 alike inside (1) and unlike across (0.1).
    const auto block = [](Eigen::Index i) { return i < 10 ? 0 : i < 25 ? 1 : 2; };
    const mocapseg::KernelBand k =
        test_support::make_kernel(40, 39, [&](Eigen::Index i, int d) { return block(i) == block(i + d) ? 1.0 : 0.1; });
    CHECK(mocapseg::change_points(k, {3, 40, 2.0}) == Cuts{10, 25});
    // A cut costs more than a block's whole dissimilarity: none is made.
    CHECK(mocapseg::change_points(k, {3, 40, 100.0}).empty());
    const mocapseg::KernelBand uniform = test_support::make_kernel(40, 39, [](Eigen::Index, int) { return 0.7; });
    CHECK(mocapseg::change_points(uniform, {3, 40, 0.5}).empty());
}

TEST_CASE("segments longer than the longest allowed are split, and settings that do not fit are refused") {
    const mocapseg::KernelBand held = test_support::make_kernel(50, 20, [](Eigen::Index, int) { return 1.0; });
    const Cuts cuts = mocapseg::change_points(held, {5, 21, 1.0});
    CHECK(cuts.size() == 2);   // 50 clips in segments of at most 21 need three segments
    CHECK_THROWS_AS(mocapseg::change_points(held, {5, 22, 1.0}), mocapseg::Error);   // band width 20
    CHECK_THROWS_AS(mocapseg::change_points(held, {0, 10, 1.0}), mocapseg::Error);
    CHECK(mocapseg::change_points(held, {26, 21, 1.0}).empty());   // shorter than two minimum segments
}
