// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"
#include "mocapseg/stages/graph.hpp"
#include "test_support.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace {

using test_support::make_band;

// Dense symmetric matrix with the listed upper-triangle weights.
Eigen::MatrixXd symmetric(int n, const std::vector<std::tuple<int, int, double>>& edges) {
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
    for (const auto& [i, j, weight] : edges) w(i, j) = w(j, i) = weight;
    return w;
}

void check_graph_properties(const mocapseg::Graph& graph) {
    const Eigen::MatrixXd w = graph.weights;
    const Eigen::MatrixXd l = graph.laplacian;
    CHECK((w - w.transpose()).cwiseAbs().maxCoeff() == 0.0);
    CHECK(w.diagonal().cwiseAbs().maxCoeff() == 0.0);
    CHECK(w.minCoeff() >= 0.0);
    CHECK((l - l.transpose()).cwiseAbs().maxCoeff() == 0.0);
    CHECK(l.rowwise().sum().cwiseAbs().maxCoeff() <= 1e-12);
    const Eigen::MatrixXd degree = w.rowwise().sum().asDiagonal();
    CHECK((l - (degree - w)).cwiseAbs().maxCoeff() <= 1e-12);
}

// Band of five clips, width 2, sigma 1: the weights w_ij = S_ij exp(-(i-j)^2 / 2) are
//   w01 = 0.9 g1 = 0.546   w02 = 0.8 g2 = 0.108   w12 = 0.5 g1 = 0.303   w13 = 0.9 g2 = 0.122
//   w23 = 0.6 g1 = 0.364   w24 = 0.7 g2 = 0.095   w34 = 0.4 g1 = 0.243
mocapseg::SimilarityBand five_clip_band() {
    const double s[5][2] = {{0.9, 0.8}, {0.5, 0.9}, {0.6, 0.7}, {0.4, 0.0}, {0.0, 0.0}};
    return make_band(5, 2, [&s](Eigen::Index i, int d) { return s[i][d - 1]; });
}

const double g1 = std::exp(-0.5);
const double g2 = std::exp(-2.0);

}  // namespace

TEST_CASE("band_width is ceil(3 sigma), at least 1") {
    CHECK(mocapseg::band_width(6.0) == 18);
    CHECK(mocapseg::band_width(2.0) == 6);
    CHECK(mocapseg::band_width(0.5) == 2);
    CHECK(mocapseg::band_width(0.1) == 1);
    CHECK(mocapseg::band_width(1e-9) == 1);
    for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
        REQUIRE_THROWS_WITH(mocapseg::band_width(bad), Catch::Contains("graph sigma must be a finite number > 0"));
    REQUIRE_THROWS_WITH(mocapseg::band_width(-2.0), Catch::Contains("found -2"));
}

TEST_CASE("K nearest neighbours on a hand-made band") {
    const auto band = five_clip_band();
    SECTION("K = 1: each clip keeps its heaviest edge; the union is 0-1, 2-3, 3-4") {
        // best of 0: 1; of 1: 0; of 2: 3 (0.364 > 0.303); of 3: 2; of 4: 3 (0.243 > 0.095)
        const auto graph = mocapseg::build_graph(band, {1.0, 1});
        const Eigen::MatrixXd expected = symmetric(5, {{0, 1, 0.9 * g1}, {2, 3, 0.6 * g1}, {3, 4, 0.4 * g1}});
        CHECK((Eigen::MatrixXd(graph.weights) - expected).cwiseAbs().maxCoeff() <= 1e-15);
        check_graph_properties(graph);
    }
    SECTION("K = 2: every edge but 1-3 survives") {
        // 0: {1, 2}; 1: {0, 2}; 2: {3, 1}; 3: {2, 4} (w34 0.243 > w13 0.122); 4: {3, 2}
        const auto graph = mocapseg::build_graph(band, {1.0, 2});
        const Eigen::MatrixXd expected = symmetric(5, {{0, 1, 0.9 * g1},
                                                       {0, 2, 0.8 * g2},
                                                       {1, 2, 0.5 * g1},
                                                       {2, 3, 0.6 * g1},
                                                       {2, 4, 0.7 * g2},
                                                       {3, 4, 0.4 * g1}});
        CHECK((Eigen::MatrixXd(graph.weights) - expected).cwiseAbs().maxCoeff() <= 1e-15);
        CHECK(graph.weights.nonZeros() == 12);
        check_graph_properties(graph);
        // L row 2 by hand: degree w02 + w12 + w23 + w24.
        CHECK(graph.laplacian.coeff(2, 2) == Approx(0.8 * g2 + 0.5 * g1 + 0.6 * g1 + 0.7 * g2).epsilon(1e-14));
        CHECK(graph.laplacian.coeff(2, 3) == Approx(-0.6 * g1).epsilon(1e-14));
    }
    SECTION("K larger than the candidates keeps every non-zero edge") {
        const auto graph = mocapseg::build_graph(band, {1.0, 10});
        CHECK(graph.weights.nonZeros() == 14);
        CHECK(graph.weights.coeff(1, 3) == Approx(0.9 * g2).epsilon(1e-14));
    }
}

