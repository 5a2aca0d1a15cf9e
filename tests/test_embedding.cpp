// SPDX-License-Identifier: MIT
#include "mocapseg/stages/embedding.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/stages/graph.hpp"
#include "test_support.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace {

const double pi = std::acos(-1.0);

// Laplacian of a graph given by weighted edges (i, j, w), i != j.
Eigen::SparseMatrix<double> laplacian_of(Eigen::Index n, const std::vector<Eigen::Triplet<double>>& edges) {
    std::vector<Eigen::Triplet<double>> entries;
    for (const auto& e : edges) {
        entries.emplace_back(e.row(), e.col(), -e.value());
        entries.emplace_back(e.col(), e.row(), -e.value());
        entries.emplace_back(e.row(), e.row(), e.value());
        entries.emplace_back(e.col(), e.col(), e.value());
    }
    Eigen::SparseMatrix<double> laplacian(n, n);
    laplacian.setFromTriplets(entries.begin(), entries.end());
    return laplacian;
}

// Unit-weight path over clips first .. first + length - 1.
void add_path(std::vector<Eigen::Triplet<double>>& edges, Eigen::Index first, Eigen::Index length) {
    for (Eigen::Index i = first; i + 1 < first + length; ++i) edges.emplace_back(i, i + 1, 1.0);
}

Eigen::SparseMatrix<double> path_laplacian(Eigen::Index n) {
    std::vector<Eigen::Triplet<double>> edges;
    add_path(edges, 0, n);
    return laplacian_of(n, edges);
}

// The K-NN graph of a band of random similarities (sigma 6, band width 18).
Eigen::SparseMatrix<double> random_banded_laplacian(Eigen::Index n, int neighbours, unsigned seed) {
    std::mt19937 generator(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    mocapseg::SimilarityBand band;
    band.width = mocapseg::band_width(6.0);
    band.clips = n;
    band.values.resize(static_cast<std::size_t>(n * band.width));
    for (double& value : band.values) value = uniform(generator);
    return mocapseg::build_graph(band, {6.0, neighbours}).laplacian;
}

// Largest principal angle sine between the column spaces of two matrices with orthonormal columns.
double subspace_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return (b - a * (a.transpose() * b)).norm();
}

void check_eigenpairs(const Eigen::SparseMatrix<double>& laplacian, const mocapseg::Embedding& embedding, int m) {
    REQUIRE(embedding.values.size() == m);
    REQUIRE(embedding.vectors.rows() == laplacian.rows());
    REQUIRE(embedding.vectors.cols() == m);
    // The infinity norm of L bounds its eigenvalues; computed sparsely (n may be large).
    const Eigen::SparseMatrix<double> magnitudes = laplacian.cwiseAbs();
    const double scale = (magnitudes * Eigen::VectorXd::Ones(laplacian.cols())).maxCoeff();
    for (int c = 0; c < m; ++c) {
        INFO("eigenpair " << c);
        if (c > 0) CHECK(embedding.values(c) >= embedding.values(c - 1));
        const Eigen::VectorXd v = embedding.vectors.col(c);
        CHECK(v.norm() == Approx(1.0).epsilon(1e-12));
        CHECK((laplacian * v - embedding.values(c) * v).norm() <= 1e-8 * std::max(scale, 1.0));
        Eigen::Index largest = 0;
        v.cwiseAbs().maxCoeff(&largest);
        CHECK(v(largest) > 0.0);
    }
    const Eigen::MatrixXd gram = embedding.vectors.transpose() * embedding.vectors;
    CHECK((gram - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff() <= 1e-10);
}

// Compares with the dense solver: eigenvalues, and the spanned subspace (not the vectors, which are
// not unique for repeated eigenvalues). Needs a gap after the m-th eigenvalue.
void check_against_dense(const Eigen::SparseMatrix<double>& laplacian, int m) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense{Eigen::MatrixXd(laplacian)};
    const double scale = dense.eigenvalues().maxCoeff();
    REQUIRE(dense.eigenvalues()(m) - dense.eigenvalues()(m - 1) > 1e-6 * scale);
    const auto embedding = mocapseg::spectral_embedding(laplacian, m);
    check_eigenpairs(laplacian, embedding, m);
    for (int c = 0; c < m; ++c) {
        INFO("eigenvalue " << c);
        CHECK(embedding.values(c) == Approx(dense.eigenvalues()(c)).epsilon(1e-8).margin(1e-12 * scale));
    }
    CHECK(subspace_distance(dense.eigenvectors().leftCols(m), embedding.vectors) <= 1e-6);
}

}  // namespace

