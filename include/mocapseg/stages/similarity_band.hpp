// SPDX-License-Identifier: MIT
#pragma once
// The similarity band both methods start from: Algorithm 1's similarity (stages/similarity.hpp) of
// every pair of clips less than a band's width apart, built while the clips stream. The paper's
// method weights it into a graph (stages/graph.hpp), the kernel method blends it with the pose term
// (stages/clip_kernel.hpp).
//
//   mocapseg::BandBuilder builder(/*width*/ 160, /*compact*/ true);
//   for (auto& basis : bases) builder.push(std::move(basis));   // keeps only a window of bases
//   mocapseg::SimilarityBand band = builder.finish();
//   double s = band.at(3, 2);                                   // clip_similarity(clip 3, clip 5)
#include "mocapseg/stages/clip_pca.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <deque>
#include <vector>

namespace mocapseg {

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

}  // namespace mocapseg
