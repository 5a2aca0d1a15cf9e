// SPDX-License-Identifier: MIT
#include "mocapseg/stages/similarity.hpp"
#include "mocapseg/stages/similarity_band.hpp"

#include <catch2/catch.hpp>

#include <Eigen/QR>

#include <random>
#include <vector>

TEST_CASE("BandBuilder stores clip_similarity of every pair inside the band") {
    std::mt19937 generator(3);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    auto random_basis = [&](int dimensions, int axes) {
        Eigen::MatrixXd m(dimensions, axes);
        for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = uniform(generator);
        mocapseg::ClipBasis basis;
        const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
        basis.axes = qr.householderQ() * Eigen::MatrixXd::Identity(dimensions, axes);
        basis.weights.resize(axes);
        for (int k = 0; k < axes; ++k) basis.weights(k) = 1.0 / (k + 1);  // decreasing
        basis.weights /= basis.weights.sum();
        return basis;
    };
    std::vector<mocapseg::ClipBasis> bases;
    for (int k = 0; k < 12; ++k) bases.push_back(k == 5 ? mocapseg::ClipBasis{} : random_basis(8, 1 + k % 4));

    const int width = 3;
    mocapseg::BandBuilder builder(width);
    for (const auto& basis : bases) builder.push(basis);
    CHECK(builder.clips() == 12);
    const auto band = builder.finish();
    CHECK(builder.clips() == 0);
    REQUIRE(band.width == width);
    REQUIRE(band.clips == 12);
    REQUIRE(band.values.size() == 36);
    for (Eigen::Index i = 0; i < 12; ++i)
        for (int d = 1; d <= width; ++d) {
            INFO("clip " << i << ", offset " << d);
            const double expected = i + d < 12 ? mocapseg::clip_similarity(bases[i], bases[i + d]) : 0.0;
            CHECK(band.at(i, d) == expected);
        }
    // The held pose (clip 5) is dissimilar to moving clips.
    CHECK(band.at(4, 1) == 0.0);
    CHECK(band.at(5, 2) == 0.0);
}

TEST_CASE("a compact band holds the same similarities rounded to float") {
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    mocapseg::BandBuilder exact(4), compact(4, true);
    compact.reserve(12);
    for (int clip = 0; clip < 12; ++clip) {
        Eigen::MatrixXd frames(15, 6);
        for (Eigen::Index i = 0; i < frames.size(); ++i) frames(i) = normal(rng);
        const mocapseg::ClipBasis basis = mocapseg::clip_pca(frames);
        exact.push(basis);
        compact.push(basis);
    }
    const mocapseg::SimilarityBand a = exact.finish(), b = compact.finish();
    REQUIRE_FALSE(a.compact());
    REQUIRE(b.compact());
    REQUIRE(b.values.empty());
    REQUIRE(a.stored() == b.stored());
    REQUIRE(b.clips == 12);
    for (Eigen::Index i = 0; i < 12; ++i)
        for (int d = 1; d <= 4; ++d) CHECK(b.at(i, d) == Approx(a.at(i, d)).epsilon(1e-7).margin(1e-7));
}
