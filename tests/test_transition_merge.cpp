// SPDX-License-Identifier: MIT
// Transitions: a piece between two cuts shorter than the longest transition becomes one cut.
#include "test_support.hpp"

#include <mocapseg/stages/transition_merge.hpp>

using Cuts = std::vector<Eigen::Index>;

TEST_CASE("a short piece between two cuts becomes one cut at its middle") {
    CHECK(mocapseg::merge_transitions({40, 48, 100}, {10}) == Cuts{44, 100});
    CHECK(mocapseg::merge_transitions({40, 47, 100}, {10}) == Cuts{43, 100});   // the middle rounded down
}

TEST_CASE("a piece as long as the longest transition is a behaviour") {
    CHECK(mocapseg::merge_transitions({40, 50, 100}, {10}) == Cuts{40, 50, 100});
    CHECK(mocapseg::merge_transitions({40, 48, 100}, {0}) == Cuts{40, 48, 100});   // 0: off
}

TEST_CASE("the pieces at the ends are never transitions") {
    // Only what lies between two cuts is a piece here; a 1-clip first or last behaviour stays.
    CHECK(mocapseg::merge_transitions({1}, {10}) == Cuts{1});
    CHECK(mocapseg::merge_transitions({3, 60}, {10}) == Cuts{3, 60});
}

TEST_CASE("a run of short pieces shrinks from the shortest") {
    // Pieces 40-46, 46-52, 52-58 (6 clips each): the first goes (43), then 52-58 (55); 43-55 is 12.
    CHECK(mocapseg::merge_transitions({40, 46, 52, 58}, {10}) == Cuts{43, 55});
    // Shortest first: 18-20 (2) becomes 19, then 19-23 (4) becomes 21, and 10-21 (11) stays.
    CHECK(mocapseg::merge_transitions({10, 18, 20, 23}, {10}) == Cuts{10, 21});
}
