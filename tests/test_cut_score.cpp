// SPDX-License-Identifier: MIT
// Cut scores (MMD^2 of the kernel either side) and the floor below which cuts are dropped.
#include "test_support.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/stages/cut_score.hpp>

#include <algorithm>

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
    // The band of 39 spans the 40 clips: any window fits. A narrower band than the recording does not.
    CHECK_NOTHROW(mocapseg::score_cuts(k, {10}, {21, 0.5}));
    const mocapseg::KernelBand narrow = test_support::make_kernel(40, 20, [](Eigen::Index, int) { return 1.0; });
    CHECK_THROWS_AS(mocapseg::score_cuts(narrow, {10}, {11, 0.5}), mocapseg::Error);   // 2 x 11 - 1 > band width 20
    CHECK_NOTHROW(mocapseg::score_cuts(narrow, {10}, {10, 0.5}));
}

TEST_CASE("segments shorter than the minimum in frames lose their weaker cut, or their only one at an end") {
    // Blocks 0-9 | 10-19 | 20-21 | 22-39 (clips of 10 frames, 395 frames: the last clip has 5). The
    // cut at 20 separates alike blocks (kernel 0.9 across), the one at 22 unlike ones (0.2).
    const auto block = [](Eigen::Index i) { return i < 10 ? 0 : i < 20 ? 1 : i < 22 ? 2 : 3; };
    const mocapseg::KernelBand k = test_support::make_kernel(40, 39, [&](Eigen::Index i, int d) {
        const int a = block(i), b = block(i + d);
        return a == b ? 1.0 : (std::min(a, b) == 1 && std::max(a, b) == 2) ? 0.9 : 0.2;
    });
    // Segment 20-21 is 20 frames: below 30, the weaker of its cuts (20) goes.
    CHECK(mocapseg::drop_short_segments(k, {10, 20, 22}, 8, 30, 10, 395) == std::vector<Eigen::Index>{10, 22});
    // 20 frames is enough.
    CHECK(mocapseg::drop_short_segments(k, {10, 20, 22}, 8, 20, 10, 395) == std::vector<Eigen::Index>{10, 20, 22});
    // The last segment, clips 38-39, is 15 frames (the last clip has 5): below 20, its only cut goes.
    CHECK(mocapseg::drop_short_segments(k, {10, 38}, 8, 20, 10, 395) == std::vector<Eigen::Index>{10});
    // The first segment, clip 0, is 10 frames: its only cut goes, and clips 0-1 are 20.
    CHECK(mocapseg::drop_short_segments(k, {1, 2}, 8, 15, 10, 395) == std::vector<Eigen::Index>{2});
    CHECK(mocapseg::drop_short_segments(k, {1, 2}, 8, 25, 10, 395).empty());
    // Every segment at least the minimum, whatever the cuts.
    for (long minimum : {1L, 25L, 60L, 200L}) {
        const std::vector<Eigen::Index> kept = mocapseg::drop_short_segments(k, {3, 5, 10, 11, 20, 22, 30, 39}, 8, minimum, 10, 395);
        long start = 0;
        for (std::size_t s = 0; s <= kept.size(); ++s) {
            const long end = s == kept.size() ? 395 : static_cast<long>(kept[s]) * 10;
            CHECK(end - start >= std::min(minimum, 395L));
            start = end;
        }
    }
}