TEST_CASE("ties go to the nearer clip, then to the earlier one") {
    SECTION("equal weights at different distances: the nearer wins") {
        // sigma = 1e9 makes the kernel exactly 1 at distances 1 and 2, so all weights are equal.
        const auto band = make_band(5, 2, [](Eigen::Index, int) { return 1.0; });
        const auto graph = mocapseg::build_graph(band, {1e9, 1});
        const Eigen::MatrixXd expected = symmetric(5, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}});
        CHECK(Eigen::MatrixXd(graph.weights) == expected);
        // K = 2: 0 {1,2}, 1 {0,2}, 2 {1,3}, 3 {2,4}, 4 {3,2}: everything but 1-3.
        const auto graph2 = mocapseg::build_graph(band, {1e9, 2});
        CHECK(graph2.weights.coeff(1, 3) == 0.0);
        CHECK(graph2.weights.coeff(0, 2) == 1.0);
        CHECK(graph2.weights.coeff(2, 4) == 1.0);
        CHECK(graph2.weights.nonZeros() == 12);
    }
    SECTION("equal weights at equal distance: the earlier wins") {
        // S01 = 1, S12 = S23 = 0.5, S34 = 1, K = 1: clip 2 ties between 1 and 3 and keeps 1; nobody keeps 2-3.
        const double s[5] = {1.0, 0.5, 0.5, 1.0, 0.0};
        const auto band = make_band(5, 1, [&s](Eigen::Index i, int) { return s[i]; });
        const auto graph = mocapseg::build_graph(band, {1.0, 1});
        const Eigen::MatrixXd expected = symmetric(5, {{0, 1, g1}, {1, 2, 0.5 * g1}, {3, 4, g1}});
        CHECK((Eigen::MatrixXd(graph.weights) - expected).cwiseAbs().maxCoeff() <= 1e-15);
    }
}

TEST_CASE("zero similarities are not edges") {
    // Clip 2 is dissimilar to everything: its row and column of W and L are empty.
    const auto band = make_band(5, 2, [](Eigen::Index i, int d) { return i == 2 || i + d == 2 ? 0.0 : 0.7; });
    const auto graph = mocapseg::build_graph(band, {2.0, 4});
    const Eigen::MatrixXd w = graph.weights;
    CHECK(w.row(2).cwiseAbs().sum() == 0.0);
    CHECK(graph.laplacian.coeff(2, 2) == 0.0);
    CHECK(graph.weights.nonZeros() == 6);  // 0-1, 1-3, 3-4: the pairs within distance 2 that avoid clip 2
    check_graph_properties(graph);
}

