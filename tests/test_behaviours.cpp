// SPDX-License-Identifier: MIT
#include "detail/behaviour_grouping.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/pipeline/segmenter.hpp"
#include "mocapseg/stages/behaviours.hpp"

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kClip = 15;
constexpr double kFps = 120.0;

// A motion of `frames` frames of dimension d: feature `joint` swings as sin(2 pi f t) with the given
// amplitude around `pose`, everything else holds `pose`, plus a tiny deterministic wobble on feature
// `(joint + 1) % d` so that clips have a well-defined second axis.
Eigen::MatrixXd swing(long frames, int d, int joint, double amplitude, double hz, double pose, double phase = 0.0) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Constant(frames, d, pose);
    for (long f = 0; f < frames; ++f) {
        const double t = static_cast<double>(f) / kFps;
        x(f, joint) += amplitude * std::sin(2 * kPi * hz * t + phase);
        x(f, (joint + 1) % d) += 0.01 * amplitude * std::cos(2 * kPi * 3.1 * hz * t);
    }
    return x;
}

// Feeds `motion` clip by clip, as the segmenter does.
mocapseg::BehaviourSummariser summarise_all(const Eigen::MatrixXd& motion, long max_blocks = 4096) {
    mocapseg::BehaviourSummariser s(static_cast<int>(motion.cols()), kClip, max_blocks);
    for (long first = 0; first < motion.rows(); first += kClip) {
        const long n = std::min<long>(kClip, motion.rows() - first);
        const auto frames = motion.middleRows(first, n);
        s.add_clip(frames, mocapseg::clip_pca(frames, 0.9));
    }
    return s;
}

Eigen::MatrixXd concat(const std::vector<Eigen::MatrixXd>& parts) {
    Eigen::Index rows = 0;
    for (const auto& p : parts) rows += p.rows();
    Eigen::MatrixXd x(rows, parts.front().cols());
    Eigen::Index at = 0;
    for (const auto& p : parts) {
        x.middleRows(at, p.rows()) = p;
        at += p.rows();
    }
    return x;
}

// Summaries of consecutive segments of `lengths` frames each.
std::vector<mocapseg::SegmentSummary> summaries(const Eigen::MatrixXd& motion, const std::vector<long>& lengths) {
    const mocapseg::BehaviourSummariser s = summarise_all(motion);
    std::vector<mocapseg::SegmentSummary> out;
    long first = 1;
    for (long n : lengths) {
        out.push_back(s.summarise(first, first + n - 1, kFps, 0.5));
        first += n;
    }
    return out;
}

mocapseg::SegmentSummary summary(std::vector<float> pose, std::vector<float> motion, std::vector<float> subspace) {
    mocapseg::SegmentSummary s;
    s.pose = std::move(pose);
    s.motion = std::move(motion);
    s.subspace = std::move(subspace);
    return s;
}

}  // namespace

TEST_CASE("the header's example: walk, jump, walk in one recording is behaviours 0, 1, 0") {
    // "walk" swings feature 0 at 1 Hz, "jump" feature 5 at 2 Hz around another pose; 5 s each.
    const int d = 8;
    const Eigen::MatrixXd motion = concat({swing(600, d, 0, 0.3, 1.0, 0.1), swing(600, d, 5, 0.3, 2.0, 0.4),
                                           swing(600, d, 0, 0.3, 1.0, 0.1, 0.7)});
    const auto ids = mocapseg::group_summaries({summaries(motion, {600, 600, 600})});
    REQUIRE(ids.size() == 1);
    CHECK(ids[0] == std::vector<int>{0, 1, 0});
}

TEST_CASE("identical segments get one behaviour, however many") {
    const Eigen::MatrixXd once = swing(480, 6, 2, 0.2, 1.5, 0.0);
    const Eigen::MatrixXd motion = concat({once, once, once, once});
    const auto ids = mocapseg::group_summaries({summaries(motion, {480, 480, 480, 480})});
    CHECK(ids[0] == std::vector<int>{0, 0, 0, 0});
}

