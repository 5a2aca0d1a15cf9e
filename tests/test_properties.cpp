// SPDX-License-Identifier: MIT
// Properties of the whole pipeline on generated motions of every awkward length (1, k-1, k, k+1
// frames and random ones), random m and K, held poses and huge angles: the outcome is either a
// result that satisfies every invariant of fuzz/invariants.hpp (cuts strictly increasing and
// inside the recording, segments covering every frame exactly once, labels in range, no NaN in the
// band) or the documented mocapseg::Error -- never NaN, a crash or a hang. A fixed-seed generator
// keeps every run the same.
#include "test_support.hpp"

#include "../fuzz/invariants.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/features/extractor.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

constexpr int kJoints = 14;  // the paper's feature joints: 56 feature values per frame
constexpr double kPi = 3.14159265358979323846;

// splitmix64: fully specified, so the generated motions are the same with every standard library.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    double uniform(double low, double high) { return low + (high - low) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
    int between(int low, int high) { return low + static_cast<int>(next() % static_cast<std::uint64_t>(high - low + 1)); }
    int odd_between(int low, int high) { return low + 2 * between(0, (high - low) / 2); }

private:
    std::uint64_t state_;
};

// Euler angles (degrees, x y z per joint) of a motion made of a few behaviours, each its own
// oscillation per joint and axis around an offset that is `offset_scale` degrees large.
Eigen::MatrixXd motion_angles(Random& random, long frames, double offset_scale) {
    Eigen::MatrixXd angles(frames, 3 * kJoints);
    const int behaviours = random.between(1, 4);
    std::vector<long> starts{0};
    for (int b = 1; b < behaviours; ++b) starts.push_back(static_cast<long>(random.uniform(0.0, 1.0) * static_cast<double>(frames)));
    std::sort(starts.begin(), starts.end());
    for (int b = 0; b < behaviours; ++b) {
        const long end = b + 1 < behaviours ? starts[static_cast<std::size_t>(b) + 1] : frames;
        for (Eigen::Index c = 0; c < angles.cols(); ++c) {
            const double amplitude = random.uniform(0.0, 60.0);
            const double hertz = random.uniform(0.3, 3.0);
            const double phase = random.uniform(0.0, 2.0 * kPi);
            const double offset = random.uniform(-1.0, 1.0) * offset_scale;
            for (long f = starts[static_cast<std::size_t>(b)]; f < end; ++f)
                angles(f, c) = offset + amplitude * std::sin(2.0 * kPi * hertz * static_cast<double>(f) / 120.0 + phase) +
                               random.uniform(-0.2, 0.2);
        }
    }
    return angles;
}

// The feature rows of those angles: one unit quaternion per joint, rotation x first, then y, then z.
Eigen::MatrixXd features_of(const Eigen::MatrixXd& angles) {
    Eigen::MatrixXd features(angles.rows(), 4 * kJoints);
    const std::vector<int> xyz{0, 1, 2};
    for (Eigen::Index f = 0; f < angles.rows(); ++f)
        for (int j = 0; j < kJoints; ++j) {
            const double values[3] = {angles(f, 3 * j), angles(f, 3 * j + 1), angles(f, 3 * j + 2)};
            const Eigen::Quaterniond q = mocapseg::quaternion_from_euler(xyz, values, true);
            features.block<1, 4>(f, 4 * j) << q.w(), q.x(), q.y(), q.z();
        }
    return features;
}

