// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"
#include "mocapseg/stages/filters.hpp"
#include "test_support.hpp"

#include <string>
#include <vector>

using Labels = std::vector<int>;

TEST_CASE("adaptive median filter") {
    SECTION("empty and all-equal inputs are unchanged") {
        CHECK(mocapseg::adaptive_median_filter({}, 7).empty());
        CHECK(mocapseg::adaptive_median_filter({4, 4, 4, 4}, 7) == Labels{4, 4, 4, 4});
        CHECK(mocapseg::adaptive_median_filter({9}, 3) == Labels{9});
    }
    SECTION("an impulse in a constant run is replaced by the median at the largest window") {
        // Every window's median equals its minimum 0, so each position ends with zmed = 0.
        CHECK(mocapseg::adaptive_median_filter({0, 0, 0, 5, 0, 0, 0}, 3) == Labels(7, 0));
    }
    SECTION("a ramp keeps inner values; the clipped end windows use the lower median") {
        // Last position: window {4, 5}, lower median 4 = zmin, and 3 is the largest window -> 4.
        CHECK(mocapseg::adaptive_median_filter({1, 2, 3, 4, 5}, 3) == Labels{1, 2, 3, 4, 4});
    }
    SECTION("growing the window at the ends, and extremes replaced by the median") {
        // pos 0: {1,2} fails, {1,2,3} has 1<2<3 but z=1 is its minimum -> 2
        // pos 3: {3,9,5}: 3<5<9, z=9 is the maximum -> 5
        // pos 4: {5,6,9}: z=5 is the minimum -> 6
        // pos 6: {6,7} fails, {5,6,7}: z=7 is the maximum -> 6
        CHECK(mocapseg::adaptive_median_filter({1, 2, 3, 9, 5, 6, 7}, 5) == Labels{2, 2, 3, 5, 6, 6, 6});
    }
    SECTION("the window grows up to max_window") {
        // Position 3 (value 9): window 3 {0,9,0} and window 5 {0,0,9,0,9} have zmed = zmin = 0;
        // window 7 sorted {0,0,0,5,5,9,9} has 0 < 5 < 9 and z = 9 is its maximum -> 5.
        const Labels labels{5, 0, 0, 9, 0, 9, 5};
        CHECK(mocapseg::adaptive_median_filter(labels, 7)[3] == 5);
        CHECK(mocapseg::adaptive_median_filter(labels, 5)[3] == 0);
    }
    SECTION("max_window must be odd and >= 3") {
        for (int bad : {4, 1, 2, -3})
            REQUIRE_THROWS_WITH(mocapseg::adaptive_median_filter({1, 2, 3}, bad),
                                Catch::Contains("adaptive median filter window must be odd and >= 3, found " +
                                                std::to_string(bad)));
    }
}

TEST_CASE("mode filter") {
    SECTION("empty, all-equal, and window 1 leave the input unchanged") {
        CHECK(mocapseg::mode_filter({}, 5).empty());
        CHECK(mocapseg::mode_filter({2, 2, 2}, 5) == Labels{2, 2, 2});
        CHECK(mocapseg::mode_filter({1, 3, 2, 3}, 1) == Labels{1, 3, 2, 3});
    }
    SECTION("a single outlier is replaced") {
        CHECK(mocapseg::mode_filter({1, 1, 2, 1, 1}, 3) == Labels{1, 1, 1, 1, 1});
    }
    SECTION("a tie keeps the current label when it is among the most frequent") {
        // Every (clipped) window of width 3 has all counts equal.
        CHECK(mocapseg::mode_filter({1, 2, 3}, 3) == Labels{1, 2, 3});
    }
    SECTION("a tie without the current label takes the nearest most frequent label") {
        // pos 2: window {1,1,2,3,3}: 1 and 3 tie, the nearest is at pos 1 (distance 1, earlier) -> 1
        CHECK(mocapseg::mode_filter({1, 1, 2, 3, 3}, 5) == Labels{1, 1, 1, 3, 3});
        // pos 3: window {4,2,5,7,7}: 7 is most frequent; the right neighbour at distance 1 has it.
        CHECK(mocapseg::mode_filter({4, 4, 2, 5, 7, 7}, 5)[3] == 7);
        // pos 3: window {6,7,1,2,3,6,7}: 6 and 7 tie; at distance 2, pos 1 (7) comes before pos 5 (6).
        CHECK(mocapseg::mode_filter({6, 7, 1, 2, 3, 6, 7}, 7)[3] == 7);
    }
    SECTION("windows are clipped at the ends") {
        // Window 7 covers the whole sequence everywhere; 2 is the most frequent.
        CHECK(mocapseg::mode_filter({1, 2, 2}, 7) == Labels{2, 2, 2});
        // pos 0: {5,1,1} -> 1; pos 4: {1,1,5} -> 1
        CHECK(mocapseg::mode_filter({5, 1, 1, 1, 5}, 5) == Labels{1, 1, 1, 1, 1});
    }
    SECTION("window must be odd and >= 1") {
        for (int bad : {4, 0, -1})
            REQUIRE_THROWS_WITH(mocapseg::mode_filter({1, 2, 3}, bad),
                                Catch::Contains("mode filter window must be odd and >= 1, found " +
                                                std::to_string(bad)));
    }
}