TEST_CASE("clearly different motions get different behaviours, numbered by first appearance") {
    const int d = 12;
    // Four motions: different joints, and one joint at rest in two poses far apart.
    const Eigen::MatrixXd a = swing(480, d, 0, 0.3, 1.0, 0.0), b = swing(480, d, 4, 0.3, 1.0, 0.0),
                          c = swing(480, d, 8, 0.3, 1.0, 0.0), e = swing(480, d, 8, 0.3, 1.0, 0.5);
    const Eigen::MatrixXd motion = concat({c, a, c, b, e, a});
    const auto ids = mocapseg::group_summaries({summaries(motion, {480, 480, 480, 480, 480, 480})});
    CHECK(ids[0] == std::vector<int>{0, 1, 0, 2, 3, 1});
}

TEST_CASE("the number of behaviours follows the data, not a fixed count") {
    const int d = 10;
    std::vector<Eigen::MatrixXd> parts;
    std::vector<long> lengths;
    for (int k = 0; k < 7; ++k) {   // seven distinct motions, each twice
        parts.push_back(swing(360, d, k, 0.3, 1.0, 0.0));
        parts.push_back(swing(360, d, k, 0.3, 1.0, 0.0, 1.0));
        lengths.insert(lengths.end(), {360, 360});
    }
    const auto ids = mocapseg::group_summaries({summaries(concat(parts), lengths)});
    CHECK(ids[0] == std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6});
}

TEST_CASE("speed does not make another behaviour, pose does") {
    const int d = 8;
    // The same swing at twice the amplitude and frequency: the motion profile is a multiple of the first.
    const Eigen::MatrixXd slow = swing(600, d, 3, 0.2, 1.0, 0.0), fast = swing(600, d, 3, 0.4, 2.0, 0.0),
                          shifted = swing(600, d, 3, 0.2, 1.0, 0.6);
    const auto ids = mocapseg::group_summaries({summaries(concat({slow, fast, shifted}), {600, 600, 600})});
    CHECK(ids[0] == std::vector<int>{0, 0, 1});
}

TEST_CASE("across recordings the same motion is named alike even with a shifted pose") {
    const int d = 8;
    // Recording 2 is recording 1's behaviours in another order, every feature offset by 0.5 (another
    // subject's calibration), plus one behaviour recording 1 does not have.
    const Eigen::MatrixXd a1 = swing(480, d, 0, 0.3, 1.0, 0.0), b1 = swing(480, d, 4, 0.3, 2.0, 0.0);
    const Eigen::MatrixXd a2 = swing(480, d, 0, 0.3, 1.0, 0.5), b2 = swing(480, d, 4, 0.3, 2.0, 0.5),
                          c2 = swing(480, d, 6, 0.3, 1.0, 0.5);
    const auto first = summaries(concat({a1, b1}), {480, 480});
    const auto second = summaries(concat({b2, c2, a2}), {480, 480, 480});
    // The pose shift alone is beyond what one recording calls alike.
    CHECK(mocapseg::within_dissimilarity(first[0], second[2], {}) > 1.0);
    const auto ids = mocapseg::group_summaries({first, second});
    REQUIRE(ids.size() == 2);
    CHECK(ids[0] == std::vector<int>{0, 1});
    CHECK(ids[1] == std::vector<int>{1, 2, 0});
}

TEST_CASE("a batch only renames: it never changes how one recording is grouped") {
    const int d = 10;
    std::vector<std::vector<mocapseg::SegmentSummary>> recordings;
    for (int r = 0; r < 3; ++r) {
        std::vector<Eigen::MatrixXd> parts;
        for (int k : {r, r + 3, r, 7 - r, r + 3}) parts.push_back(swing(360, d, k, 0.3, 1.0 + 0.3 * r, 0.1 * r));
        recordings.push_back(summaries(concat(parts), {360, 360, 360, 360, 360}));
    }
    const auto together = mocapseg::group_summaries(recordings);
    for (std::size_t r = 0; r < recordings.size(); ++r) {
        const auto alone = mocapseg::group_summaries({recordings[r]});
        // Same partition: two segments share an id alone exactly when they share one in the batch.
        for (std::size_t i = 0; i < alone[0].size(); ++i)
            for (std::size_t j = 0; j < alone[0].size(); ++j)
                CHECK((alone[0][i] == alone[0][j]) == (together[r][i] == together[r][j]));
    }
}