mocapseg::Options random_options(Random& random) {
    mocapseg::Options o;
    o.clips.length = random.between(2, 20);
    o.kmeans.clusters = random.between(1, 8);
    o.graph.neighbours = random.between(1, 12);
    o.graph.sigma = random.uniform(0.3, 20.0);
    o.pca.variance_kept = random.uniform(0.5, 1.0);
    o.filters.median_window = random.odd_between(3, 9);
    o.filters.mode_window = random.odd_between(1, 9);
    o.filters.min_segment = random.between(1, 10);
    o.kmeans.restarts = random.between(1, 3);
    o.kmeans.seed = random.next();
    // Half the runs use the kernel method, with the same clip length and random durations in seconds.
    if (random.between(0, 1) == 1) {
        mocapseg::Options k;   // the paper's fields left at their defaults: validate() refuses them set
        k.pca = o.pca;
        k.kernel.clip_duration = o.clips.length / 120.0;
        k.kernel.pose_window = random.uniform(0.0, 3.0);
        k.kernel.pose_weight = random.uniform(0.0, 5.0);
        k.change_points.penalty = random.uniform(0.01, 3.0);
        k.change_points.min_segment = random.uniform(0.01, 2.0);
        k.change_points.max_segment = random.uniform(0.01, 10.0);
        k.placement.window = random.uniform(0.0, 2.0);
        k.placement.guard = random.uniform(0.0, 1.0);
        // Every cut moves, a random gate, or none moves.
        const int gate = random.between(0, 2);
        k.placement.separation = gate == 0 ? 0.0 : gate == 1 ? random.uniform(0.0, 40.0) : 1e6;
        k.score.window = random.uniform(0.01, 3.0);
        k.score.floor = random.uniform(0.0, 0.5);
        return k;
    }
    o.method = mocapseg::Method::paper;
    return o;
}

int frames_per_clip(const mocapseg::Options& o) { return invariants::clip_length(o, 120.0); }

// The frame counts that sit on the edges of the clip arithmetic for clip length k, and a random one.
std::vector<long> awkward_lengths(Random& random, int k) {
    return {1, k - 1L, k, k + 1L, 2L * k - 1, 2L * k, 2L * k + 1, random.between(3 * k, 40 * k)};
}

long clips_of(long frames, int k) { return (frames + k - 1) / k; }

std::vector<double> band_entries(const mocapseg::SimilarityBand& band) {
    std::vector<double> entries;
    for (Eigen::Index i = 0; i < band.clips; ++i)
        for (int d = 1; d <= band.width; ++d) entries.push_back(band.at(i, d));
    return entries;
}

// Segments `features` and checks the outcome: the result's invariants, or the documented error
// for too few clips / more clusters than clips. Returns whether a result came out.
bool segments_validly(const Eigen::MatrixXd& features, const mocapseg::Options& options) {
    const long frames = static_cast<long>(features.rows());
    const long clips = clips_of(frames, frames_per_clip(options));
    INFO(mocapseg::method_name(options.method) << " method, frames " << frames << ", k " << frames_per_clip(options) << ", m " << options.kmeans.clusters << ", K "
                   << options.graph.neighbours << ", sigma " << options.graph.sigma << ", min_segment " << options.filters.min_segment);
    if (clips < 2) {
        REQUIRE_THROWS_AS(mocapseg::segment(features, 120.0, options), mocapseg::Error);
        REQUIRE_THROWS_WITH(mocapseg::segment(features, 120.0, options),
                            Catch::Contains("too few frames to segment: " + std::to_string(frames) + " frames make " +
                                            std::to_string(clips) + " clip(s)"));
        return false;
    }
    const long needed = static_cast<long>(options.kmeans.clusters) * options.filters.min_segment;
    if (options.method == mocapseg::Method::paper && needed > clips) {
        REQUIRE_THROWS_AS(mocapseg::segment(features, 120.0, options), mocapseg::Error);
        REQUIRE_THROWS_WITH(mocapseg::segment(features, 120.0, options),
                            Catch::Contains("clusters m = " + std::to_string(options.kmeans.clusters) +
                                            " need at least m x min_segment = " + std::to_string(needed) +
                                            " clips (one segment of option 'min_segment' clips each), found " +
                                            std::to_string(clips)));
        return false;
    }
    const invariants::Traced r = invariants::traced_segment(features, 120.0, options);
    REQUIRE(r.frames == frames);
    REQUIRE(r.clips == clips);
    const std::string problem = invariants::result_violation(r, options);
    INFO(problem);
    REQUIRE(problem.empty());
    return true;
}

}  // namespace

