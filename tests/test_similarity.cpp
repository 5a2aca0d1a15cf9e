// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"
#include "mocapseg/stages/similarity.hpp"

#include "test_support.hpp"

#include <cstdlib>

namespace {

mocapseg::ClipBasis basis(const Eigen::MatrixXd& axes, std::initializer_list<double> weights) {
    mocapseg::ClipBasis b;
    b.axes = axes;
    b.weights.resize(static_cast<Eigen::Index>(weights.size()));
    Eigen::Index i = 0;
    for (double w : weights) b.weights[i++] = w;
    return b;
}

mocapseg::ClipBasis empty_basis(Eigen::Index dimensions) { return {Eigen::MatrixXd(dimensions, 0), Eigen::VectorXd(0)}; }

mocapseg::ClipBasis random_basis(unsigned seed, double variance_kept = 0.9) {
    std::srand(seed);
    return mocapseg::clip_pca(Eigen::MatrixXd::Random(15, 56), variance_kept);
}

/// Columns e1, e2 of R^4.
Eigen::MatrixXd first_two_unit_axes() { return Eigen::MatrixXd::Identity(4, 2); }

}  // namespace

TEST_CASE("the paper's example: weights (0.8, 0.2) against (0.5, 0.3, 0.2)") {
    // p1 = e1, p2 = e2; q1 = (0.6, 0, 0.8, 0), q2 = (0.8, 0, -0.6, 0), q3 = (0, 0.28, 0, 0.96), orthonormal.
    // |p1.q1| = 0.6, |p1.q2| = 0.8, |p2.q3| = 0.28, so s = 0.5*0.6 + 0.3*0.8 + 0.2*0.28 = 0.596.
    Eigen::MatrixXd q(4, 3);
    q << 0.6, 0.8, 0, 0, 0, 0.28, 0.8, -0.6, 0, 0, 0, 0.96;
    REQUIRE((q.transpose() * q - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-15);
    const mocapseg::ClipBasis a = basis(first_two_unit_axes(), {0.8, 0.2});
    const mocapseg::ClipBasis b = basis(q, {0.5, 0.3, 0.2});
    CHECK(mocapseg::clip_similarity(a, b) == Approx(0.596).margin(1e-15));
    CHECK(mocapseg::clip_similarity(b, a) == Approx(0.596).margin(1e-15));
}

TEST_CASE("a share that spans an axis boundary of the first basis") {
    // (0.6, 0.4) against (0.7, 0.3) share 0.6 (p1,q1), 0.1 (p2,q1), 0.3 (p2,q2).
    // With p = e1, e2 and q1 = (0.6, 0.8), q2 = (0.8, -0.6): s = 0.6*0.6 + 0.1*0.8 + 0.3*0.6 = 0.62.
    Eigen::MatrixXd q(2, 2);
    q << 0.6, 0.8, 0.8, -0.6;
    const mocapseg::ClipBasis a = basis(Eigen::MatrixXd::Identity(2, 2), {0.6, 0.4});
    const mocapseg::ClipBasis b = basis(q, {0.7, 0.3});
    CHECK(mocapseg::clip_similarity(a, b) == Approx(0.62).margin(1e-15));
    CHECK(mocapseg::clip_similarity(b, a) == Approx(0.62).margin(1e-15));
}

TEST_CASE("weight left over when one basis runs out goes to the last pair") {
    // b's weights deliberately sum to 0.9: shares 0.5 (p1,q1), 0.4 (p2,q1), then 0.1 left of p2 is
    // added with |p2.q1| = 0.8: s = 0.5*0.6 + 0.4*0.8 + 0.1*0.8 = 0.7.
    Eigen::MatrixXd q(2, 1);
    q << 0.6, 0.8;
    const mocapseg::ClipBasis a = basis(Eigen::MatrixXd::Identity(2, 2), {0.5, 0.5});
    const mocapseg::ClipBasis b = basis(q, {0.9});
    CHECK(mocapseg::clip_similarity(a, b) == Approx(0.7).margin(1e-15));
    CHECK(mocapseg::clip_similarity(b, a) == Approx(0.7).margin(1e-15));
}

TEST_CASE("identical bases have similarity 1") {
    for (unsigned seed = 1; seed <= 10; ++seed) {
        const mocapseg::ClipBasis b = random_basis(seed);
        CHECK(mocapseg::clip_similarity(b, b) == Approx(1.0).margin(1e-12));
    }
    // The sign of an axis does not matter.
    const mocapseg::ClipBasis a = basis(first_two_unit_axes(), {0.7, 0.3});
    const mocapseg::ClipBasis flipped = basis(-first_two_unit_axes(), {0.7, 0.3});
    CHECK(mocapseg::clip_similarity(a, flipped) == Approx(1.0).margin(1e-15));
}

TEST_CASE("orthogonal subspaces have similarity 0") {
    Eigen::MatrixXd other(4, 2);
    other << 0, 0, 0, 0, 1, 0, 0, 1;
    const mocapseg::ClipBasis a = basis(first_two_unit_axes(), {0.6, 0.4});
    const mocapseg::ClipBasis b = basis(other, {0.9, 0.1});
    CHECK(mocapseg::clip_similarity(a, b) == 0.0);
}

TEST_CASE("similarity is symmetric and between 0 and 1 on random bases") {
    for (unsigned i = 1; i <= 30; ++i) {
        const mocapseg::ClipBasis a = random_basis(i, 0.5 + 0.015 * i);
        const mocapseg::ClipBasis b = random_basis(100 + i, 0.95 - 0.01 * i);
        const double ab = mocapseg::clip_similarity(a, b);
        const double ba = mocapseg::clip_similarity(b, a);
        CHECK(ab == Approx(ba).margin(1e-14));
        CHECK(ab >= 0.0);
        CHECK(ab <= 1.0);
    }
}

TEST_CASE("empty bases: alike only to each other") {
    const mocapseg::ClipBasis empty = empty_basis(56);
    const mocapseg::ClipBasis other_empty = empty_basis(56);
    const mocapseg::ClipBasis full = random_basis(5);
    CHECK(mocapseg::clip_similarity(empty, other_empty) == 1.0);
    CHECK(mocapseg::clip_similarity(empty, full) == 0.0);
    CHECK(mocapseg::clip_similarity(full, empty) == 0.0);
}

TEST_CASE("inconsistent bases are an error") {
    const mocapseg::ClipBasis a = basis(first_two_unit_axes(), {0.6, 0.4});
    const mocapseg::ClipBasis wrong_dimension = basis(Eigen::MatrixXd::Identity(3, 2), {0.6, 0.4});
    REQUIRE_THROWS_WITH(mocapseg::clip_similarity(a, wrong_dimension),
                        Catch::Contains("same dimension") && Catch::Contains("found 4 and 3"));
    const mocapseg::ClipBasis missing_weight = basis(first_two_unit_axes(), {1.0});
    REQUIRE_THROWS_WITH(mocapseg::clip_similarity(a, missing_weight),
                        Catch::Contains("one weight per axis") && Catch::Contains("found 1 weights and 2 axes"));
}