TEST_CASE("path graph eigenvalues follow the closed form 2 - 2 cos(pi k / n)") {
    for (Eigen::Index n : {50, 120, 300}) {
        INFO("n = " << n);
        const auto laplacian = path_laplacian(n);
        const int m = 10;
        const auto embedding = mocapseg::spectral_embedding(laplacian, m);
        check_eigenpairs(laplacian, embedding, m);
        CHECK(std::abs(embedding.values(0)) <= 1e-12);
        for (int k = 1; k < m; ++k)
            CHECK(embedding.values(k) == Approx(2.0 - 2.0 * std::cos(pi * k / static_cast<double>(n))).epsilon(1e-8));
        // The Fiedler vector of a path is cos(pi (i + 1/2) / n), up to sign and norm.
        Eigen::VectorXd fiedler(n);
        for (Eigen::Index i = 0; i < n; ++i)
            fiedler(i) = std::cos(pi * (static_cast<double>(i) + 0.5) / static_cast<double>(n));
        fiedler.normalize();
        CHECK(std::abs(fiedler.dot(embedding.vectors.col(1))) == Approx(1.0).epsilon(1e-8));
        check_against_dense(laplacian, m);
    }
}

TEST_CASE("random banded graphs agree with the dense solver") {
    for (Eigen::Index n : {50, 97, 200, 300}) {
        INFO("n = " << n);
        check_against_dense(random_banded_laplacian(n, 10, static_cast<unsigned>(n)), 10);
        check_against_dense(random_banded_laplacian(n, 3, static_cast<unsigned>(n) + 1), 4);
    }
}

TEST_CASE("two components give two zero eigenvalues") {
    std::vector<Eigen::Triplet<double>> edges;
    add_path(edges, 0, 40);
    add_path(edges, 40, 60);
    const auto laplacian = laplacian_of(100, edges);
    const auto embedding = mocapseg::spectral_embedding(laplacian, 4);
    check_eigenpairs(laplacian, embedding, 4);
    CHECK(std::abs(embedding.values(0)) <= 1e-10);
    CHECK(std::abs(embedding.values(1)) <= 1e-10);
    // The next ones: the smallest non-zero eigenvalues of the two paths, 60 (k = 1) then 40 (k = 1).
    CHECK(embedding.values(2) == Approx(2.0 - 2.0 * std::cos(pi / 60.0)).epsilon(1e-8));
    CHECK(embedding.values(3) == Approx(2.0 - 2.0 * std::cos(pi / 40.0)).epsilon(1e-8));
    // The null space is spanned by the indicators of the components.
    Eigen::MatrixXd indicators = Eigen::MatrixXd::Zero(100, 2);
    indicators.col(0).head(40).setConstant(1.0 / std::sqrt(40.0));
    indicators.col(1).tail(60).setConstant(1.0 / std::sqrt(60.0));
    CHECK(subspace_distance(indicators, embedding.vectors.leftCols(2)) <= 1e-8);
}