TEST_CASE("subspace distance: 0 for the same directions, 1 for orthogonal ones, (e1.v)^2 in between") {
    // One clip each: the projector is a a^T, so <P_A, P_B> = (a.b)^2.
    const int d = 4;
    const auto one_clip = [&](const Eigen::Vector4d& axis) {
        mocapseg::BehaviourSummariser s(d, kClip);
        mocapseg::ClipBasis basis;
        basis.axes = axis.normalized();
        basis.weights = Eigen::VectorXd::Ones(1);
        s.add_clip(Eigen::MatrixXd::Zero(kClip, d), basis);
        return s.summarise(1, kClip, kFps, 0.0);
    };
    const auto e1 = one_clip({1, 0, 0, 0}), e2 = one_clip({0, 1, 0, 0}), v = one_clip({1, 1, 0, 0});
    CHECK(mocapseg::subspace_distance(e1, e1) == Approx(0.0).margin(1e-6));
    CHECK(mocapseg::subspace_distance(e1, e2) == Approx(1.0).margin(1e-6));
    CHECK(mocapseg::subspace_distance(e1, v) == Approx(0.5).margin(0.01));   // 8-bit axes: ~0.4% error
    CHECK(mocapseg::subspace_distance(v, e2) == Approx(0.5).margin(0.01));
}

TEST_CASE("within dissimilarity: motion cosine over its scale plus pose distance over its scale") {
    // motion (1, 0) vs (1, 1): cos = 1/sqrt(2); pose (0, 0) vs (0.3, 0.4): distance 0.5.
    const auto a = summary({0, 0}, {1, 0}, {1, 0, 0, 0}), b = summary({0.3f, 0.4f}, {1, 1}, {1, 0, 0, 0});
    mocapseg::BehaviourOptions o;
    o.motion_scale = 0.2;
    o.pose_scale = 0.25;
    const double expected = (1 - 1 / std::sqrt(2.0)) / 0.2 + 0.5 / 0.25;
    CHECK(mocapseg::within_dissimilarity(a, b, o) == Approx(expected).epsilon(1e-6));
    CHECK(mocapseg::within_dissimilarity(b, a, o) == Approx(expected).epsilon(1e-6));
    CHECK(mocapseg::within_dissimilarity(a, a, o) == Approx(0.0).margin(1e-12));
    // Still segments: alike to each other, unlike a moving one with the same pose.
    const auto still = summary({0, 0}, {0, 0}, {0, 0, 0, 1});
    CHECK(mocapseg::within_dissimilarity(still, still, o) == 0.0);
    CHECK(mocapseg::within_dissimilarity(still, a, o) == Approx(1 / 0.2));
}

TEST_CASE("summaries: mean pose and mean step are exact, and the size does not grow with the segment") {
    const int d = 4;
    Eigen::MatrixXd x(90, d);
    // Steps of 1, 2, 0 per frame; feature 3 is 100 during the first clip only.
    for (int f = 0; f < 90; ++f) x.row(f) << f, 2.0 * f, 5.0, f < kClip ? 100.0 : 0.0;
    const mocapseg::BehaviourSummariser s = summarise_all(x);
    const mocapseg::SegmentSummary all = s.summarise(1, 90, kFps, 0.0);
    CHECK(all.pose[0] == Approx(44.5));
    CHECK(all.pose[1] == Approx(89.0));
    CHECK(all.pose[2] == Approx(5.0));
    CHECK(all.motion[0] == Approx(1.0));
    CHECK(all.motion[1] == Approx(2.0));
    CHECK(all.motion[2] == Approx(0.0).margin(1e-9));
    CHECK(all.pose[3] == Approx(1500.0 / 90));
    const mocapseg::SegmentSummary part = s.summarise(16, 45, kFps, 0.0);   // clips 2 and 3 exactly
    CHECK(part.pose[0] == Approx(29.5));
    CHECK(all.subspace.size() == static_cast<std::size_t>(d * (d + 1) / 2 + 1));
    CHECK(part.subspace.size() == all.subspace.size());
    // Trimming 0.1 s (12 frames) of frames 1..90 leaves 13..78: the whole clips 2..5 (16..75), so
    // neither the first clip's 100s nor the last clip's frames count.
    const mocapseg::SegmentSummary trimmed = s.summarise(1, 90, kFps, 0.1);
    CHECK(trimmed.pose[0] == Approx(44.5));
    CHECK(trimmed.pose[3] == Approx(0.0).margin(1e-9));
    CHECK(s.summarise(1, 60, kFps, 0.1).pose[0] == Approx(29.5));   // 13..48: clips 2, 3 (values 15..44)
}