TEST_CASE("random bands give a symmetric graph with at most K edges kept per clip") {
    std::mt19937 generator(7);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const int width = mocapseg::band_width(6.0);
    const auto band = make_band(400, width, [&](Eigen::Index, int) { return uniform(generator); });
    const int neighbours = 10;
    const auto graph = mocapseg::build_graph(band, {6.0, neighbours});
    check_graph_properties(graph);
    CHECK(graph.weights.nonZeros() <= 2 * neighbours * 400);
    const Eigen::MatrixXd w = graph.weights;
    for (Eigen::Index i = 0; i < w.rows(); ++i) {
        // Every clip keeps at least K edges (all weights are positive and it has >= 18 candidates) and
        // its K heaviest candidates are among them.
        std::vector<double> candidates;
        for (Eigen::Index j = std::max<Eigen::Index>(0, i - width); j <= std::min<Eigen::Index>(399, i + width); ++j)
            if (j != i) {
                const Eigen::Index low = std::min(i, j);
                const int d = static_cast<int>(std::abs(i - j));
                candidates.push_back(band.at(low, d) * std::exp(-d * d / 72.0));
            }
        std::sort(candidates.rbegin(), candidates.rend());
        const double kth = candidates[neighbours - 1];
        Eigen::Index at_least_kth = 0;
        for (Eigen::Index j = 0; j < w.cols(); ++j) at_least_kth += w(i, j) >= kth * (1 - 1e-15) ? 1 : 0;
        CHECK(at_least_kth >= neighbours);
        CHECK((w.row(i).array() > 0.0).count() >= neighbours);
    }
}

TEST_CASE("a 100,000-clip band builds quickly with O(n K) storage") {
    const Eigen::Index clips = 100000;
    const int neighbours = 10;
    const int width = mocapseg::band_width(6.0);
    const auto band = make_band(clips, width, [](Eigen::Index i, int d) {
        return 0.5 + 0.5 * std::sin(0.37 * static_cast<double>(i) + 1.3 * d);
    });
    const auto start = std::chrono::steady_clock::now();
    const auto graph = mocapseg::build_graph(band, {6.0, neighbours});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(seconds < 5.0);
    CHECK(graph.weights.rows() == clips);
    CHECK(graph.weights.nonZeros() <= 2 * neighbours * clips);
    CHECK(graph.weights.nonZeros() >= neighbours * clips);
    CHECK(graph.laplacian.nonZeros() == graph.weights.nonZeros() + clips);
    const Eigen::VectorXd row_sums = graph.laplacian * Eigen::VectorXd::Ones(clips);
    CHECK(row_sums.cwiseAbs().maxCoeff() <= 1e-12);
    const Eigen::SparseMatrix<double> transposed = graph.weights.transpose();
    const Eigen::SparseMatrix<double> asymmetry = graph.weights - transposed;
    CHECK(asymmetry.norm() == 0.0);
}

TEST_CASE("build_graph validates its options and band") {
    const auto band = five_clip_band();
    REQUIRE_THROWS_WITH(mocapseg::build_graph(band, {0.0, 3}),
                        Catch::Contains("graph sigma must be a finite number > 0, found 0"));
    REQUIRE_THROWS_WITH(mocapseg::build_graph(band, {-1.5, 3}), Catch::Contains("found -1.5"));
    REQUIRE_THROWS_WITH(mocapseg::build_graph(band, {1.0, 0}),
                        Catch::Contains("graph neighbours must be >= 1, found 0"));
    auto short_band = band;
    short_band.values.pop_back();
    REQUIRE_THROWS_WITH(mocapseg::build_graph(short_band, {1.0, 3}),
                        Catch::Contains("similarity band of 5 clips and width 2 must hold 10 values, found 9"));
    auto negative = band;
    negative.values[2 * 2 + 1] = -0.25;  // S(2, 4)
    REQUIRE_THROWS_WITH(mocapseg::build_graph(negative, {1.0, 3}),
                        Catch::Contains("similarity of clips 2 and 4 must be a finite number >= 0, found -0.25"));
    auto no_width = band;
    no_width.width = 0;
    REQUIRE_THROWS_WITH(mocapseg::build_graph(no_width, {1.0, 3}),
                        Catch::Contains("similarity band width must be >= 1"));
    REQUIRE_THROWS_WITH(mocapseg::BandBuilder(0), Catch::Contains("similarity band width must be >= 1, found 0"));
}

TEST_CASE("an empty band gives an empty graph") {
    const auto graph = mocapseg::build_graph(make_band(0, 3, [](Eigen::Index, int) { return 1.0; }), {1.0, 2});
    CHECK(graph.weights.rows() == 0);
    CHECK(graph.laplacian.nonZeros() == 0);
}
