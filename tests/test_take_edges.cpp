// SPDX-License-Identifier: MIT
// A behaviour cut short by the take's start or end: its first or last piece, unlike every stretch of
// the same length in the rest of its segment, is cut off.
#include "test_support.hpp"

#include <mocapseg/stages/take_edges.hpp>

namespace {

using Cuts = std::vector<Eigen::Index>;

using test_support::pieces;

const mocapseg::TakeEdgeClips settings{8, 20, 0.45};

}  // namespace

TEST_CASE("a short behaviour at the start or the end of a take is cut off where it ends") {
    // 12 clips of A, then 60 of B (kernel 0.3 between): the piece of 12 differs from every B stretch by
    // 2 - 2 x 0.3 = 1.4; one clip more or less mixes the labels and scores less (13: 1.19; 11: 1.16
    // against the stretch that starts with A's last clip), so the cut is at 12.
    CHECK(mocapseg::split_take_edges(pieces({12, 60}, {0, 1}, 0.3), {}, settings) == Cuts{12});
    CHECK(mocapseg::split_take_edges(pieces({60, 12}, {1, 0}, 0.3), {}, settings) == Cuts{60});
    // Both ends of one take, A 12 | B 60 | C 14, with A and C unrelated (0) and B 0.3 from both: the start
    // first (least discrepancy 1.29 for the piece of 12, against the stretch of 9 B and 3 C; 1.16 for 11
    // against the stretch that starts with A's last clip; 1.19 for 13), then the end of the last segment.
    const auto three = [](int a, int b) { return a + b == 2 ? 0.0 : 0.3; };   // labels 0 and 2: A and C
    CHECK(mocapseg::split_take_edges(pieces({12, 60, 14}, {0, 1, 2}, three), {}, settings) == Cuts{12, 72});
}

TEST_CASE("the start of a periodic behaviour recurs later in its segment and is not cut") {
    // A and B alternate every 6 clips: every piece of L clips finds a stretch of the same phase later.
    CHECK(mocapseg::split_take_edges(test_support::alternating(12, 6, 0.3), {}, settings).empty());
}

TEST_CASE("a first piece that differs from the rest by less than the contrast stays") {
    // Kernel 0.8 between A and B: the piece differs by 2 - 1.6 = 0.4.
    const mocapseg::KernelBand k = pieces({12, 60}, {0, 1}, 0.8);
    CHECK(mocapseg::split_take_edges(k, {}, settings).empty());
    CHECK(mocapseg::split_take_edges(k, {}, {8, 20, 0.35}) == Cuts{12});
}

TEST_CASE("only the take's two ends are tested, and neither a piece nor its rest is shorter than the shortest") {
    // A short behaviour after a cut inside the take (A 40 | B 12, C 40) is left to the search.
    CHECK(mocapseg::split_take_edges(pieces({40, 12, 40}, {0, 1, 2}, 0.3), {40}, settings) == Cuts{40});
    // A take of 18 clips with shortest 10: no piece of 10 leaves a rest of 10.
    CHECK(mocapseg::split_take_edges(pieces({9, 9}, {0, 1}, 0.3), {}, {10, 20, 0.45}).empty());
    // With a rest of exactly the shortest, the one piece that leaves it is tested against all of it
    // (a band of 20 holds the pair: clips 0 to 19).
    CHECK(mocapseg::split_take_edges(pieces({10, 10}, {0, 1}, 0.3, 20), {}, {10, 20, 0.45}) == Cuts{10});
    // Pieces no longer than the first cut's segment: a first segment of 12 clips cannot lose 8 of them.
    CHECK(mocapseg::split_take_edges(pieces({4, 8, 40}, {0, 1, 2}, 0.3), {12}, settings) == Cuts{12});
}

TEST_CASE("a longest piece of 0 turns the stage off") {
    const mocapseg::KernelBand k = pieces({12, 60, 12}, {0, 1, 2}, 0.3);
    CHECK(mocapseg::split_take_edges(k, {}, {8, 0, 0.45}).empty());
    CHECK(mocapseg::split_take_edges(k, {30}, {8, 0, 0.45}) == Cuts{30});
}

TEST_CASE("a piece is compared only with the stretches the kernel band holds with it") {
    // Band width 15: the shortest piece, clips 0-7, and the first stretch after it, 8-15, span 16
    // clips; no pair fits, so nothing is known against which the piece could stand out.
    CHECK(mocapseg::split_take_edges(pieces({12, 60}, {0, 1}, 0.3, 15), {}, settings).empty());
    // Width 24 holds the piece of 12 with the stretch 12-23 (1.4), but no piece of 13 with any stretch,
    // and the pieces of 11 meet A's last clip (1.16): the cut is at 12. Width 23 leaves the pieces of
    // 12 no stretch either, and the cut comes a clip early, at 11.
    CHECK(mocapseg::split_take_edges(pieces({12, 60}, {0, 1}, 0.3, 24), {}, settings) == Cuts{12});
    CHECK(mocapseg::split_take_edges(pieces({12, 60}, {0, 1}, 0.3, 23), {}, settings) == Cuts{11});
}

TEST_CASE("a first or last piece the search set off, and that recurs next to it, is joined again") {
    // A and B alternate every 6 clips (72 clips): a cut at 12 or at 60 sets off a piece whose phase the
    // neighbouring segment repeats (discrepancy 0), so the cut goes, and the joined segment gives no
    // cut of its own.
    const mocapseg::KernelBand periodic = test_support::alternating(12, 6, 0.3);
    CHECK(mocapseg::split_take_edges(periodic, {12}, settings).empty());
    CHECK(mocapseg::split_take_edges(periodic, {60}, settings).empty());
    CHECK(mocapseg::split_take_edges(periodic, {12, 60}, settings).empty());
    // A cut inside the take is not the stage's: only the pieces at the two ends are judged.
    CHECK(mocapseg::split_take_edges(periodic, {36}, settings) == Cuts{36});
}

TEST_CASE("the search's edge pieces are judged by the same contrast, and only at the lengths tested") {
    // A 12 | B 60, kernel 0.8 between: the piece differs by 0.4, under 0.45 (joined), over 0.35 (kept).
    const mocapseg::KernelBand close = pieces({12, 60}, {0, 1}, 0.8);
    CHECK(mocapseg::split_take_edges(close, {12}, settings).empty());
    CHECK(mocapseg::split_take_edges(close, {12}, {8, 20, 0.35}) == Cuts{12});
    // At 0.3 between (1.4) the search's cut stands.
    CHECK(mocapseg::split_take_edges(pieces({12, 60}, {0, 1}, 0.3), {12}, settings) == Cuts{12});
    // Pieces shorter than the shortest (6 < 8) or longer than the longest (24 > 20) stay as the search
    // left them, however alike.
    CHECK(mocapseg::split_take_edges(pieces({6, 60}, {0, 1}, 0.8), {6}, settings) == Cuts{6});
    CHECK(mocapseg::split_take_edges(pieces({60, 24}, {1, 0}, 0.8), {60}, settings) == Cuts{60});
    // So does a piece whose neighbour is shorter than the shortest (A 12 | B 6 | A 54, cuts 12 and 18).
    CHECK(mocapseg::split_take_edges(pieces({12, 6, 54}, {0, 1, 0}, 0.8), {12, 18}, settings) == Cuts{12, 18});
}
