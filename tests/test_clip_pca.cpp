// SPDX-License-Identifier: MIT
#include "mocapseg/stages/clip_pca.hpp"
#include "mocapseg/error.hpp"

#include "test_support.hpp"

#include <cmath>
#include <cstdlib>

namespace {

using mocapseg::PcaMethod;

const PcaMethod kMethods[] = {PcaMethod::gram, PcaMethod::covariance};

const char* method_name(PcaMethod method) { return method == PcaMethod::gram ? "gram" : "covariance"; }

Eigen::VectorXd unit(std::initializer_list<double> values) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
    Eigen::Index i = 0;
    for (double x : values) v[i++] = x;
    return v.normalized();
}

double largest_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return (a - b).cwiseAbs().maxCoeff();
}

Eigen::MatrixXd random_clip(Eigen::Index frames, Eigen::Index dimensions, unsigned seed) {
    std::srand(seed);
    return Eigen::MatrixXd::Random(frames, dimensions);
}

void require_valid_basis(const mocapseg::ClipBasis& b) {
    const Eigen::Index r = b.axes.cols();
    REQUIRE(b.weights.size() == r);
    CHECK(largest_difference(b.axes.transpose() * b.axes, Eigen::MatrixXd::Identity(r, r)) < 1e-12);
    CHECK(b.weights.sum() == Approx(1.0).margin(1e-12));
    for (Eigen::Index i = 0; i < r; ++i) {
        CHECK(b.weights[i] > 0.0);
        if (i > 0) CHECK(b.weights[i] <= b.weights[i - 1]);
    }
    CHECK(b.axes.allFinite());
    CHECK(b.weights.allFinite());
}

}  // namespace

TEST_CASE("points along one direction have that direction as their only axis") {
    const Eigen::VectorXd centre = unit({1, 2, 3, 4, 5});
    const Eigen::VectorXd direction = unit({-0.6, 0, -0.8, 0, 0});
    Eigen::MatrixXd frames(5, 5);
    for (int t = 0; t < 5; ++t) frames.row(t) = (centre + (t - 2) * 0.7 * direction).transpose();
    for (PcaMethod method : kMethods) {
        INFO(method_name(method));
        const mocapseg::ClipBasis b = mocapseg::clip_pca(frames, 0.9, method);
        require_valid_basis(b);
        REQUIRE(b.axes.cols() == 1);
        CHECK(b.weights[0] == Approx(1.0));
        // Sign rule: the first component of at least half the largest magnitude is positive.
        CHECK(largest_difference(b.axes.col(0), -direction) < 1e-12);
    }
}

TEST_CASE("two orthogonal directions with variances 9:1") {
    const Eigen::VectorXd centre = unit({0.3, -0.2, 0.5, 0.1});
    const Eigen::VectorXd u = unit({1, 1, 0, 0});
    const Eigen::VectorXd w = unit({0, 0, 1, -1});
    Eigen::MatrixXd frames(4, 4);
    frames.row(0) = (centre + 3 * u).transpose();
    frames.row(1) = (centre - 3 * u).transpose();
    frames.row(2) = (centre + w).transpose();
    frames.row(3) = (centre - w).transpose();
    for (PcaMethod method : kMethods) {
        INFO(method_name(method));
        {
            INFO("keeping 90%: the leading axis alone has exactly 0.9");
            const mocapseg::ClipBasis b = mocapseg::clip_pca(frames, 0.90, method);
            require_valid_basis(b);
            REQUIRE(b.axes.cols() == 1);
            CHECK(b.weights[0] == Approx(1.0));
            CHECK(largest_difference(b.axes.col(0), u) < 1e-12);
        }
        {
            INFO("keeping 95%: both axes, weights 0.9 and 0.1");
            const mocapseg::ClipBasis b = mocapseg::clip_pca(frames, 0.95, method);
            require_valid_basis(b);
            REQUIRE(b.axes.cols() == 2);
            CHECK(b.weights[0] == Approx(0.9));
            CHECK(b.weights[1] == Approx(0.1));
            CHECK(largest_difference(b.axes.col(0), u) < 1e-12);
            CHECK(largest_difference(b.axes.col(1), w) < 1e-12);
        }
    }
}

