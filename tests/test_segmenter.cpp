// SPDX-License-Identifier: MIT
// The whole pipeline: determinism, errors for input that cannot be segmented, and cuts that land
// where a hand-made motion changes.
#include "test_support.hpp"
#include "../fuzz/invariants.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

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

// The paper's method with few clusters (most tests here are about its stages' order).
mocapseg::Options small_options() {
    mocapseg::Options o;
    o.method = mocapseg::Method::paper;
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
    CHECK(r.segments[0].cluster != r.segments[1].cluster);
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
    for (const mocapseg::Method method : {mocapseg::Method::paper, mocapseg::Method::kernel}) {
        mocapseg::Options o;
        o.method = method;
        if (method == mocapseg::Method::paper) o.kmeans.clusters = 4;
        const invariants::Traced a = invariants::traced_segment(x, 120.0, o);
        const invariants::Traced b = invariants::traced_segment(x, 120.0, o);
        CHECK(a.labels_clustered == b.labels_clustered);
        CHECK(a.labels_final == b.labels_final);
        REQUIRE(a.cuts.size() == b.cuts.size());
        for (std::size_t i = 0; i < a.cuts.size(); ++i) {
            CHECK(a.cuts[i].frame == b.cuts[i].frame);
            CHECK((a.cuts[i].score == b.cuts[i].score || (std::isnan(a.cuts[i].score) && std::isnan(b.cuts[i].score))));
        }
    }
}

TEST_CASE("the streaming segmenter equals the matrix entry point") {
    const Eigen::MatrixXd x = two_behaviours(900, 450);
    mocapseg::Trace trace;
    mocapseg::Segmenter s(small_options(), 8, 120.0, &trace);
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = x;
    for (Eigen::Index f = 0; f < rows.rows(); ++f) s.push(rows.row(f).data());
    mocapseg::Segmentation segmentation = s.finish();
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
    SECTION("more clusters than the clips hold a minimum segment for") {
        o.kmeans.clusters = 11;
        REQUIRE_THROWS_WITH(mocapseg::segment(two_behaviours(150, 75), 120.0, o),
                            Contains("clusters m = 11 need at least") && Contains("found 10"));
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
    mocapseg::Options paper;
    paper.method = mocapseg::Method::paper;
    mocapseg::Options o = paper;
    o.filters.median_window = 4;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("median window"));
    o = paper;
    o.filters.mode_window = 0;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("mode window"));
    o = {};
    o.pca.variance_kept = 1.5;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("variance"));
    o = paper;
    o.graph.sigma = -1;
    CHECK_THROWS_WITH(mocapseg::validate(o), Contains("sigma"));
    CHECK_NOTHROW(mocapseg::validate(mocapseg::Options{}));
}

TEST_CASE("segment_file names the file in pipeline errors") {
    mocapseg::Options o;
    o.method = mocapseg::Method::paper;
    o.kmeans.clusters = 1000;  // the sample has 240 clips
    REQUIRE_THROWS_WITH(mocapseg::segment_file(test_support::sample_data("sample.amc"), o),
                        Catch::Contains("sample.amc") && Catch::Contains("clusters m = 1000"));
}

TEST_CASE("library errors name options by their one name, never by a command-line flag") {
    mocapseg::Options o;
    o.method = mocapseg::Method::paper;
    o.filters.median_window = 4;
    CHECK_THROWS_WITH(mocapseg::validate(o),
                      "invalid option 'median_window' (median window): must be odd, from 3 to 10001, got 4");
    o = {};
    o.method = mocapseg::Method::paper;
    o.kmeans.clusters = 11;
    try {
        mocapseg::segment(two_behaviours(150, 75), 120.0, o);
        FAIL("expected an error");
    } catch (const mocapseg::Error& e) {
        CHECK(std::string(e.what()).find("use a smaller option 'm' or option 'min_segment', or a shorter option 'k'") != std::string::npos);
        CHECK(std::string(e.what()).find("--") == std::string::npos);
    }
    CHECK_THROWS_WITH(mocapseg::find_skeleton("/nonexistent/x_01.amc"), Catch::Contains("name one with option 'asf'"));
}

