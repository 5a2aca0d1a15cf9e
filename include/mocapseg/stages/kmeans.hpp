#pragma once
// k-means with k-means++ seeding, deterministic for a given seed on every platform (its own
// random number generator; no std:: distributions, whose output differs between libraries).
//
//   mocapseg::KMeansResult r = mocapseg::kmeans(embedding.vectors, {10, 10, 1});
//   // r.labels[i] in [0, 10): cluster of row i, numbered in order of first appearance
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mocapseg {

struct KMeansOptions {
    int clusters = 10;            // k
    int restarts = 10;            // independent k-means++ seedings; the lowest inertia wins
    std::uint64_t seed = 1;
    int max_iterations = 300;     // Lloyd iterations per restart
};

struct KMeansResult {
    std::vector<int> labels;      // one per row, renumbered in order of first appearance
    Eigen::MatrixXd centers;      // clusters x dimensions, row c is the centre of label c
    double inertia = 0.0;         // sum of squared distances to the assigned centre
};

/// Clusters the rows of `points`. An empty cluster is re-seeded with the point farthest from its
/// centre. Throws mocapseg::Error if clusters < 1 or clusters > rows, or a value is not finite.
KMeansResult kmeans(const Eigen::MatrixXd& points, const KMeansOptions& options);

}  // namespace mocapseg
