// The whole pipeline: determinism, errors for input that cannot be segmented, and cuts that land
// where a hand-made motion changes.
#include "test_support.hpp"
#include "../fuzz/invariants.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <cmath>
#include <limits>

namespace {

// 8 feature dimensions; the first `change` frames oscillate in dimensions 0-3, the rest in 4-7, so
// their clip subspaces are orthogonal and the only sensible cut is at frame change + 1.
Eigen::MatrixXd two_behaviours(int frames, int change) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(frames, 8);
    for (int f = 0; f < frames; ++f) {
        const int base = f < change ? 0 : 4;
        for (int c = 0; c < 4; ++c) x(f, base + c) = std::sin(0.3 * f + 1.1 * c) * (1.0 + 0.1 * c) + 0.05 * std::cos(2.3 * f * (c + 1));
    }
    return x;
}

mocapseg::Options small_options() {
    mocapseg::Options o;
    o.kmeans.clusters = 2;
    o.filters.min_segment = 5;
    return o;
}

}  // namespace

TEST_CASE("a motion that changes once is cut once, at the change") {
    const invariants::Traced r = invariants::traced_segment(two_behaviours(1500, 750), 120.0, small_options());
    REQUIRE(r.frames == 1500);
    REQUIRE(r.clips == 100);
    REQUIRE(r.cuts.size() == 1);
    CHECK(r.cuts[0].frame == 751);  // clip 50 starts at frame 50 * 15 + 1
    CHECK(r.cuts[0].time_s == Approx(750.0 / 120.0));
    REQUIRE(r.segments.size() == 2);
    CHECK(r.segments[0].start_frame == 1);
    CHECK(r.segments[0].end_frame == 750);
    CHECK(r.segments[1].start_frame == 751);
    CHECK(r.segments[1].end_frame == 1500);
    CHECK(r.segments[1].end_s == Approx(1500.0 / 120.0));
    CHECK(r.segments[0].label != r.segments[1].label);
}

TEST_CASE("the last clip is shorter and the segments cover every frame exactly once") {
    const invariants::Traced r = invariants::traced_segment(two_behaviours(1507, 700), 120.0, small_options());
    REQUIRE(r.clips == 101);  // 100 full clips and one of 7 frames
    REQUIRE_FALSE(r.segments.empty());
    CHECK(r.segments.front().start_frame == 1);
    CHECK(r.segments.back().end_frame == 1507);
    for (std::size_t s = 1; s < r.segments.size(); ++s) CHECK(r.segments[s].start_frame == r.segments[s - 1].end_frame + 1);
    CHECK(r.labels_clustered.size() == 101);
    CHECK(r.labels_final.size() == 101);
}

TEST_CASE("the same input and options give the same result") {
    const Eigen::MatrixXd x = two_behaviours(3000, 1300);
    mocapseg::Options o;
    o.kmeans.clusters = 4;
    const invariants::Traced a = invariants::traced_segment(x, 120.0, o);
    const invariants::Traced b = invariants::traced_segment(x, 120.0, o);
    CHECK(a.labels_clustered == b.labels_clustered);
    CHECK(a.labels_final == b.labels_final);
    REQUIRE(a.cuts.size() == b.cuts.size());
    for (std::size_t i = 0; i < a.cuts.size(); ++i) CHECK(a.cuts[i].frame == b.cuts[i].frame);
}

TEST_CASE("the streaming segmenter equals the matrix entry point") {
    const Eigen::MatrixXd x = two_behaviours(900, 450);
    mocapseg::Trace trace;
    mocapseg::Segmenter s(small_options(), 8, &trace);
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = x;
    for (Eigen::Index f = 0; f < rows.rows(); ++f) s.push(rows.row(f).data());
    mocapseg::Segmentation segmentation = s.finish(120.0);
    const invariants::Traced streamed = invariants::traced(std::move(segmentation), trace);
    const invariants::Traced whole = invariants::traced_segment(x, 120.0, small_options());
    CHECK(streamed.labels_final == whole.labels_final);
    CHECK(streamed.band.values == whole.band.values);
    CHECK(streamed.band.compact_values == whole.band.compact_values);
    CHECK(streamed.band.stored() == static_cast<std::size_t>(streamed.clips * streamed.band.width));
}

TEST_CASE("input that cannot be segmented is refused with a clear error") {
    using Catch::Contains;
    mocapseg::Options o = small_options();
    SECTION("a single clip") {
        REQUIRE_THROWS_WITH(mocapseg::segment(two_behaviours(15, 15), 120.0, o), Contains("too few frames") && Contains("1 clip"));
    }
    SECTION("more clusters than clips") {
        o.kmeans.clusters = 11;
        REQUIRE_THROWS_WITH(mocapseg::segment(two_behaviours(150, 75), 120.0, o),
                            Contains("clusters m = 11") && Contains("number of clips (10)"));
    }
    SECTION("NaN in the features") {
        Eigen::MatrixXd x = two_behaviours(300, 150);
        x(37, 2) = std::numeric_limits<double>::quiet_NaN();
        REQUIRE_THROWS_WITH(mocapseg::segment(x, 120.0, o), Contains("frame 38"));
    }
    SECTION("clip length below 2") {
        o.clips.length = 1;
        REQUIRE_THROWS_WITH(mocapseg::segment(two_behaviours(300, 150), 120.0, o), Contains("clip length k"));
    }
    SECTION("a non-positive frame rate") {
        REQUIRE_THROWS_AS(mocapseg::segment(two_behaviours(300, 150), 0.0, o), mocapseg::Error);
    }
}

TEST_CASE("option validation names the option") {
    using Catch::Contains;
    mocapseg::Options o;
    o.filters.median_window = 4;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("median window"));
    o = {};
    o.filters.mode_window = 0;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("mode window"));
    o = {};
    o.pca.variance_kept = 1.5;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("variance"));
    o = {};
    o.graph.sigma = -1;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("sigma"));
    CHECK_NOTHROW(mocapseg::validate(mocapseg::Options{}));
}

TEST_CASE("segment_file names the file in pipeline errors") {
    mocapseg::Options o;
    o.kmeans.clusters = 1000;  // the sample has 240 clips
    REQUIRE_THROWS_WITH(mocapseg::segment_file(test_support::sample_data("sample.amc"), o),
                        Catch::Contains("sample.amc") && Catch::Contains("clusters m = 1000"));
}