namespace {

// A recording in 14 unit quaternions per frame (the feature layout): behaviour b moves a joint set of
// its own about a pose of its own, so that both the kind of movement and the pose change at a cut.
Eigen::MatrixXd quaternion_behaviours(const std::vector<long>& lengths, double fps) {
    long frames = 0;
    for (const long n : lengths) frames += n;
    Eigen::MatrixXd x(frames, 56);
    long f = 0;
    for (std::size_t b = 0; b < lengths.size(); ++b)
        for (long i = 0; i < lengths[b]; ++i, ++f) {
            const double t = static_cast<double>(f) / fps;
            for (int j = 0; j < 14; ++j) {
                const bool moving = static_cast<int>(j % 4) == static_cast<int>(b % 4);
                const double angle = 0.4 * static_cast<double>(b % 3) + (moving ? 0.6 * std::sin(2.0 * 3.14159 * 1.3 * t + j) : 0.0);
                x.block<1, 4>(f, 4 * j) << std::cos(angle / 2), std::sin(angle / 2) * (j % 2 ? 0.6 : 0.8), 0.0,
                    std::sin(angle / 2) * (j % 2 ? 0.8 : 0.6);
            }
        }
    return x;
}

}  // namespace

TEST_CASE("kernel method: each change is cut once, near it, with a score above the floor") {
    const mocapseg::Options o;   // the defaults: the kernel method
    REQUIRE(o.method == mocapseg::Method::kernel);
    const invariants::Traced r = invariants::traced_segment(quaternion_behaviours({900, 720, 1080}, 120.0), 120.0, o);
    REQUIRE(invariants::result_violation(r, o).empty());
    REQUIRE(r.cuts.size() == 2);
    // Changes after frames 900 and 1620; cuts land on clip boundaries (15 frames) within 0.25 s.
    CHECK(std::abs(r.cuts[0].frame - 901) <= 30);
    CHECK(std::abs(r.cuts[1].frame - 1621) <= 30);
    for (const mocapseg::Cut& cut : r.cuts) {
        CHECK(cut.score >= o.score.floor);
        CHECK(cut.score <= 2.0);
    }
    for (const mocapseg::Segment& s : r.segments) CHECK(s.cluster == -1);   // the kernel method clusters nothing
}

TEST_CASE("kernel method: a recording without change is one segment") {
    const mocapseg::Options o;
    SECTION("10,000 identical frames") {
        const Eigen::MatrixXd held = quaternion_behaviours({1}, 120.0).replicate(10000, 1);
        const invariants::Traced r = invariants::traced_segment(held, 120.0, o);
        CHECK(r.cuts.empty());
        CHECK(r.segments.size() == 1);
    }
    SECTION("all zeros") {
        const invariants::Traced r = invariants::traced_segment(Eigen::MatrixXd::Zero(10000, 56), 120.0, o);
        CHECK(r.cuts.empty());
    }
    SECTION("pure noise (independent random unit quaternions per frame), eight times") {
        // The search does cut noise now and then, where chance lines up; those cuts score 0.05 to
        // 0.16, below the floor (0.3), while the development recordings' weakest true cut scores 0.64.
        for (int seed = 1; seed <= 8; ++seed) {
            std::mt19937_64 random(static_cast<std::uint64_t>(seed));
            std::normal_distribution<double> normal;
            Eigen::MatrixXd noise(10000, 56);
            for (Eigen::Index f = 0; f < noise.rows(); ++f)
                for (int j = 0; j < 14; ++j) {
                    const Eigen::Vector4d q(normal(random), normal(random), normal(random), normal(random));
                    noise.block<1, 4>(f, 4 * j) = q.normalized().transpose();
                }
            const invariants::Traced r = invariants::traced_segment(noise, 120.0, o);
            INFO("seed " << seed);
            CHECK(r.cuts.empty());
        }
    }
    SECTION("one behaviour held for 60 s, longer than the longest segment the search sees whole (20 s)") {
        const invariants::Traced r = invariants::traced_segment(quaternion_behaviours({7200}, 120.0), 120.0, o);
        CHECK(r.cuts.empty());
    }
}

TEST_CASE("kernel method: a frame rate at which a clip would be absurdly long is refused") {
    // 0.125 s at a million frames per second is 125,000 frames a clip.
    REQUIRE_THROWS_WITH(mocapseg::segment(quaternion_behaviours({200}, 120.0), 1e6, mocapseg::Options{}),
                        Catch::Contains("longer than 100000 frames"));
}