TEST_CASE("summaries stay close when the blocks coarsen for long recordings") {
    const int d = 6;
    const Eigen::MatrixXd motion = concat({swing(3000, d, 1, 0.3, 1.0, 0.0), swing(3000, d, 4, 0.3, 1.0, 0.2)});
    const mocapseg::BehaviourSummariser fine = summarise_all(motion);
    const mocapseg::BehaviourSummariser coarse = summarise_all(motion, 16);   // 400 clips in 16 blocks
    for (const auto* s : {&fine, &coarse}) CHECK(s->clips() == 400);
    const auto a = fine.summarise(1, 3000, kFps, 0.5), b = coarse.summarise(1, 3000, kFps, 0.5);
    for (int k = 0; k < d; ++k) CHECK(b.pose[static_cast<std::size_t>(k)] == Approx(a.pose[static_cast<std::size_t>(k)]).margin(0.01));
    CHECK(mocapseg::within_dissimilarity(a, b, {}) < 0.1);
    const auto ids = mocapseg::group_summaries(
        {{coarse.summarise(1, 3000, kFps, 0.5), coarse.summarise(3001, 6000, kFps, 0.5)}});
    CHECK(ids[0] == std::vector<int>{0, 1});
}

TEST_CASE("a held pose is alike only to another held pose") {
    const int d = 4;
    const Eigen::MatrixXd held = Eigen::MatrixXd::Constant(300, d, 0.2);
    const auto s = summaries(concat({held, swing(300, d, 1, 0.3, 1.0, 0.2), held}), {300, 300, 300});
    CHECK(s[0].subspace.back() == 1.0f);
    CHECK(mocapseg::subspace_distance(s[0], s[2]) == 0.0);
    CHECK(mocapseg::subspace_distance(s[0], s[1]) == 1.0);
    CHECK(mocapseg::group_summaries({s})[0] == std::vector<int>{0, 1, 0});
}

TEST_CASE("empty input, one segment, and results that are the same on every run") {
    using Recordings = std::vector<std::vector<mocapseg::SegmentSummary>>;
    CHECK(mocapseg::group_summaries(Recordings{}).empty());
    CHECK(mocapseg::group_summaries(Recordings{{}, {}}) == std::vector<std::vector<int>>{{}, {}});
    const auto s = summaries(swing(600, 5, 0, 0.3, 1.0, 0.0), {600});
    CHECK(mocapseg::group_summaries(Recordings{{}, s}) == std::vector<std::vector<int>>{{}, {0}});
    const auto many = summaries(concat({swing(500, 5, 0, 0.3, 1.0, 0.0), swing(500, 5, 2, 0.3, 1.0, 0.0),
                                        swing(500, 5, 0, 0.3, 1.1, 0.05)}),
                                {500, 500, 500});
    CHECK(mocapseg::group_summaries({many, s}) == mocapseg::group_summaries({many, s}));
}

TEST_CASE("errors: frames outside the recording, summaries of different sizes, bad options") {
    const mocapseg::BehaviourSummariser s = summarise_all(swing(100, 4, 0, 0.3, 1.0, 0.0));
    CHECK_THROWS_WITH(s.summarise(0, 10, kFps, 0.5), Catch::Contains("expected frames within 1..100, found 0..10"));
    CHECK_THROWS_WITH(s.summarise(50, 101, kFps, 0.5), Catch::Contains("found 50..101"));
    CHECK_THROWS_WITH(s.summarise(20, 19, kFps, 0.5), Catch::Contains("found 20..19"));
    const auto four = summaries(swing(300, 4, 0, 0.3, 1.0, 0.0), {300});
    const auto five = summaries(swing(300, 5, 0, 0.3, 1.0, 0.0), {300});
    CHECK_THROWS_WITH(mocapseg::group_summaries({four, five}),
                      Catch::Contains("expected a pose of 4 values in every summary, found 5 (recording 2, segment 1)"));
    mocapseg::BehaviourOptions bad;
    bad.pose_scale = 0.0;
    CHECK_THROWS_WITH(mocapseg::group_summaries({four}, bad), Catch::Contains("'behaviour_pose_scale' (behaviour pose scale): must be above 0"));
    bad = {};
    bad.cross_threshold = 1.5;
    CHECK_THROWS_WITH(mocapseg::check_fields(bad), Catch::Contains("'behaviour_cross_threshold' (behaviour cross threshold): must be from 0 to 1, got 1.5"));
    mocapseg::BehaviourSummariser wrong(4, kClip);
    CHECK_THROWS_WITH(wrong.add_clip(Eigen::MatrixXd::Zero(16, 4), {}), Catch::Contains("expected a clip of 1..15 frames"));
}

