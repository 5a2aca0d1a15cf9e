// SPDX-License-Identifier: MIT
// A short behaviour that interrupts a steady one (a jump between two stretches of walking) is cut out;
// the sub-movements of a periodic behaviour, and pieces between unlike or unsteady neighbours, are not.
#include "test_support.hpp"

#include <mocapseg/stages/interruptions.hpp>

namespace {

using Cuts = std::vector<Eigen::Index>;
using test_support::pieces;

// Pieces of 8 to 20 clips, flanks of 32 in blocks of 8, steady below 0.6, contrast 0.5.
const mocapseg::InterruptionClips settings{8, 20, 32, 8, 0.6, 0.5};

mocapseg::InterruptionClips with_contrast(double contrast) {
    mocapseg::InterruptionClips s = settings;
    s.contrast = contrast;
    return s;
}

}  // namespace

TEST_CASE("a short behaviour between two stretches of one steady behaviour is cut out where it begins and ends") {
    // A 40 | B 12 | A 40, kernel 0.3 across: B differs from every stretch of A by 2 - 2 x 0.3 = 1.4. A
    // piece a clip longer takes one A clip (1.19), a clip shorter leaves a B clip in a flank, where the
    // stretch that holds it is nearer (1.16 for 11): the cuts are at B's two ends.
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40}, {0, 1, 0}, 0.3), {}, settings) == Cuts{40, 52});
    CHECK(mocapseg::split_interruptions(pieces({36, 12, 44}, {0, 1, 0}, 0.3), {}, settings) == Cuts{36, 48});
    // Inside a segment of the cuts the same; the cuts already there stay.
    CHECK(mocapseg::split_interruptions(pieces({10, 40, 12, 40}, {2, 0, 1, 0}, 0.3), {10}, settings) == Cuts{10, 50, 62});
}

TEST_CASE("two interruptions of one behaviour are both cut out") {
    // A 40 | B 12 | A 40 | C 12 | A 40: the first found (B) is cut out, then the segment after it is
    // tested again and C is cut out of it.
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40, 12, 40}, {0, 1, 0, 2, 0}, 0.3), {}, settings) == Cuts{40, 52, 92, 104});
}

TEST_CASE("a periodic behaviour's sub-movements are not cut out") {
    // A and B alternate every 6 clips for 120 clips: every piece finds a stretch of the same phase in
    // its flanks (discrepancy 0), so none is unlike its surroundings.
    CHECK(mocapseg::split_interruptions(test_support::alternating(20, 6, 0.3), {}, settings).empty());
}

TEST_CASE("the behaviour around the piece must be steady on each side and the same on both") {
    // Unsteady: A 16 | C 16 | B 12 | A 40. The left flank of B holds A and C (blocks 1.4 apart).
    CHECK(mocapseg::split_interruptions(pieces({16, 16, 12, 40}, {0, 2, 1, 0}, 0.3), {}, settings).empty());
    // Not the same on both sides: A 40 | B 12 | C 40 (A and C 1.4 apart) is two changes, the search's.
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40}, {0, 1, 2}, 0.3), {}, settings).empty());
    // Flanks of 16 clips in blocks of 8: A 5 | B 6 | A 5 around C has two alike halves (5 A + 3 B, 3 B
    // + 5 A), but its three blocks (5 A, 5 B, 1 B + 5 A) show the alternation: not cut. The same C
    // between two steady flanks of 16 A is.
    const mocapseg::InterruptionClips short_flanks{8, 20, 16, 8, 0.6, 0.5};
    CHECK(mocapseg::split_interruptions(pieces({5, 6, 5, 12, 5, 6, 5}, {0, 1, 0, 2, 0, 1, 0}, 0.3), {}, short_flanks).empty());
    CHECK(mocapseg::split_interruptions(pieces({16, 12, 16}, {0, 2, 0}, 0.3, 44), {}, short_flanks) == Cuts{16, 28});
}

TEST_CASE("a piece that differs from the behaviour around it by less than the contrast stays") {
    // Kernel 0.8 across: B differs from A by 2 - 1.6 = 0.4.
    const mocapseg::KernelBand k = pieces({40, 12, 40}, {0, 1, 0}, 0.8);
    CHECK(mocapseg::split_interruptions(k, {}, settings).empty());
    CHECK(mocapseg::split_interruptions(k, {}, with_contrast(0.35)) == Cuts{40, 52});
}

TEST_CASE("an interruption and its flanks lie inside one segment of the cuts") {
    const mocapseg::KernelBand k = pieces({40, 12, 40}, {0, 1, 0}, 0.3);
    // From clip 20 on the left flank of B would start before the segment.
    CHECK(mocapseg::split_interruptions(k, {20}, settings) == Cuts{20});
    CHECK(mocapseg::split_interruptions(k, {40}, settings) == Cuts{40});
}

TEST_CASE("an interruption is tested only where the kernel band holds it with both flanks") {
    // 32 + 12 + 32 = 76 clips. Width 75 holds pieces of 11 at most: [40, 51) leaves B's last clip in the
    // right flank, whose nearest stretch (1 B + 10 A) differs from the piece by 1.16, more than the
    // pieces of 10 (0.90) or 9 (0.62), and the cut comes a clip early. Below 72 no piece of 8 fits.
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40}, {0, 1, 0}, 0.3, 76), {}, settings) == Cuts{40, 52});
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40}, {0, 1, 0}, 0.3, 75), {}, settings) == Cuts{40, 51});
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40}, {0, 1, 0}, 0.3, 71), {}, settings).empty());
}

TEST_CASE("a longest interruption of 0 turns the stage off") {
    mocapseg::InterruptionClips off = settings;
    off.longest = 0;
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40}, {0, 1, 0}, 0.3), {}, off).empty());
    CHECK(mocapseg::split_interruptions(pieces({40, 12, 40}, {0, 1, 0}, 0.3), {30}, off) == Cuts{30});
}