TEST_CASE("kernel method: durations follow the frame rate") {
    // The same motion at 120 fps and sampled every 4th frame at 30 fps: clips of 15 and 4 frames.
    const Eigen::MatrixXd x120 = quaternion_behaviours({900, 720, 1080}, 120.0);
    Eigen::MatrixXd x30(x120.rows() / 4, 56);
    for (Eigen::Index f = 0; f < x30.rows(); ++f) x30.row(f) = x120.row(4 * f);
    const mocapseg::Options o;
    const invariants::Traced a = invariants::traced_segment(x120, 120.0, o);
    const invariants::Traced b = invariants::traced_segment(x30, 30.0, o);
    CHECK(b.clips == (b.frames + 3) / 4);
    REQUIRE(a.cuts.size() == b.cuts.size());
    for (std::size_t c = 0; c < a.cuts.size(); ++c) CHECK(std::abs(a.cuts[c].time_s - b.cuts[c].time_s) <= 0.25);
}

namespace {

std::vector<std::string> stages_timed(const mocapseg::StageTimes& times) {
    std::vector<std::string> keys;
    for (const mocapseg::Stage stage : mocapseg::all_stages)
        if (times.ran(stage)) keys.push_back(mocapseg::stage_key(stage));
    return keys;
}

}  // namespace

TEST_CASE("each method times its own stages and no other") {
    mocapseg::Trace kernel_trace, paper_trace;
    mocapseg::Options kernel;
    mocapseg::segment_file(test_support::sample_data("sample.amc"), kernel, {}, &kernel_trace);
    mocapseg::Options paper;
    paper.method = mocapseg::Method::paper;
    mocapseg::segment_file(test_support::sample_data("sample.amc"), paper, {}, &paper_trace);
    CHECK(stages_timed(kernel_trace.times) == std::vector<std::string>{"read", "features", "clip_pca", "clip_kernel",
                                                                       "change_points", "cut_placement", "cut_scores",
                                                                       "behaviours"});
    CHECK(stages_timed(paper_trace.times) == std::vector<std::string>{"read", "features", "clip_pca", "graph", "embedding",
                                                                      "kmeans", "filters", "behaviours"});
    // Features given as a matrix are neither read nor computed.
    mocapseg::Trace matrix_trace;
    mocapseg::segment(two_behaviours(900, 450), 120.0, small_options(), &matrix_trace);
    CHECK(stages_timed(matrix_trace.times).front() == "clip_pca");
}

TEST_CASE("the observer sees each method in its own terms: the kernel and its cuts, or the band and the k-means labels") {
    const Eigen::MatrixXd x = two_behaviours(3000, 1300);
    mocapseg::Trace kernel_trace;
    const mocapseg::Segmentation k = mocapseg::segment(x, 120.0, mocapseg::Options{}, &kernel_trace);
    CHECK(kernel_trace.kernel.clips == k.clips);
    CHECK(kernel_trace.band.clips == 0);
    for (const auto stage : {mocapseg::LabelStage::clustered, mocapseg::LabelStage::median, mocapseg::LabelStage::mode})
        CHECK(kernel_trace.labels(stage).empty());   // it has no k-means and no filters
    CHECK(kernel_trace.labels(mocapseg::LabelStage::final).size() == static_cast<std::size_t>(k.clips));
    REQUIRE(kernel_trace.cuts.kept.cuts.size() == k.cuts.size());
    for (std::size_t c = 0; c < k.cuts.size(); ++c) {
        CHECK(kernel_trace.cuts.kept.cuts[c] * 15 + 1 == k.cuts[c].frame);
        CHECK(kernel_trace.cuts.kept.scores[c] == k.cuts[c].score);
    }
    CHECK(kernel_trace.cuts.floor == 0.3);
    CHECK(kernel_trace.cuts.placed.size() >= k.cuts.size());

    mocapseg::Trace paper_trace;
    const mocapseg::Segmentation p = mocapseg::segment(x, 120.0, small_options(), &paper_trace);
    CHECK(paper_trace.band.clips == p.clips);
    CHECK(paper_trace.kernel.clips == 0);
    CHECK(paper_trace.cuts.placed.empty());
    for (const auto stage : {mocapseg::LabelStage::clustered, mocapseg::LabelStage::median, mocapseg::LabelStage::mode,
                             mocapseg::LabelStage::final})
        CHECK(paper_trace.labels(stage).size() == static_cast<std::size_t>(p.clips));
}

