// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"
#include "mocapseg/stages/kmeans.hpp"
#include "test_support.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace {

// Three blobs of 20 points in the plane around (0, 0), (10, 0) and (0, 10), one after the other,
// with offsets in [-0.5, 0.5] from a fixed formula.
Eigen::MatrixXd three_blobs() {
    const double centres[3][2] = {{0.0, 0.0}, {10.0, 0.0}, {0.0, 10.0}};
    Eigen::MatrixXd points(60, 2);
    for (int i = 0; i < 60; ++i) {
        points(i, 0) = centres[i / 20][0] + 0.5 * std::sin(1.7 * i);
        points(i, 1) = centres[i / 20][1] + 0.5 * std::cos(2.3 * i);
    }
    return points;
}

std::vector<int> blob_labels() {
    std::vector<int> labels;
    for (int i = 0; i < 60; ++i) labels.push_back(i / 20);
    return labels;
}

double inertia_of(const Eigen::MatrixXd& points, const mocapseg::KMeansResult& result) {
    double inertia = 0.0;
    for (Eigen::Index i = 0; i < points.rows(); ++i)
        inertia += (points.row(i) - result.centers.row(result.labels[static_cast<std::size_t>(i)])).squaredNorm();
    return inertia;
}

}  // namespace

TEST_CASE("well-separated blobs are recovered exactly") {
    const Eigen::MatrixXd points = three_blobs();
    const auto result = mocapseg::kmeans(points, {3, 10, 1, 300});
    // Labels are numbered in order of first appearance, so the blobs are 0, 1, 2.
    CHECK(result.labels == blob_labels());
    REQUIRE(result.centers.rows() == 3);
    REQUIRE(result.centers.cols() == 2);
    double expected_inertia = 0.0;
    for (int c = 0; c < 3; ++c) {
        const Eigen::RowVector2d mean = points.middleRows(20 * c, 20).colwise().mean();
        CHECK((result.centers.row(c) - mean).norm() <= 1e-12);
        expected_inertia += (points.middleRows(20 * c, 20).rowwise() - mean).squaredNorm();
    }
    CHECK(result.inertia == Approx(expected_inertia).epsilon(1e-12));
}

TEST_CASE("k-means++ seeding finds the blobs from a single start for every seed") {
    // Uniform seeding would put two of the three seeds in one blob about 7 times in 9.
    const Eigen::MatrixXd points = three_blobs();
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
        INFO("seed " << seed);
        CHECK(mocapseg::kmeans(points, {3, 1, seed, 300}).labels == blob_labels());
    }
}

TEST_CASE("the same seed gives the same result") {
    Eigen::MatrixXd points(300, 3);
    for (Eigen::Index i = 0; i < points.size(); ++i)
        points.data()[i] = std::sin(0.731 * static_cast<double>(i * i % 997));
    const auto a = mocapseg::kmeans(points, {7, 3, 42, 300});
    const auto b = mocapseg::kmeans(points, {7, 3, 42, 300});
    CHECK(a.labels == b.labels);
    CHECK(a.centers == b.centers);
    CHECK(a.inertia == b.inertia);
    SECTION("inertia matches a recomputation from labels and centres") {
        CHECK(a.inertia == Approx(inertia_of(points, a)).epsilon(1e-12));
    }
    SECTION("centres are the means of their clusters and every cluster is used") {
        std::set<int> used(a.labels.begin(), a.labels.end());
        CHECK(used.size() == 7);
        for (int c = 0; c < 7; ++c) {
            Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
            int count = 0;
            for (Eigen::Index i = 0; i < points.rows(); ++i)
                if (a.labels[static_cast<std::size_t>(i)] == c) {
                    sum += points.row(i);
                    ++count;
                }
            CHECK((a.centers.row(c) - sum / count).norm() <= 1e-12);
        }
    }
    SECTION("labels are numbered in order of first appearance") {
        int next = 0;
        for (int label : a.labels) {
            CHECK(label <= next);
            if (label == next) ++next;
        }
    }
    SECTION("more restarts never give a higher inertia") {
        CHECK(mocapseg::kmeans(points, {7, 10, 42, 300}).inertia <= a.inertia);
    }
}