TEST_CASE("group_behaviours on segmentations sets every segment's behaviour from its summaries") {
    const int d = 6;
    const Eigen::MatrixXd a = swing(480, d, 0, 0.3, 1.0, 0.0), b = swing(480, d, 3, 0.3, 1.0, 0.0);
    mocapseg::Segmentation first, second;
    first.summaries = summaries(concat({a, b}), {480, 480});
    second.summaries = summaries(concat({b, b, a}), {480, 480, 480});
    first.segments.resize(2);
    second.segments.resize(3);
    mocapseg::group_behaviours({&first, &second});
    CHECK(first.segments[0].behaviour == 0);
    CHECK(first.segments[1].behaviour == 1);
    CHECK(second.segments[0].behaviour == 1);
    CHECK(second.segments[1].behaviour == 1);
    CHECK(second.segments[2].behaviour == 0);
    second.segments.resize(2);
    CHECK_THROWS_WITH(mocapseg::group_behaviours({&first, &second}),
                      Catch::Contains("expected one summary per segment, found 3 summaries for 2 segments (recording 2)"));
}

namespace {

using Batch = std::vector<std::vector<mocapseg::SegmentSummary>>;

std::vector<std::vector<int>> group_within(const Batch& batch, const mocapseg::BehaviourOptions& options,
                                           std::size_t exact_segments, std::size_t chunk_groups) {
    std::vector<const std::vector<mocapseg::SegmentSummary>*> pointers;
    for (const auto& recording : batch) pointers.push_back(&recording);
    mocapseg::detail::GroupingLimits limits;
    limits.exact_segments = exact_segments;
    limits.exact_groups = limits.chunk_groups = chunk_groups;
    return mocapseg::detail::group_summaries(pointers, options, limits);
}

// True when the ids are numbered by first appearance: each new id is one more than the largest before.
bool numbered_by_first_appearance(const std::vector<std::vector<int>>& ids) {
    int next = 0;
    for (const auto& recording : ids)
        for (const int id : recording) {
            if (id > next) return false;
            if (id == next) ++next;
        }
    return true;
}

// True when segments i and j of `part` share an id in `a` exactly when they do in `b`.
bool same_partition(const std::vector<int>& a, const std::vector<int>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < a.size(); ++j)
            if ((a[i] == a[j]) != (b[i] == b[j])) return false;
    return true;
}

// A random batch as in the definition test above: positive unit subspaces (so every pair distance is in
// [0, 1] and the mean of a group's pairs is 1 - <mean_A, mean_B>), poses and motions in 4 dimensions.
Batch random_batch(std::mt19937_64& random, std::size_t recordings, std::size_t max_segments) {
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const auto unit = [&](std::size_t size, bool positive) {
        std::vector<float> v(size);
        double norm = 0.0;
        for (float& x : v) {
            x = static_cast<float>(positive ? uniform(random) : uniform(random) - 0.5);
            norm += static_cast<double>(x) * x;
        }
        for (float& x : v) x = static_cast<float>(x / std::sqrt(norm));
        return v;
    };
    Batch batch(recordings);
    for (auto& recording : batch)
        for (std::size_t i = 0, n = 1 + static_cast<std::size_t>(uniform(random) * static_cast<double>(max_segments)); i < n; ++i) {
            std::vector<float> pose = unit(4, false);
            for (float& x : pose) x *= static_cast<float>(uniform(random));
            recording.push_back(summary(pose, unit(4, false), unit(11, true)));   // 4 x 5 / 2 + 1 subspace values
        }
    return batch;
}

// Scales for random_batch()'s spread, so that its groups are neither all one nor all apart.
mocapseg::BehaviourOptions random_batch_options() {
    mocapseg::BehaviourOptions options;
    options.motion_scale = 0.5;
    options.pose_scale = 0.6;
    options.cross_threshold = 0.3;
    return options;
}

}  // namespace