TEST_CASE("random clips: both methods give the same orthonormal axes and weights") {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        INFO("seed " << seed);
        const Eigen::MatrixXd frames = random_clip(15, 56, seed);
        for (double variance_kept : {0.5, 0.9, 1.0}) {
            INFO("variance_kept " << variance_kept);
            const mocapseg::ClipBasis gram = mocapseg::clip_pca(frames, variance_kept, PcaMethod::gram);
            const mocapseg::ClipBasis covariance = mocapseg::clip_pca(frames, variance_kept, PcaMethod::covariance);
            require_valid_basis(gram);
            require_valid_basis(covariance);
            REQUIRE(gram.axes.rows() == 56);
            REQUIRE(gram.axes.cols() == covariance.axes.cols());
            CHECK(largest_difference(gram.axes, covariance.axes) < 1e-9);
            CHECK(largest_difference(gram.weights, covariance.weights) < 1e-12);
            // 15 centred frames span at most 14 dimensions.
            if (variance_kept == 1.0) CHECK(gram.axes.cols() == 14);
        }
    }
}

TEST_CASE("the kept axes are the fewest that reach variance_kept") {
    const Eigen::MatrixXd frames = random_clip(15, 56, 7);
    const mocapseg::ClipBasis all = mocapseg::clip_pca(frames, 1.0);
    const Eigen::MatrixXd centred = frames.rowwise() - frames.colwise().mean();
    // Each axis's variance share, recomputed by projecting the centred frames onto it.
    const Eigen::VectorXd shares = (centred * all.axes).colwise().squaredNorm().transpose() / centred.squaredNorm();
    CHECK(shares.sum() == Approx(1.0));
    for (double variance_kept : {0.3, 0.6, 0.9, 0.99}) {
        const Eigen::Index kept = mocapseg::clip_pca(frames, variance_kept).axes.cols();
        REQUIRE(kept >= 1);
        CHECK(shares.head(kept).sum() >= variance_kept);
        CHECK(shares.head(kept - 1).sum() < variance_kept);
    }
}

TEST_CASE("a clip without variance has an empty basis") {
    for (PcaMethod method : kMethods) {
        INFO(method_name(method));
        {
            INFO("one frame");
            const mocapseg::ClipBasis b = mocapseg::clip_pca(random_clip(1, 56, 3), 0.9, method);
            CHECK(b.axes.rows() == 56);
            CHECK(b.axes.cols() == 0);
            CHECK(b.weights.size() == 0);
        }
        {
            INFO("a held pose");
            const Eigen::MatrixXd frames = Eigen::VectorXd::Ones(15) * random_clip(1, 56, 4);
            const mocapseg::ClipBasis b = mocapseg::clip_pca(frames, 0.9, method);
            CHECK(b.axes.rows() == 56);
            CHECK(b.axes.cols() == 0);
            CHECK(b.weights.size() == 0);
        }
    }
}

TEST_CASE("variance_kept outside 0 < v <= 1 is an error") {
    const Eigen::MatrixXd frames = random_clip(15, 56, 5);
    REQUIRE_THROWS_WITH(mocapseg::clip_pca(frames, 0.0), Catch::Contains("variance_kept") && Catch::Contains("found 0"));
    REQUIRE_THROWS_WITH(mocapseg::clip_pca(frames, 1.5), Catch::Contains("variance_kept") && Catch::Contains("found 1.5"));
    REQUIRE_THROWS_AS(mocapseg::clip_pca(frames, std::nan("")), mocapseg::Error);
}

TEST_CASE("a sub-block of a feature matrix can be passed directly") {
    const Eigen::MatrixXd features = random_clip(40, 56, 6);
    const Eigen::MatrixXd copy = features.middleRows(15, 15);
    const mocapseg::ClipBasis from_block = mocapseg::clip_pca(features.middleRows(15, 15));
    const mocapseg::ClipBasis from_copy = mocapseg::clip_pca(copy);
    REQUIRE(from_block.axes.cols() == from_copy.axes.cols());
    CHECK(largest_difference(from_block.axes, from_copy.axes) < 1e-12);
}
