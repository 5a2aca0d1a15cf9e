// SPDX-License-Identifier: MIT
// Cut scores (MMD^2 of the kernel either side) and the floor below which cuts are dropped.
#include "test_support.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/stages/cut_score.hpp>

namespace {

// Blocks of alike clips (kernel 1 inside) with kernel `across` between blocks.
template <class Block>
mocapseg::KernelBand blocks(Eigen::Index clips, Block block, double across) {
    return test_support::make_kernel(clips, 39, [&](Eigen::Index i, int d) { return block(i) == block(i + d) ? 1.0 : across; });
}

}  // namespace

TEST_CASE("the score of a cut between two uniform blocks is 2 - 2 x the kernel across") {
    const mocapseg::KernelBand k = blocks(40, [](Eigen::Index i) { return i < 20; }, 0.3);
    CHECK(mocapseg::cut_score(k, 0, 20, 40, 8) == Approx(1.4));   // 1 + 1 - 2 x 0.3
    // Inside a block both sides are alike.
    CHECK(mocapseg::cut_score(k, 0, 10, 20, 8) == Approx(0.0).margin(1e-6));
    // The window stops at the neighbouring cut: 2 clips before, 3 after, all in their own blocks.
    CHECK(mocapseg::cut_score(k, 18, 20, 23, 8) == Approx(1.4));
}

TEST_CASE("a window that reaches into another behaviour scores by the mix it sees") {
    // Blocks 0-9 and 10-39, cut at 14 with window 8: before = clips 6..13 (4 of each block), after =
    // 14..21 (all block 2). Means: before-before (16 + 16 + 2 x 16 x 0.5) / 64 = 0.75, after-after 1,
    // before-after (4 x 8 x 0.5 + 4 x 8) / 64 = 0.75: score 0.75 + 1 - 1.5 = 0.25.
    const mocapseg::KernelBand k = blocks(40, [](Eigen::Index i) { return i < 10; }, 0.5);
    CHECK(mocapseg::cut_score(k, 0, 14, 40, 8) == Approx(0.25));
}

TEST_CASE("cuts below the floor are dropped weakest first, and their neighbours scored again") {
    // Blocks 0-9 | 10-19 | 20-29 | 30-39 with kernel across 0.9 between blocks 1 and 2 (alike) and
    // 0.2 elsewhere; cuts at 10, 15 (inside a block), 20 and 30.
    const auto block = [](Eigen::Index i) { return i < 10 ? 0 : i < 20 ? 1 : i < 30 ? 2 : 3; };
    const mocapseg::KernelBand k = test_support::make_kernel(40, 39, [&](Eigen::Index i, int d) {
        const int a = block(i), b = block(i + d);
        if (a == b) return 1.0;
        return (a == 1 && b == 2) ? 0.9 : 0.2;
    });
    const mocapseg::ScoredCuts s = mocapseg::score_cuts(k, {10, 15, 20, 30}, {5, 0.5});
    // 15 scores 0; once it is gone, 20 compares 15..19 with 20..24: 2 - 2 x 0.9 = 0.2 < 0.5, dropped too.
    REQUIRE(s.cuts == std::vector<Eigen::Index>{10, 30});
    REQUIRE(s.scores.size() == 2);
    CHECK(s.scores[0] == Approx(1.6));   // 1 + 1 - 2 x 0.2
    CHECK(s.scores[1] == Approx(1.6));
    // Floor 0: every cut kept, each with its score.
    const mocapseg::ScoredCuts all = mocapseg::score_cuts(k, {10, 15, 20, 30}, {5, 0.0});
    CHECK(all.cuts.size() == 4);
    CHECK(all.scores[1] == Approx(0.0).margin(1e-6));
    CHECK(all.scores[2] == Approx(0.2));
    CHECK_THROWS_AS(mocapseg::score_cuts(k, {10}, {21, 0.5}), mocapseg::Error);   // 2 x 21 - 1 > band width 39
}