namespace {

// Average linkage by its definition, for the test below: clusters as lists of items, the closest pair
// (mean of `distance` over their members' pairs, from scratch every time) merged first while that mean
// is at most `limit`. O(n^4); only for small n.
template <class Distance>
std::vector<std::vector<std::size_t>> average_linkage(std::vector<std::vector<std::size_t>> clusters, Distance distance,
                                                      double limit) {
    for (;;) {
        double least = std::numeric_limits<double>::infinity();
        std::size_t best_a = 0, best_b = 0;
        for (std::size_t a = 0; a < clusters.size(); ++a)
            for (std::size_t b = a + 1; b < clusters.size(); ++b) {
                double sum = 0.0;
                for (std::size_t i : clusters[a])
                    for (std::size_t j : clusters[b]) sum += distance(i, j);
                const double mean = sum / static_cast<double>(clusters[a].size() * clusters[b].size());
                if (mean < least) {
                    least = mean;
                    best_a = a;
                    best_b = b;
                }
            }
        if (!(least <= limit)) return clusters;
        clusters[best_a].insert(clusters[best_a].end(), clusters[best_b].begin(), clusters[best_b].end());
        clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(best_b));
    }
}

}  // namespace

TEST_CASE("grouping gives the clusters of average linkage by its definition, on random summaries") {
    std::mt19937_64 random(2026);
    const mocapseg::BehaviourOptions options = random_batch_options();
    for (int trial = 0; trial < 30; ++trial) {
        const std::size_t recordings = 1 + static_cast<std::size_t>(trial % 5);
        const Batch batch = random_batch(random, recordings, 12);
        const std::vector<std::vector<int>> ids = mocapseg::group_summaries(batch, options);
        // Step 1 by definition, then step 2 on its groups (a group spans the recordings of its members).
        std::vector<std::vector<std::size_t>> groups;   // items as (recording << 16) | segment
        for (std::size_t r = 0; r < recordings; ++r) {
            std::vector<std::vector<std::size_t>> singles;
            for (std::size_t i = 0; i < batch[r].size(); ++i) singles.push_back({i});
            for (const auto& cluster : average_linkage(singles, [&](std::size_t i, std::size_t j) {
                     return mocapseg::within_dissimilarity(batch[r][i], batch[r][j], options);
                 }, 1.0)) {
                std::vector<std::size_t> items;
                for (std::size_t i : cluster) items.push_back((r << 16) | i);
                groups.push_back(items);
            }
        }
        const auto item = [&](std::size_t key) -> const mocapseg::SegmentSummary& { return batch[key >> 16][key & 0xFFFF]; };
        std::vector<std::vector<std::size_t>> singles_of_groups;   // step 2 clusters groups: items are group indices
        for (std::size_t g = 0; g < groups.size(); ++g) singles_of_groups.push_back({g});
        const auto share = [&](std::size_t a, std::size_t b) {
            for (std::size_t x : groups[a])
                for (std::size_t y : groups[b])
                    if ((x >> 16) == (y >> 16)) return true;
            return false;
        };
        // Between groups the linkage is the mean over their segments' pairs; groups sharing a recording never merge.
        std::vector<std::vector<std::size_t>> merged = singles_of_groups;
        for (;;) {
            double least = std::numeric_limits<double>::infinity();
            std::size_t best_a = 0, best_b = 0;
            for (std::size_t a = 0; a < merged.size(); ++a)
                for (std::size_t b = a + 1; b < merged.size(); ++b) {
                    bool shared = false;
                    double sum = 0.0, pairs = 0.0;
                    for (std::size_t ga : merged[a])
                        for (std::size_t gb : merged[b]) {
                            shared = shared || share(ga, gb);
                            for (std::size_t x : groups[ga])
                                for (std::size_t y : groups[gb]) {
                                    sum += mocapseg::subspace_distance(item(x), item(y));
                                    pairs += 1.0;
                                }
                        }
                    if (!shared && sum / pairs < least) {
                        least = sum / pairs;
                        best_a = a;
                        best_b = b;
                    }
                }
            if (!(least <= options.cross_threshold)) break;
            merged[best_a].insert(merged[best_a].end(), merged[best_b].begin(), merged[best_b].end());
            merged.erase(merged.begin() + static_cast<std::ptrdiff_t>(best_b));
        }
        // The same partition of every segment of the batch.
        std::map<std::size_t, std::size_t> expected;   // item -> its final cluster
        for (std::size_t c = 0; c < merged.size(); ++c)
            for (std::size_t g : merged[c])
                for (std::size_t x : groups[g]) expected[x] = c;
        INFO("trial " << trial);
        for (std::size_t r = 0; r < recordings; ++r)
            for (std::size_t i = 0; i < batch[r].size(); ++i)
                for (std::size_t s = 0; s < recordings; ++s)
                    for (std::size_t j = 0; j < batch[s].size(); ++j)
                        CHECK((ids[r][i] == ids[s][j]) == (expected[(r << 16) | i] == expected[(s << 16) | j]));
    }
}