TEST_CASE("merging of short segments") {
    SECTION("empty, all-equal and min_length 1 leave the input unchanged") {
        CHECK(mocapseg::merge_short_segments({}, 3).empty());
        CHECK(mocapseg::merge_short_segments({7, 7, 7}, 5) == Labels{7, 7, 7});
        CHECK(mocapseg::merge_short_segments({1, 2, 1, 3}, 1) == Labels{1, 2, 1, 3});
    }
    SECTION("a single short run in the middle, at the start, at the end") {
        CHECK(mocapseg::merge_short_segments({1, 1, 1, 2, 1, 1, 1}, 2) == Labels(7, 1));
        CHECK(mocapseg::merge_short_segments({2, 1, 1, 1}, 2) == Labels{1, 1, 1, 1});
        CHECK(mocapseg::merge_short_segments({1, 1, 1, 2}, 2) == Labels{1, 1, 1, 1});
    }
    SECTION("the short run goes to its shorter neighbour, the earlier one on a tie") {
        CHECK(mocapseg::merge_short_segments({1, 1, 1, 2, 3, 3}, 2) == Labels{1, 1, 1, 3, 3, 3});
        CHECK(mocapseg::merge_short_segments({1, 1, 2, 3, 3}, 2) == Labels{1, 1, 1, 3, 3});
    }
    SECTION("the shortest run is merged first, not the earliest short one") {
        // Runs 1:3, 2:2, 3:1, 4:3 with min 3: the single 3 joins the 2s, which then are long enough.
        CHECK(mocapseg::merge_short_segments({1, 1, 1, 2, 2, 3, 4, 4, 4}, 3) == Labels{1, 1, 1, 2, 2, 2, 4, 4, 4});
    }
    SECTION("a merge that makes a run long enough ends its merging") {
        // Runs 1:4, 2:1, 3:2, 4:4 with min 3: the 2 joins the 3s (shorter), making a run of 3.
        CHECK(mocapseg::merge_short_segments({1, 1, 1, 1, 2, 3, 3, 4, 4, 4, 4}, 3) ==
              Labels{1, 1, 1, 1, 3, 3, 3, 4, 4, 4, 4});
    }
    SECTION("relabelling joins the neighbours that now have equal labels") {
        // Runs 1:3, 2:1, 1:1, 3:3 with min 2: the 2 (earliest of the shortest) takes the label of its
        // shorter neighbour, the single 1, and all three 1-runs join into one run of 5.
        CHECK(mocapseg::merge_short_segments({1, 1, 1, 2, 1, 3, 3, 3}, 2) == Labels{1, 1, 1, 1, 1, 3, 3, 3});
    }
    SECTION("merging stops when a single run is left") {
        CHECK(mocapseg::merge_short_segments({1, 2}, 5) == Labels{2, 2});
        CHECK(mocapseg::merge_short_segments({1, 2, 2, 3}, 10) == Labels{2, 2, 2, 2});
    }
    SECTION("min_length must be >= 1") {
        REQUIRE_THROWS_WITH(mocapseg::merge_short_segments({1, 2}, 0),
                            Catch::Contains("merge_short_segments min_length must be >= 1, found 0"));
    }
}
