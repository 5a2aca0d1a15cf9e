// SPDX-License-Identifier: MIT
#pragma once
// The clip graph: similarity inside a temporal band, a Gaussian temporal kernel, K nearest
// neighbours, and the sparse Laplacian L = D - W. Nothing n x n dense is ever formed.
//
//   mocapseg::BandBuilder builder(mocapseg::band_width(sigma));
//   for (auto& basis : bases) builder.push(std::move(basis));   // keeps only a window of bases
//   mocapseg::SimilarityBand band = builder.finish();
//   mocapseg::Graph g = mocapseg::build_graph(band, {sigma, neighbours});
#include "mocapseg/stages/clip_pca.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <deque>
#include <vector>

namespace mocapseg {

/// Half-width of the band in clips where the Gaussian exp(-d^2 / 2 sigma^2) is not negligible: ceil(3 sigma).
int band_width(double sigma);

/// Raw clip similarities inside the band: at(i, d) = clip_similarity(i, i + d) for d = 1..width
/// (0 where i + d is past the last clip). The diagonal (d = 0) is not stored.
///
/// The values are held in one of two arrays of the same layout, clips x width, row-major
/// ([i * width + (d - 1)]): `values` in double, or `compact_values` rounded to float, which halves
/// the memory of long recordings (a million frames: 40 MB instead of 80). at() reads whichever is
/// filled; the segmenter's band is compact.
struct SimilarityBand {
    int width = 0;
    Eigen::Index clips = 0;
    std::vector<double> values;
    std::vector<float> compact_values;

    bool compact() const { return !compact_values.empty(); }
    /// How many values are stored (clips x width when the band is well-formed).
    std::size_t stored() const { return compact() ? compact_values.size() : values.size(); }
    double at(Eigen::Index i, int d) const {
        const auto k = static_cast<std::size_t>(i * width + (d - 1));
        return compact() ? compact_values[k] : values[k];
    }
};

/// Builds a SimilarityBand from clip bases pushed in time order, keeping only the last `width` bases.
/// The band it returns is min(width, clips - 1) wide (at least 1): offsets beyond the recording
/// hold nothing, so a huge sigma costs no memory. While clips come it grows as needed.
class BandBuilder {
public:
    /// `compact`: store the similarities rounded to float (SimilarityBand::compact_values).
    /// `fit_to_clips` false: the band is `width` wide however few the clips (for a reader of the band
    /// that needs its full width).
    explicit BandBuilder(int width, bool compact = false, bool fit_to_clips = true);
    /// Room for `clips` clips in the band (an upper bound).
    void reserve(Eigen::Index clips);
    void push(ClipBasis basis);
    Eigen::Index clips() const { return band_.clips; }
    SimilarityBand finish();

private:
    static constexpr int kFirstWidth = 16;   // grown by doubling up to the limit
    void relayout(int width);

    SimilarityBand band_;
    bool compact_ = false;
    int limit_ = 1;   // the width asked for
    bool fit_to_clips_ = true;
    std::deque<ClipBasis> window_;
};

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