TEST_CASE("isolated clips and an edgeless graph") {
    SECTION("each isolated clip adds a zero eigenvalue") {
        std::vector<Eigen::Triplet<double>> edges;
        add_path(edges, 0, 50);
        add_path(edges, 52, 48);  // clips 50 and 51 have no edges
        const auto laplacian = laplacian_of(100, edges);
        const auto embedding = mocapseg::spectral_embedding(laplacian, 6);
        check_eigenpairs(laplacian, embedding, 6);
        for (int c = 0; c < 4; ++c) CHECK(std::abs(embedding.values(c)) <= 1e-10);
        CHECK(embedding.values(4) == Approx(2.0 - 2.0 * std::cos(pi / 50.0)).epsilon(1e-8));
    }
    SECTION("thirty disjoint pairs: a 30-fold zero eigenvalue") {
        std::vector<Eigen::Triplet<double>> edges;
        for (Eigen::Index i = 0; i < 60; i += 2) add_path(edges, i, 2);
        const auto laplacian = laplacian_of(60, edges);
        const auto embedding = mocapseg::spectral_embedding(laplacian, 10);
        check_eigenpairs(laplacian, embedding, 10);
        CHECK(embedding.values.cwiseAbs().maxCoeff() <= 1e-10);
    }
    SECTION("no edges at all") {
        const Eigen::SparseMatrix<double> laplacian(60, 60);
        const auto embedding = mocapseg::spectral_embedding(laplacian, 3);
        check_eigenpairs(laplacian, embedding, 3);
        CHECK(embedding.values.cwiseAbs().maxCoeff() <= 1e-12);
    }
}

TEST_CASE("tiny graphs use a dense solve") {
    const auto laplacian = path_laplacian(5);
    for (int m : {1, 3, 5}) {
        const auto embedding = mocapseg::spectral_embedding(laplacian, m);
        check_eigenpairs(laplacian, embedding, m);
        for (int k = 0; k < m; ++k)
            CHECK(embedding.values(k) == Approx(2.0 - 2.0 * std::cos(pi * k / 5.0)).margin(1e-12));
    }
}

TEST_CASE("the number of eigenvectors is validated") {
    const auto laplacian = path_laplacian(30);
    REQUIRE_THROWS_WITH(mocapseg::spectral_embedding(laplacian, 31),
                        Catch::Contains("number of eigenvectors must be in [1, 30] (the number of clips), found 31"));
    REQUIRE_THROWS_WITH(mocapseg::spectral_embedding(laplacian, 0), Catch::Contains("found 0"));
    REQUIRE_THROWS_WITH(mocapseg::spectral_embedding(Eigen::SparseMatrix<double>(3, 4), 1),
                        Catch::Contains("expected a square Laplacian, found 3 x 4"));
    REQUIRE_THROWS_WITH(mocapseg::spectral_embedding(Eigen::SparseMatrix<double>(0, 0), 1),
                        Catch::Contains("must be in [1, 0]"));
}

TEST_CASE("timing of banded graphs of 700 and 70,000 clips, m = 10") {
    for (Eigen::Index n : {700, 70000}) {
        const auto laplacian = random_banded_laplacian(n, 10, 11);
        const auto start = std::chrono::steady_clock::now();
        const auto embedding = mocapseg::spectral_embedding(laplacian, 10);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        WARN("spectral embedding of " << n << " clips, m = 10: " << seconds << " s");
        check_eigenpairs(laplacian, embedding, 10);
        CHECK(std::abs(embedding.values(0)) <= 1e-10);
        CHECK(seconds < 30.0);
    }
}

TEST_CASE("handing the Laplacian over gives the same embedding") {
    const Eigen::SparseMatrix<double> laplacian = path_laplacian(60);
    const mocapseg::Embedding kept = mocapseg::spectral_embedding(laplacian, 4);
    const mocapseg::Embedding moved = mocapseg::spectral_embedding(Eigen::SparseMatrix<double>(laplacian), 4);
    REQUIRE(moved.values.size() == 4);
    for (int c = 0; c < 4; ++c) {
        CHECK(moved.values(c) == Approx(kept.values(c)).margin(1e-12));
        CHECK((moved.vectors.col(c) - kept.vectors.col(c)).norm() < 1e-8);
    }
}
