// SPDX-License-Identifier: MIT
// The halves of a periodic behaviour: runs of short pieces that recur lose the cuts between them.
#include "test_support.hpp"

#include <mocapseg/stages/cycle_merge.hpp>

namespace {

using Cuts = std::vector<Eigen::Index>;
using test_support::pieces;

}  // namespace

TEST_CASE("the discrepancy of two separate blocks is 2 - 2 x the kernel between them") {
    // Blocks 0-9 (label 0), 10-19 (1), 20-29 (0 again) with kernel 0.3 between labels 0 and 1.
    const mocapseg::KernelBand k = pieces({10, 10, 10}, {0, 1, 0}, 0.3);
    CHECK(mocapseg::discrepancy(k, 0, 10, 10, 20) == Approx(1.4));
    CHECK(mocapseg::discrepancy(k, 0, 10, 20, 30) == Approx(0.0).margin(1e-6));   // the same label, apart
    // Blocks of unequal size: 4 clips of label 0 against 20 clips, half of each label: within 1 and
    // (200 + 200 + 2 x 100 x 0.3) / 400 = 0.65, between (40 + 40 x 0.3) / 80 = 0.65: 1 + 0.65 - 1.3.
    CHECK(mocapseg::discrepancy(k, 6, 10, 10, 30) == Approx(0.35));
}

TEST_CASE("three short pieces whose first and last recur are one behaviour") {
    // Pieces of 16 clips: A B A' with A' as A; B unlike both (0.2).
    const mocapseg::KernelBand k = pieces({16, 16, 16}, {0, 1, 0}, 0.2);
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.6}).empty());
    // Pieces longer than a half-cycle may be: the cuts stay.
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {15, 0.6}) == Cuts{16, 32});
    // Longest 0 turns the stage off.
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {0, 0.6}) == Cuts{16, 32});
}

TEST_CASE("a short behaviour between two long alike ones keeps both its cuts") {
    // Walk (40 clips), throw (12), walk (40): the walks recur, but they are no half-cycles.
    const mocapseg::KernelBand k = pieces({40, 12, 40}, {0, 1, 0}, 0.1);
    CHECK(mocapseg::merge_cycles(k, {40, 52}, {28, 0.6}) == Cuts{40, 52});
}

TEST_CASE("a long alternation loses every inner cut and keeps the cuts around it") {
    // X (40), then A B A B A of 12 clips each, then Y (40); X and Y unlike everything (0.1), A and B 0.3.
    const mocapseg::KernelBand k = pieces({40, 12, 12, 12, 12, 12, 40}, {2, 0, 1, 0, 1, 0, 3},
                                          [](int a, int b) { return a < 2 && b < 2 ? 0.3 : 0.1; });
    CHECK(mocapseg::merge_cycles(k, {40, 52, 64, 76, 88, 100}, {28, 0.6}) == Cuts{40, 100});
}

TEST_CASE("a piece recurs only below the similarity") {
    // A B A' where A' is like A at 0.75: discrepancy 1 + 1 - 1.5 = 0.5.
    const mocapseg::KernelBand k = pieces({16, 16, 16}, {0, 1, 2}, [](int a, int b) { return a + b == 2 ? 0.75 : 0.2; });
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.6}).empty());
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.4}) == Cuts{16, 32});
}

TEST_CASE("pieces that do not fit the kernel band together are never merged") {
    const mocapseg::KernelBand k = pieces({16, 16, 16}, {0, 1, 0}, 0.2, 40);
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.6}) == Cuts{16, 32});   // 48 clips > width 40
}
