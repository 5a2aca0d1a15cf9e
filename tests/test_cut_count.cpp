// SPDX-License-Identifier: MIT
// Exactly n cuts: hand-made embeddings whose best cuts are known, and the pipeline's Fit, whose own
// count gives its own cuts back.
#include "test_support.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/pipeline/segmenter.hpp>
#include <mocapseg/stages/cut_count.hpp>

#include <algorithm>
#include <cmath>

namespace {

// Rows 0-29 near (0, 0), 30-59 near (1, 0), 60-89 near (1, 1): the best 2 cuts are at rows 30 and 60,
// and the best single cut at 30 or 60 (equal cost, so the earlier: both halves of a tie are checked).
Eigen::MatrixXd three_blocks() {
    Eigen::MatrixXd x(90, 2);
    for (int r = 0; r < 90; ++r) {
        const double jitter = 0.01 * std::sin(1.7 * r);
        x(r, 0) = (r >= 30 ? 1.0 : 0.0) + jitter;
        x(r, 1) = (r >= 60 ? 1.0 : 0.0) - jitter;
    }
    return x;
}

Eigen::MatrixXd centres() {
    Eigen::MatrixXd c(3, 2);
    c << 0, 0, 1, 0, 1, 1;
    return c;
}

std::vector<mocapseg::LabelRun> runs_at(const std::vector<Eigen::Index>& starts, Eigen::Index rows) {
    std::vector<mocapseg::LabelRun> runs;
    for (std::size_t i = 0; i < starts.size(); ++i) {
        const Eigen::Index end = i + 1 < starts.size() ? starts[i + 1] : rows;
        runs.push_back({starts[i], end - starts[i], static_cast<int>(i % 3)});
    }
    return runs;
}

std::vector<Eigen::Index> starts_of(const std::vector<mocapseg::LabelRun>& runs) {
    std::vector<Eigen::Index> starts;
    for (const mocapseg::LabelRun& run : runs) starts.push_back(run.first);
    return starts;
}

}  // namespace

TEST_CASE("too many cuts are merged away where the embedding does not change") {
    const auto runs = mocapseg::with_cut_count(three_blocks(), runs_at({0, 10, 30, 45, 60, 75}, 90), centres(), 2, 5);
    CHECK(starts_of(runs) == std::vector<Eigen::Index>{0, 30, 60});
    REQUIRE(runs.size() == 3);
    CHECK(runs[0].size == 30);
    CHECK(runs[2].size == 30);
}

TEST_CASE("too few cuts are added where the embedding changes, labelled by the nearest centre") {
    const auto runs = mocapseg::with_cut_count(three_blocks(), runs_at({0}, 90), centres(), 2, 5);
    CHECK(starts_of(runs) == std::vector<Eigen::Index>{0, 30, 60});
    REQUIRE(runs.size() == 3);
    CHECK(runs[0].label == 0);
    CHECK(runs[1].label == 1);
    CHECK(runs[2].label == 2);
}

TEST_CASE("every count from 0 to rows - 1 gives that many cuts covering every row once") {
    const Eigen::MatrixXd x = three_blocks();
    for (long cuts = 0; cuts < 90; ++cuts) {
        const auto runs = mocapseg::with_cut_count(x, runs_at({0, 30, 60}, 90), centres(), cuts, 20);
        REQUIRE(runs.size() == static_cast<std::size_t>(cuts + 1));
        Eigen::Index next = 0;
        for (const mocapseg::LabelRun& run : runs) {
            CHECK(run.first == next);
            CHECK(run.size >= 1);
            next = run.first + run.size;
        }
        CHECK(next == 90);
    }
}

TEST_CASE("the count the runs already have returns them unchanged, impossible counts are errors") {
    const auto given = runs_at({0, 12, 30, 77}, 90);
    const auto same = mocapseg::with_cut_count(three_blocks(), given, centres(), 3, 5);
    CHECK(starts_of(same) == starts_of(given));
    CHECK_THROWS_WITH(mocapseg::with_cut_count(three_blocks(), given, centres(), 90, 5),
                      "cannot place 90 cuts in 90 clips: from 0 to 89 cuts fit");
    CHECK_THROWS_AS(mocapseg::with_cut_count(three_blocks(), given, centres(), -1, 5), mocapseg::Error);
}

TEST_CASE("a Fit gives segment_file's result, its own count back, and fewer cuts only by removing some") {
    const std::string path = test_support::sample_data("sample.amc");
    const mocapseg::Options options;
    const mocapseg::Segmentation direct = mocapseg::segment_file(path, options);
    const mocapseg::Fit fit = mocapseg::fit_file(path, options);
    const mocapseg::Segmentation own = fit.segment();
    REQUIRE(own.cuts.size() == direct.cuts.size());
    std::vector<long> own_cuts;
    for (std::size_t i = 0; i < own.cuts.size(); ++i) {
        CHECK(own.cuts[i].frame == direct.cuts[i].frame);
        own_cuts.push_back(own.cuts[i].frame);
    }
    const mocapseg::Segmentation same = fit.segment(static_cast<long>(own.cuts.size()));
    for (std::size_t i = 0; i < own.cuts.size(); ++i) CHECK(same.cuts[i].frame == own.cuts[i].frame);

    const mocapseg::Segmentation fewer = fit.segment(2);
    REQUIRE(fewer.cuts.size() == 2);
    for (const mocapseg::Cut& cut : fewer.cuts)
        CHECK(std::find(own_cuts.begin(), own_cuts.end(), cut.frame) != own_cuts.end());
    const mocapseg::Segmentation more = fit.segment(static_cast<long>(own.cuts.size()) + 3);
    REQUIRE(more.cuts.size() == own.cuts.size() + 3);
    REQUIRE(more.segments.size() == more.cuts.size() + 1);
    CHECK(more.segments.back().end_frame == own.frames);
}
