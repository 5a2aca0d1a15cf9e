// SPDX-License-Identifier: MIT
// The halves of a periodic behaviour: runs of short pieces that recur lose the cuts between them.
#include "test_support.hpp"

#include <mocapseg/stages/cycle_merge.hpp>

namespace {

using Cuts = std::vector<Eigen::Index>;

// Clips labelled by `label`; kernel 1 inside a label, `alike(a, b)` between labels a and b.
template <class Label, class Alike>
mocapseg::KernelBand labelled(Eigen::Index clips, int width, Label label, Alike alike) {
    return test_support::make_kernel(clips, width, [&](Eigen::Index i, int d) {
        const int a = label(i), b = label(i + d);
        return a == b ? 1.0 : alike(a, b);
    });
}

// Label of clip i for pieces of the given lengths, labelled in turn by `names`.
int piece_label(Eigen::Index i, const std::vector<Eigen::Index>& lengths, const std::vector<int>& names) {
    for (std::size_t p = 0; p < lengths.size(); ++p) {
        if (i < lengths[p]) return names[p];
        i -= lengths[p];
    }
    return names.back();
}

}  // namespace

TEST_CASE("the discrepancy of two separate blocks is 2 - 2 x the kernel between them") {
    // Blocks 0-9 (label 0), 10-19 (1), 20-29 (0 again) with kernel 0.3 between labels 0 and 1.
    const auto label = [](Eigen::Index i) { return (i / 10) % 2; };
    const mocapseg::KernelBand k = labelled(30, 29, label, [](int, int) { return 0.3; });
    CHECK(mocapseg::discrepancy(k, 0, 10, 10, 20) == Approx(1.4));
    CHECK(mocapseg::discrepancy(k, 0, 10, 20, 30) == Approx(0.0).margin(1e-6));   // the same label, apart
    // Blocks of unequal size: 4 clips of label 0 against 20 clips, half of each label: within 1 and
    // (200 + 200 + 2 x 100 x 0.3) / 400 = 0.65, between (40 + 40 x 0.3) / 80 = 0.65: 1 + 0.65 - 1.3.
    CHECK(mocapseg::discrepancy(k, 6, 10, 10, 30) == Approx(0.35));
}

TEST_CASE("three short pieces whose first and last recur are one behaviour") {
    // Pieces of 16 clips: A B A' with A' as A; B unlike both (0.2).
    const std::vector<Eigen::Index> lengths{16, 16, 16};
    const mocapseg::KernelBand k = labelled(48, 47, [&](Eigen::Index i) { return piece_label(i, lengths, {0, 1, 0}); },
                                            [](int, int) { return 0.2; });
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.6}).empty());
    // Pieces longer than a half-cycle may be: the cuts stay.
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {15, 0.6}) == Cuts{16, 32});
    // Longest 0 turns the stage off.
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {0, 0.6}) == Cuts{16, 32});
}

TEST_CASE("a short behaviour between two long alike ones keeps both its cuts") {
    // Walk (40 clips), throw (12), walk (40): the walks recur, but they are no half-cycles.
    const std::vector<Eigen::Index> lengths{40, 12, 40};
    const mocapseg::KernelBand k = labelled(92, 91, [&](Eigen::Index i) { return piece_label(i, lengths, {0, 1, 0}); },
                                            [](int, int) { return 0.1; });
    CHECK(mocapseg::merge_cycles(k, {40, 52}, {28, 0.6}) == Cuts{40, 52});
}

TEST_CASE("a long alternation loses every inner cut and keeps the cuts around it") {
    // X (40), then A B A B A of 12 clips each, then Y (40); X and Y unlike everything (0.1), A and B 0.3.
    const std::vector<Eigen::Index> lengths{40, 12, 12, 12, 12, 12, 40};
    const std::vector<int> names{2, 0, 1, 0, 1, 0, 3};
    const mocapseg::KernelBand k = labelled(140, 139, [&](Eigen::Index i) { return piece_label(i, lengths, names); },
                                            [](int a, int b) { return a < 2 && b < 2 ? 0.3 : 0.1; });
    CHECK(mocapseg::merge_cycles(k, {40, 52, 64, 76, 88, 100}, {28, 0.6}) == Cuts{40, 100});
}

TEST_CASE("a piece recurs only below the similarity") {
    // A B A' where A' is like A at 0.75: discrepancy 1 + 1 - 1.5 = 0.5.
    const std::vector<Eigen::Index> lengths{16, 16, 16};
    const mocapseg::KernelBand k = labelled(48, 47, [&](Eigen::Index i) { return piece_label(i, lengths, {0, 1, 2}); },
                                            [](int a, int b) { return a + b == 2 ? 0.75 : 0.2; });
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.6}).empty());
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.4}) == Cuts{16, 32});
}

TEST_CASE("pieces that do not fit the kernel band together are never merged") {
    const std::vector<Eigen::Index> lengths{16, 16, 16};
    const mocapseg::KernelBand k = labelled(48, 40, [&](Eigen::Index i) { return piece_label(i, lengths, {0, 1, 0}); },
                                            [](int, int) { return 0.2; });
    CHECK(mocapseg::merge_cycles(k, {16, 32}, {20, 0.6}) == Cuts{16, 32});   // 48 clips > width 40
}
