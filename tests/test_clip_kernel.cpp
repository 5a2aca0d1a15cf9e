// SPDX-License-Identifier: MIT
// The clip kernel: Algorithm 1 blended with the distance of window-averaged poses, and the block
// sums read from its row prefix sums, against values worked out by hand.
#include "test_support.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/stages/clip_kernel.hpp>

#include <cmath>

namespace {

// Clips of one feature: each clip's frames given, e.g. {{1.5, 0.5}, {2.5, 1.5}}.
mocapseg::ClipMeans one_feature(const std::vector<std::vector<double>>& clips) {
    mocapseg::ClipMeans means(1);
    for (const auto& frames : clips) means.push(Eigen::Map<const Eigen::VectorXd>(frames.data(), static_cast<Eigen::Index>(frames.size())));
    return means;
}

mocapseg::KernelOptions pose(double weight, double bandwidth) {
    mocapseg::KernelOptions o;
    o.pose_weight = weight;
    o.pose_bandwidth = bandwidth;
    return o;
}

}  // namespace

TEST_CASE("clip means keep each clip's sums, squared norms and frame count") {
    mocapseg::ClipMeans means(2);
    Eigen::MatrixXd clip(3, 2);
    clip << 1, 2, 3, 4, 5, 6;
    means.push(clip);
    means.push(clip.topRows(1));
    REQUIRE(means.clips() == 2);
    CHECK(means.sum(0)[0] == 9.0f);
    CHECK(means.sum(0)[1] == 12.0f);
    CHECK(means.squares(0) == Approx(1 + 4 + 9 + 16 + 25 + 36));
    CHECK(means.frames(0) == 3);
    CHECK(means.frames(1) == 1);
    CHECK(means.sum(1)[1] == 2.0f);
    CHECK_THROWS_AS(means.push(Eigen::MatrixXd::Zero(2, 3)), mocapseg::Error);
}

TEST_CASE("with pose weight 0 the kernel is Algorithm 1's similarity, and block sums add it up") {
    // S(i, j) = 1 / (1 + j) for i < j.
    const mocapseg::KernelBand k = test_support::make_kernel(6, 3, [](Eigen::Index i, int d) { return 1.0 / (1.0 + i + d); });
    CHECK(k.at(0, 1) == Approx(0.5));
    CHECK(k.at(2, 3) == Approx(1.0 / 6));
    CHECK(k.row(1, 2) == Approx(1.0 / 3 + 1.0 / 4));
    // Clips 1..3: diagonal 3, pairs (1,2) (1,3) (2,3) = 1/3 + 1/4 + 1/4, each counted twice.
    CHECK(k.block_sum(1, 4) == Approx(3 + 2 * (1.0 / 3 + 1.0 / 4 + 1.0 / 4)));
    CHECK(k.block_sum(2, 3) == Approx(1.0));
    // Clips {0, 1} against {2, 3}: (0,2) 1/3, (0,3) 1/4, (1,2) 1/3, (1,3) 1/4.
    CHECK(k.cross_sum(0, 2, 4) == Approx(2.0 / 3 + 2.0 / 4));
}

TEST_CASE("the pose term: exp(-distance / bandwidth), blended by weight") {
    // Two clips of still poses 0 and 1 (no variance, no chance part); Algorithm 1 says 0.2.
    const mocapseg::ClipMeans means = one_feature({{0.0, 0.0}, {1.0, 1.0}});
    const mocapseg::KernelBand k =
        mocapseg::clip_kernel(test_support::make_band(2, 1, [](Eigen::Index, int) { return 0.2; }), means, 1, pose(3.0, 0.5));
    CHECK(k.at(0, 1) == Approx((0.2 + 3.0 * std::exp(-1.0 / 0.5)) / 4.0));
}

TEST_CASE("the chance part of a distance between means is taken off") {
    // Clip means 1 and 2, each of two frames 0.5 from the mean: v = 0.25, n = 2, so the distance
    // 1 becomes 1 - 0.25/2 - 0.25/2 = 0.75.
    const mocapseg::ClipMeans means = one_feature({{1.5, 0.5}, {2.5, 1.5}});
    const mocapseg::KernelBand k =
        mocapseg::clip_kernel(test_support::make_band(2, 1, [](Eigen::Index, int) { return 0.0; }), means, 1, pose(1.0, 1.0));
    CHECK(k.at(0, 1) == Approx(std::exp(-0.75) / 2.0));
    // Means closer than chance alone would put them are not further than 0: exp(0) = 1.
    const mocapseg::ClipMeans noisy = one_feature({{3.0, -3.0}, {3.2, -2.8}});
    const mocapseg::KernelBand same =
        mocapseg::clip_kernel(test_support::make_band(2, 1, [](Eigen::Index, int) { return 0.0; }), noisy, 1, pose(1.0, 1.0));
    CHECK(same.at(0, 1) == Approx(0.5));
}

TEST_CASE("mean poses are averaged over the pose window, frame-weighted") {
    // Poses 0, 0, 3 (the last clip one frame, the others two); window 3 clips: clip 1 sees all
    // three clips, (0 + 0 + 3) / 5 = 0.6; clip 0 sees clips 0 and 1: 0; clip 2 sees 1 and 2: 3 / 3 = 1.
    const mocapseg::ClipMeans means = one_feature({{0.0, 0.0}, {0.0, 0.0}, {3.0}});
    const mocapseg::KernelBand k =
        mocapseg::clip_kernel(test_support::make_band(3, 2, [](Eigen::Index, int) { return 0.0; }), means, 3, pose(1.0, 1.0));
    // Chance parts: clip 0 none; clip 1 v = 9/5 - 0.36 = 1.44, /5 = 0.288; clip 2 v = 9/3 - 1 = 2, /3.
    CHECK(k.at(0, 1) == Approx(std::exp(-std::max(0.0, 0.36 - 0.288)) / 2));
    CHECK(k.at(0, 2) == Approx(std::exp(-std::max(0.0, 1.0 - 2.0 / 3)) / 2));
    CHECK(k.at(1, 1) == Approx(std::exp(-std::max(0.0, 0.16 - 0.288 - 2.0 / 3)) / 2));
}

TEST_CASE("the kernel refuses feature sums that do not match the band") {
    const mocapseg::ClipMeans means = one_feature({{0.0}, {1.0}});
    CHECK_THROWS_AS(mocapseg::clip_kernel(test_support::make_band(3, 1, [](Eigen::Index, int) { return 0.0; }), means, 1, pose(1, 1)),
                    mocapseg::Error);
    CHECK_THROWS_AS(mocapseg::clip_kernel(test_support::make_band(2, 1, [](Eigen::Index, int) { return 0.0; }), means, 0, pose(1, 1)),
                    mocapseg::Error);
}