TEST_CASE("across recordings, groups reduced chunk by chunk give the hand-computed behaviours when alike is clear-cut") {
    // Three motions, each with its own subspace (orthogonal to the others) and motion profile, done by
    // twelve recordings in different orders, every recording's poses shifted (another subject).
    // Recording 0 does motions 2, 0, 1, so by first appearance motion 2 is behaviour 0, motion 0 is 1
    // and motion 1 is 2, in every recording; a motion repeated in one recording is one group there.
    const std::vector<std::vector<float>> subspace{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
    const std::vector<std::vector<float>> motion{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const std::vector<std::vector<int>> orders{{2, 0, 1}, {0, 1}, {1, 1, 2}, {2}, {0, 2, 0, 1}, {1, 0},
                                               {2, 1}, {0}, {1, 2, 0}, {0, 0}, {2, 0}, {1}};
    const int behaviour_of_motion[] = {1, 2, 0};
    Batch batch;
    std::vector<std::vector<int>> expected;
    for (std::size_t r = 0; r < orders.size(); ++r) {
        const float shift = 0.05f * static_cast<float>(r);
        auto& recording = batch.emplace_back();
        auto& ids = expected.emplace_back();
        for (const int m : orders[r]) {
            recording.push_back(summary({shift, shift, shift}, motion[static_cast<std::size_t>(m)], subspace[static_cast<std::size_t>(m)]));
            ids.push_back(behaviour_of_motion[m]);
        }
    }
    CHECK(mocapseg::group_summaries(batch) == expected);
    for (const std::size_t chunk : {2, 3, 4, 7}) {
        INFO("chunks of " << chunk << " groups");
        CHECK(group_within(batch, {}, 2048, chunk) == expected);
    }
}

TEST_CASE("across recordings in chunks, a batch only renames, ids follow first appearance, and the exact stopping rule holds once one chunk holds all") {
    std::mt19937_64 random(77);
    const mocapseg::BehaviourOptions options = random_batch_options();
    int stopped_in_one_chunk = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const Batch batch = random_batch(random, 3 + static_cast<std::size_t>(trial % 4), 6);
        const std::size_t chunk = 2 + static_cast<std::size_t>(trial % 12);
        const auto ids = group_within(batch, options, 2048, chunk);
        INFO("trial " << trial << ", chunks of " << chunk);
        CHECK(numbered_by_first_appearance(ids));
        for (std::size_t r = 0; r < batch.size(); ++r) CHECK(same_partition(ids[r], mocapseg::group_summaries({batch[r]}, options)[0]));
        // Once the clusters fit one chunk the last round is exact average linkage over them, so no two
        // that share no recording are within the threshold on average (by definition, pair by pair).
        std::map<int, std::vector<std::pair<std::size_t, std::size_t>>> members;
        for (std::size_t r = 0; r < batch.size(); ++r)
            for (std::size_t i = 0; i < batch[r].size(); ++i) members[ids[r][i]].push_back({r, i});
        if (members.size() > chunk) continue;
        ++stopped_in_one_chunk;
        for (const auto& [a, in_a] : members)
            for (const auto& [b, in_b] : members) {
                if (a >= b) continue;
                bool share = false;
                double sum = 0.0;
                for (const auto& [ra, ia] : in_a)
                    for (const auto& [rb, ib] : in_b) {
                        share = share || ra == rb;
                        sum += mocapseg::subspace_distance(batch[ra][ia], batch[rb][ib]);
                    }
                if (!share) CHECK(sum / static_cast<double>(in_a.size() * in_b.size()) > options.cross_threshold - 1e-6);
            }
    }
    CHECK(stopped_in_one_chunk >= 10);   // the stopping rule was checked, not skipped
}

TEST_CASE("beyond the exact window, a recording of many segments keeps each window's grouping and joins alike groups across windows") {
    // Thirty segments cycling through three motions (each a little off the last in pose): exactly
    // three behaviours, 0, 1, 2, 0, 1, 2, ..., whether grouped at once or in windows of four.
    const std::vector<std::vector<float>> motion{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    std::vector<mocapseg::SegmentSummary> recording;
    std::vector<int> expected;
    for (int i = 0; i < 30; ++i) {
        const float drift = 0.002f * static_cast<float>(i);
        recording.push_back(summary({drift, 0, 0}, motion[static_cast<std::size_t>(i % 3)], {1, 0, 0, 0}));
        expected.push_back(i % 3);
    }
    CHECK(mocapseg::group_summaries({recording})[0] == expected);
    for (const std::size_t window : {2, 4, 7}) {
        INFO("windows of at most " << window << " segments");
        CHECK(group_within({recording}, {}, window, 2048)[0] == expected);
        CHECK(group_within({recording}, {}, window, 3)[0] == expected);
    }

    // Random segments: each window (ceil(n / ceil(n / window)) consecutive segments) is grouped as it
    // would be alone, and groups of one window never merge.
    std::mt19937_64 random(5);
    const mocapseg::BehaviourOptions options = random_batch_options();
    for (int trial = 0; trial < 20; ++trial) {
        const Batch batch = random_batch(random, 1, 40);
        const std::size_t window = 3 + static_cast<std::size_t>(trial % 5), n = batch[0].size();
        const auto ids = group_within(batch, options, window, 2048)[0];
        INFO("trial " << trial << ", " << n << " segments in windows of at most " << window);
        CHECK(numbered_by_first_appearance({ids}));
        const std::size_t windows = (n + window - 1) / window, size = (n + windows - 1) / windows;
        for (std::size_t first = 0; first < n; first += size) {
            const std::size_t last = std::min(n, first + size);
            const std::vector<mocapseg::SegmentSummary> part(batch[0].begin() + static_cast<std::ptrdiff_t>(first),
                                                             batch[0].begin() + static_cast<std::ptrdiff_t>(last));
            CHECK(same_partition({ids.begin() + static_cast<std::ptrdiff_t>(first), ids.begin() + static_cast<std::ptrdiff_t>(last)},
                                 mocapseg::group_summaries({part}, options)[0]));
        }
    }
}

TEST_CASE("on the development recordings, shared behaviours in chunks agree with the exact ones but for the order of merges") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    // The four recordings, each segmented at three penalties: twelve real recordings whose segments
    // differ in extent, so their summaries differ (no ties of copies).
    Batch batch;
    for (const std::string& path : {test_support::cmu_data("86_01.amc"), test_support::cmu_data("86_09.amc"),
                                    test_support::exercise_data("13_29.amc"), test_support::exercise_data("14_14.amc")})
        for (const double penalty : {0.8, 1.25, 2.0}) {
            mocapseg::Options options;
            options.change_points.penalty = penalty;
            batch.push_back(mocapseg::segment_file(path, options).summaries);
        }
    const auto exact = mocapseg::group_summaries(batch);
    std::vector<int> flat_exact;
    for (const auto& recording : exact) flat_exact.insert(flat_exact.end(), recording.begin(), recording.end());
    const std::set<int> behaviours(flat_exact.begin(), flat_exact.end());
    // Something to group (not one behaviour, not one per segment), fewer than the smallest chunk
    // below, so that every chunked run ends on a round over all that is left.
    CHECK(behaviours.size() > 3);
    CHECK(behaviours.size() <= 16);
    CHECK(group_within(batch, {}, 2048, flat_exact.size()) == exact);   // one chunk: the exact method itself
    for (const std::size_t chunk : {16, 24, 32}) {
        INFO("chunks of " << chunk << " groups");
        const auto chunked = group_within(batch, {}, 2048, chunk);
        CHECK(numbered_by_first_appearance(chunked));
        std::vector<int> flat;
        for (const auto& recording : chunked) flat.insert(flat.end(), recording.begin(), recording.end());
        // Pairs of segments on which both say "alike" or both "not alike" (the Rand index): merges
        // taken in another order move a segment or two, no more.
        double agree = 0.0, pairs = 0.0;
        for (std::size_t i = 0; i < flat.size(); ++i)
            for (std::size_t j = i + 1; j < flat.size(); ++j) {
                agree += (flat[i] == flat[j]) == (flat_exact[i] == flat_exact[j]) ? 1.0 : 0.0;
                pairs += 1.0;
            }
        CHECK(agree / pairs >= 0.97);   // measured: 97.4 % in chunks of 16, 99.3 % and 100 % in 24 and 32
        for (std::size_t r = 0; r < batch.size(); ++r) CHECK(same_partition(chunked[r], mocapseg::group_summaries({batch[r]})[0]));
    }
}
