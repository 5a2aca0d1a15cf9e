// SPDX-License-Identifier: MIT
#pragma once
// k-means with k-means++ seeding, deterministic for a given seed on every platform (its own
// random number generator; no std:: distributions, whose output differs between libraries).
//
//   mocapseg::KMeansResult r = mocapseg::kmeans(embedding.vectors, {10, 10, 1});
//   // r.labels[i] in [0, 10): cluster of row i, numbered in order of first appearance
#include "mocapseg/detail/option_field.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mocapseg {

/// The k-means stage's settings; `clusters` is also the number of eigenvectors of the embedding.
struct KMeansOptions {
    int clusters = 10;            // m
    int restarts = 10;            // independent k-means++ seedings; the lowest inertia wins
    std::uint64_t seed = 1;
    int max_iterations = 300;     // Lloyd iterations per restart

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        // The recording bounds it further: at most clips / min_segment (Segmenter::fit says so).
        visit(self.clusters, OptionField{"m", "m", "number of clusters (eigenvectors), at most clips / min_segment",
                                         "clusters m", "from 1 to 100000", 1, 100000});
        visit(self.restarts, OptionField{"restarts", "restarts", "k-means++ restarts", "k-means restarts",
                                         "from 1 to 10000", 1, 10000});
        visit(self.seed, OptionField{"seed", "seed", "k-means++ seed", "seed", "", 0, 0, false, false, false});
        visit(self.max_iterations, OptionField{"max_iterations", "max-iterations", "Lloyd iterations per k-means restart",
                                               "k-means iterations", "from 1 to 100000", 1, 100000});
    }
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