TEST_CASE("random motions of awkward lengths give a valid result or the documented error") {
    Random random(20240607);
    int results = 0;
    int errors = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const mocapseg::Options options = random_options(random);
        for (const long frames : awkward_lengths(random, frames_per_clip(options))) {
            const Eigen::MatrixXd features = features_of(motion_angles(random, frames, 30.0));
            (segments_validly(features, options) ? results : errors) += 1;
        }
    }
    // Both outcomes really happened: 1, k-1 and k frames make one clip, so at least 3 errors a trial.
    CHECK(errors >= 120);
    CHECK(results >= 40);
}

TEST_CASE("the edges of the clip arithmetic, by hand") {
    mocapseg::Options options;
    options.method = mocapseg::Method::paper;
    options.clips.length = 15;
    options.kmeans.clusters = 2;
    options.filters.min_segment = 1;
    Random random(7);
    const auto features = [&](long frames) { return features_of(motion_angles(random, frames, 30.0)); };
    REQUIRE_THROWS_WITH(mocapseg::segment(features(1), 120.0, options), Catch::Contains("1 frames make 1 clip(s) of 15"));
    REQUIRE_THROWS_WITH(mocapseg::segment(features(14), 120.0, options), Catch::Contains("14 frames make 1 clip(s) of 15"));
    REQUIRE_THROWS_WITH(mocapseg::segment(features(15), 120.0, options), Catch::Contains("15 frames make 1 clip(s) of 15"));
    // 16 frames: a clip of 15 and a clip of 1 (a single frame has no variance: an empty basis).
    const invariants::Traced r = invariants::traced_segment(features(16), 120.0, options);
    CHECK(r.clips == 2);
    CHECK(r.segments.front().start_frame == 1);
    CHECK(r.segments.back().end_frame == 16);
    CHECK(invariants::result_violation(r, options).empty());
    options.kmeans.clusters = 3;
    REQUIRE_THROWS_WITH(mocapseg::segment(features(30), 120.0, options),
                        Catch::Contains("clusters m = 3 need at least m x min_segment = 3 clips") && Catch::Contains("found 2"));
    CHECK(invariants::result_violation(invariants::traced_segment(features(31), 120.0, options), options).empty());
}

TEST_CASE("a sigma whose band width would not fit an int is refused, not undefined behaviour") {
    Random random(13);
    const Eigen::MatrixXd features = features_of(motion_angles(random, 90, 30.0));
    mocapseg::Options options;
    options.method = mocapseg::Method::paper;
    options.kmeans.clusters = 2;
    options.graph.sigma = 1e10;  // ceil(3 sigma) is far above INT_MAX
    REQUIRE_THROWS_WITH(mocapseg::segment(features, 120.0, options),
                        Catch::Contains("invalid option 'sigma' (sigma): must be a positive number of clips, at most 1e6, got 1e+10"));
    options.graph.sigma = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(mocapseg::segment(features, 120.0, options), Catch::Contains("got nan"));
}

TEST_CASE("held poses: a motion that never moves, or moves between still poses") {
    Random random(99);
    for (int trial = 0; trial < 6; ++trial) {
        mocapseg::Options options = random_options(random);
        if (options.method == mocapseg::Method::paper) options.kmeans.clusters = std::min(options.kmeans.clusters, 3);
        const long frames = random.between(4 * frames_per_clip(options), 30 * frames_per_clip(options));
        Eigen::MatrixXd angles = motion_angles(random, frames, 30.0);
        const long still_until = trial % 2 == 0 ? frames : frames / 2;  // all still, or the first half
        for (long f = 1; f < still_until; ++f) angles.row(f) = angles.row(0);
        const Eigen::MatrixXd features = features_of(angles);
        REQUIRE(segments_validly(features, options));
        if (still_until == frames) {
            // Every clip of a still motion is alike: every band entry is the similarity 1, and so is
            // every entry of the kernel (the same motion and the same pose).
            const invariants::Traced r = invariants::traced_segment(features, 120.0, options);
            CHECK(r.band.clips + r.kernel.clips == r.clips);   // one of them, the method's
            for (Eigen::Index i = 0; i < r.band.clips; ++i)
                for (int d = 1; d <= r.band.width && i + d < r.band.clips; ++d) CHECK(r.band.at(i, d) == 1.0);
            for (Eigen::Index i = 0; i < r.kernel.clips; ++i)
                for (int d = 1; d <= r.kernel.width && i + d < r.kernel.clips; ++d) CHECK(r.kernel.at(i, d) == Approx(1.0).margin(1e-5));
        }
    }
}