TEST_CASE("a fit gives the kernel method's clip means and the paper method's embedding, each only its own") {
    // 30 frames of 2 features in clips of 15 (0.125 s at 120 fps): clip means by hand.
    Eigen::MatrixXd x(30, 2);
    for (int f = 0; f < 30; ++f) x.row(f) << f, (f < 15 ? 1.0 : -1.0) * f;
    const mocapseg::Fit kernel = mocapseg::fit(x, 120.0, mocapseg::Options{});
    REQUIRE(kernel.clip_means().rows() == 2);
    CHECK(kernel.clip_means()(0, 0) == Approx(7.0));    // mean of 0..14
    CHECK(kernel.clip_means()(1, 0) == Approx(22.0));   // mean of 15..29
    CHECK(kernel.clip_means()(1, 1) == Approx(-22.0));
    CHECK_THROWS_WITH(kernel.embedding(), Catch::Contains("the kernel method has no spectral embedding"));

    const mocapseg::Fit paper = mocapseg::fit(two_behaviours(900, 450), 120.0, small_options());
    CHECK(paper.embedding().vectors.rows() == paper.clips());
    CHECK(paper.embedding().vectors.cols() == 2);   // m
    CHECK_THROWS_WITH(paper.clip_means(), Catch::Contains("the paper's method keeps no clip means"));
}

TEST_CASE("kernel method: durations longer than the recording cost the recording's band, not theirs, with the same cuts") {
    // 2,700 frames (180 clips) of three behaviours. A longest segment, score window or shortest
    // segment of an hour asks for a band of 28,800 clips; the recording can use 179.
    struct BandWidth : mocapseg::Observer {
        int width = 0;
        void on_kernel(const mocapseg::KernelBand& kernel, int) override { width = kernel.width; }
    };
    const Eigen::MatrixXd x = quaternion_behaviours({900, 720, 1080}, 120.0);
    const auto cuts_of = [&](const mocapseg::Options& o, BandWidth& band) {
        std::vector<long> frames;
        for (const mocapseg::Cut& cut : mocapseg::segment(x, 120.0, o, &band).cuts) frames.push_back(cut.frame);
        return frames;
    };
    mocapseg::Options whole;   // a longest segment and score windows as long as the recording: the same search
    whole.change_points.max_segment = 180 * 0.125;
    whole.score.window = 180 * 0.125;
    BandWidth whole_band;
    const std::vector<long> expected = cuts_of(whole, whole_band);
    REQUIRE(expected.size() == 2);
    mocapseg::Options hour = whole;
    hour.change_points.max_segment = 3600;
    hour.score.window = 3600;
    BandWidth hour_band;
    CHECK(cuts_of(hour, hour_band) == expected);
    CHECK(hour_band.width == 179);
    mocapseg::Options shortest;   // a shortest segment of an hour: one segment, in the same small band
    shortest.change_points.min_segment = 3600;
    BandWidth shortest_band;
    CHECK(cuts_of(shortest, shortest_band).empty());
    CHECK(shortest_band.width == 179);
}

TEST_CASE("kernel method: no segment is shorter than the minimum, in frames, whatever moves the cuts") {
    // Three behaviours whose last ends in a short clip (2,707 frames: 180 clips of 15 and one of 7);
    // placement that moves every cut; minimums around the segment lengths.
    const Eigen::MatrixXd x = quaternion_behaviours({900, 720, 1087}, 120.0);
    for (const double minimum : {0.5, 2.0, 5.9, 7.5, 9.0, 12.0}) {
        mocapseg::Options o;
        o.change_points.min_segment = minimum;
        o.change_points.penalty = 0.1;     // many cuts offered
        o.placement.separation = 0.0;      // every cut moves
        o.score.floor = 0.0;
        const mocapseg::Segmentation s = mocapseg::segment(x, 120.0, o);
        INFO("minimum " << minimum << " s");
        for (const mocapseg::Segment& g : s.segments)
            CHECK(g.end_frame - g.start_frame + 1 >= std::min<long>(x.rows(), static_cast<long>(std::ceil(minimum * 120.0))));
    }
}
