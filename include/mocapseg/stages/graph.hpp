// SPDX-License-Identifier: MIT
#pragma once
// The paper method's clip graph: the similarity band (stages/similarity_band.hpp) weighted by a
// Gaussian temporal kernel, K nearest neighbours, and the sparse Laplacian L = D - W. Nothing n x n
// dense is ever formed.
//
//   mocapseg::BandBuilder builder(mocapseg::band_width(sigma));
//   for (auto& basis : bases) builder.push(std::move(basis));   // keeps only a window of bases
//   mocapseg::SimilarityBand band = builder.finish();
//   mocapseg::Graph g = mocapseg::build_graph(band, {sigma, neighbours});
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/similarity_band.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vector>

namespace mocapseg {

/// Half-width of the band in clips where the Gaussian exp(-d^2 / 2 sigma^2) is not negligible: ceil(3 sigma).
int band_width(double sigma);

/// The graph stage's settings.
struct GraphOptions {
    double sigma = 50.0;   // temporal Gaussian width, in clips (see README, "Choosing the defaults")
    int neighbours = 10;   // K: edges kept per clip before symmetrising

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        // The band is ceil(3 sigma) clips wide: beyond 1e6 its width no longer fits an int.
        visit(self.sigma, OptionField{"sigma", "sigma", "temporal Gaussian width, in clips", "sigma",
                                      "a positive number of clips, at most 1e6", 0, 1e6, true});
        visit(self.neighbours, OptionField{"neighbours", "neighbours", "graph edges kept per clip (K)", "neighbours K",
                                           "from 1 to 100000", 1, 100000});
    }
};

struct Graph {
    Eigen::SparseMatrix<double> weights;     // W: symmetric, zero diagonal, non-negative
    Eigen::SparseMatrix<double> laplacian;   // L = D - W: symmetric, rows sum to 0
};

/// W_ij = similarity(i, j) * exp(-(i-j)^2 / 2 sigma^2) inside the band; each row keeps its K largest
/// entries; an edge is kept if either end keeps it (W stays symmetric). Ties are broken toward the
/// nearer clip, then the earlier one, so the result is deterministic.
Graph build_graph(const SimilarityBand& band, const GraphOptions& options);

}  // namespace mocapseg