TEST_CASE("huge angles (1e6 degrees and beyond) give unit quaternions and valid results") {
    const std::vector<int> xyz{0, 1, 2};
    for (const double angle : {1e6, -1e6, 123456789.0, 1e15, 1e300, -std::numeric_limits<double>::max()}) {
        const double angles[3] = {angle, -0.5 * angle, angle / 3.0};
        const Eigen::Quaterniond q = mocapseg::quaternion_from_euler(xyz, angles, true);
        INFO(angle);
        REQUIRE(q.coeffs().allFinite());
        CHECK(q.norm() == Approx(1.0).epsilon(1e-12));
        CHECK(q.w() >= 0.0);
    }
    // A full turn is no turn, however many turns came before: 1e6 degrees = 2777 turns + 280 degrees.
    const double million[1] = {1e6};
    const double remainder[1] = {280.0};
    const Eigen::Quaterniond a = mocapseg::quaternion_from_euler({2}, million, true);
    const Eigen::Quaterniond b = mocapseg::quaternion_from_euler({2}, remainder, true);
    CHECK(std::abs(a.dot(b)) == Approx(1.0).epsilon(1e-9));

    Random random(1000000);
    for (int trial = 0; trial < 6; ++trial) {
        mocapseg::Options options = random_options(random);
        const long frames = random.between(3 * frames_per_clip(options), 30 * frames_per_clip(options));
        segments_validly(features_of(motion_angles(random, frames, 1e6)), options);
    }
}

TEST_CASE("non-finite features, and frame rates that would make times non-finite, are refused") {
    Random random(3);
    Eigen::MatrixXd features = features_of(motion_angles(random, 60, 30.0));
    mocapseg::Options options;
    options.method = mocapseg::Method::paper;
    options.kmeans.clusters = 2;
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        Eigen::MatrixXd broken = features;
        broken(41, 5) = bad;
        REQUIRE_THROWS_WITH(mocapseg::segment(broken, 120.0, options),
                            Catch::Contains("features of frame 42 are not finite (value 5)"));
    }
    REQUIRE_THROWS_WITH(mocapseg::segment(features, std::numeric_limits<double>::quiet_NaN(), options),
                        Catch::Contains("frame rate must be positive and finite, got nan"));
    // 60 frames at 1e-308 fps would end at 6e309 s: infinite times, refused before any are made.
    REQUIRE_THROWS_WITH(mocapseg::segment(features, 1e-308, options),
                        Catch::Contains("frame rate 1e-308 is too small: the times of 60 frames overflow"));
}

TEST_CASE("streaming and in-memory segmentation agree, and every run is the same") {
    Random random(11);
    for (int trial = 0; trial < 4; ++trial) {
        mocapseg::Options options = random_options(random);
        if (options.method == mocapseg::Method::paper) {
            options.kmeans.clusters = std::min(options.kmeans.clusters, 4);
            options.filters.min_segment = std::min(options.filters.min_segment, 2);   // m x min_segment <= 8 clips
        }
        const long frames = random.between(8 * frames_per_clip(options), 40 * frames_per_clip(options));
        const Eigen::MatrixXd features = features_of(motion_angles(random, frames, 30.0));
        const invariants::Traced whole = invariants::traced_segment(features, 120.0, options);
        mocapseg::Trace trace;
        mocapseg::Segmenter streaming(options, static_cast<int>(features.cols()), 120.0, &trace);
        for (Eigen::Index f = 0; f < features.rows(); ++f) {
            const Eigen::VectorXd row = features.row(f).transpose();
            streaming.push(row.data());
        }
        mocapseg::Segmentation segmentation = streaming.finish();
        const invariants::Traced streamed = invariants::traced(std::move(segmentation), trace);
        CHECK(streamed.labels_clustered == whole.labels_clustered);
        CHECK(streamed.labels_final == whole.labels_final);
        CHECK(band_entries(streamed.band) == band_entries(whole.band));
        CHECK(streamed.kernel.prefix == whole.kernel.prefix);
        CHECK(invariants::traced_segment(features, 120.0, options).labels_final == whole.labels_final);
    }
}