TEST_CASE("one cluster per point gives zero inertia") {
    const Eigen::MatrixXd points = three_blobs().topRows(8);
    const auto result = mocapseg::kmeans(points, {8, 2, 5, 300});
    CHECK(result.inertia == 0.0);
    CHECK(result.labels == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7});
    CHECK(result.centers == points);
}

TEST_CASE("one cluster is the mean") {
    const Eigen::MatrixXd points = three_blobs();
    const auto result = mocapseg::kmeans(points, {1, 1, 5, 300});
    CHECK(result.labels == std::vector<int>(60, 0));
    CHECK((result.centers.row(0) - points.colwise().mean()).norm() <= 1e-12);
}

TEST_CASE("more clusters than distinct points: empty clusters are re-seeded and k-means terminates") {
    // Two distinct points, three copies each, four clusters.
    Eigen::MatrixXd points(6, 2);
    points << 1, 1, 5, 5, 1, 1, 5, 5, 1, 1, 5, 5;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        INFO("seed " << seed);
        const auto result = mocapseg::kmeans(points, {4, 3, seed, 300});
        CHECK(result.inertia == 0.0);
        CHECK(std::set<int>(result.labels.begin(), result.labels.end()) == std::set<int>{0, 1, 2, 3});
        for (Eigen::Index i = 0; i < 6; ++i)
            CHECK(result.centers.row(result.labels[static_cast<std::size_t>(i)]) == points.row(i));
    }
    SECTION("all points equal") {
        const auto result = mocapseg::kmeans(Eigen::MatrixXd::Constant(5, 3, 2.5), {5, 1, 9, 300});
        CHECK(result.inertia == 0.0);
        CHECK(result.labels == std::vector<int>{0, 1, 2, 3, 4});
    }
}

TEST_CASE("max_iterations bounds the work and still gives consistent centres") {
    const Eigen::MatrixXd points = three_blobs();
    const auto result = mocapseg::kmeans(points, {5, 1, 3, 1});
    CHECK(result.labels.size() == 60);
    CHECK(result.inertia == Approx(inertia_of(points, result)).epsilon(1e-12));
}

TEST_CASE("70,000 points in 10 dimensions cluster quickly") {
    const Eigen::Index n = 70000;
    Eigen::MatrixXd points(n, 10);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < 10; ++j)
            points(i, j) = (i / 7000 == j ? 1.0 : 0.0) + 0.1 * std::sin(0.37 * static_cast<double>(i * 10 + j));
    const auto start = std::chrono::steady_clock::now();
    const auto result = mocapseg::kmeans(points, {10, 10, 1, 300});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(seconds < 20.0);
    // Ten blobs of 7000 consecutive points, one per axis.
    for (Eigen::Index i = 0; i < n; ++i)
        if (result.labels[static_cast<std::size_t>(i)] != static_cast<int>(i / 7000)) {
            FAIL("point " << i << " has label " << result.labels[static_cast<std::size_t>(i)]);
        }
}

TEST_CASE("kmeans validates its input") {
    const Eigen::MatrixXd points = three_blobs().topRows(4);
    REQUIRE_THROWS_WITH(mocapseg::kmeans(points, {0, 1, 1, 300}),
                        Catch::Contains("k-means clusters must be in [1, 4] (the number of points), found 0"));
    REQUIRE_THROWS_WITH(mocapseg::kmeans(points, {5, 1, 1, 300}), Catch::Contains("found 5"));
    REQUIRE_THROWS_WITH(mocapseg::kmeans(Eigen::MatrixXd(0, 3), {1, 1, 1, 300}),
                        Catch::Contains("k-means clusters must be in [1, 0]"));
    REQUIRE_THROWS_WITH(mocapseg::kmeans(points, {2, 0, 1, 300}),
                        Catch::Contains("k-means restarts must be >= 1, found 0"));
    REQUIRE_THROWS_WITH(mocapseg::kmeans(points, {2, 1, 1, 0}),
                        Catch::Contains("k-means max_iterations must be >= 1, found 0"));
    Eigen::MatrixXd bad = points;
    bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(mocapseg::kmeans(bad, {2, 1, 1, 300}),
                        Catch::Contains("k-means points must be finite, found a non-finite value at row 2, column 1"));
    bad(2, 1) = std::numeric_limits<double>::infinity();
    REQUIRE_THROWS_WITH(mocapseg::kmeans(bad, {2, 1, 1, 300}), Catch::Contains("at row 2, column 1"));
}
