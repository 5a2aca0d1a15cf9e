// SPDX-License-Identifier: MIT
#include "mocapseg/stages/label_runs.hpp"

#include <catch2/catch.hpp>

TEST_CASE("label_runs lists the maximal runs in order") {
    REQUIRE(mocapseg::label_runs({}).empty());
    const auto runs = mocapseg::label_runs({1, 1, 2, 2, 2, 1});
    REQUIRE(runs.size() == 3);
    CHECK(runs[0].first == 0);
    CHECK(runs[0].size == 2);
    CHECK(runs[0].label == 1);
    CHECK(runs[1].first == 2);
    CHECK(runs[1].size == 3);
    CHECK(runs[1].label == 2);
    CHECK(runs[2].first == 5);
    CHECK(runs[2].size == 1);
    CHECK(runs[2].label == 1);
}