namespace {

// The sample skeleton's bones, each with its dof count, in the order of data/sample.asf: an AMC
// frame of `angles` puts joint j's three angles on the j-th of the 14 feature bones, zeros elsewhere.
std::string amc_text(const Eigen::MatrixXd& angles) {
    static const std::vector<std::pair<std::string, int>> bones{
        {"root", 6},      {"lowerback", 3}, {"upperback", 3}, {"thorax", 3},   {"lowerneck", 3},
        {"upperneck", 3}, {"head", 3},      {"rhumerus", 3},  {"rradius", 1},  {"lhumerus", 3},
        {"lradius", 1},   {"rfemur", 3},    {"rtibia", 1},    {"lfemur", 3},   {"ltibia", 1}};
    std::string text = ":FULLY-SPECIFIED\n:DEGREES\n";
    char number[32];
    for (Eigen::Index f = 0; f < angles.rows(); ++f) {
        text += std::to_string(f + 1) + "\n";
        for (std::size_t b = 0; b < bones.size(); ++b) {
            text += bones[b].first;
            for (int d = 0; d < bones[b].second; ++d) {
                const double value = b == 0 ? 0.0 : angles(f, static_cast<Eigen::Index>(3 * (b - 1) + static_cast<std::size_t>(d)));
                std::snprintf(number, sizeof number, " %.17g", value);
                text += number;
            }
            text += "\n";
        }
    }
    return text;
}

}  // namespace

TEST_CASE("files with huge angles and held poses go through the readers to a valid result") {
    namespace fs = std::filesystem;
    const fs::path folder = fs::temp_directory_path() / ("mocapseg-properties-" + std::to_string(::getpid()));
    fs::create_directories(folder);
    mocapseg::InputOptions input;
    input.asf = test_support::sample_data("sample.asf");
    mocapseg::Options paper;   // each method with its own options: validate() refuses the other's
    paper.method = mocapseg::Method::paper;
    paper.clips.length = 5;
    paper.kmeans.clusters = 2;
    paper.filters.min_segment = 2;
    const mocapseg::Options kernel;
    Random random(5);
    for (const double scale : {1e6, 0.0}) {
        Eigen::MatrixXd angles = motion_angles(random, 200, scale);
        if (scale == 0.0)
            for (Eigen::Index f = 1; f < angles.rows(); ++f) angles.row(f) = angles.row(0);
        const fs::path path = folder / (scale > 0 ? "huge.amc" : "still.amc");
        std::ofstream(path, std::ios::binary) << amc_text(angles);
        for (const mocapseg::Options& options : {paper, kernel}) {
            const mocapseg::Method method = options.method;
            INFO(path.string() << ", " << mocapseg::method_name(method) << " method");
            const invariants::Traced r = invariants::traced_segment_file(path.string(), options, input);
            CHECK(r.frames == 200);
            CHECK(invariants::result_violation(r, options).empty());
            // Without change the kernel method makes one segment.
            if (method == mocapseg::Method::kernel && scale == 0.0) CHECK(r.cuts.empty());
        }
    }
    // One frame is a recording too short to segment, and the error names the file.
    const fs::path one = folder / "one.amc";
    std::ofstream(one, std::ios::binary) << amc_text(motion_angles(random, 1, 1e6));
    REQUIRE_THROWS_WITH(mocapseg::segment_file(one.string(), paper, input),
                        Catch::Contains(one.string() + ": too few frames to segment: 1 frames"));
    fs::remove_all(folder);
}
