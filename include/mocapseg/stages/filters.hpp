#pragma once
// Cleaning of the per-clip label sequence, in the paper's order: an adaptive median filter, then a
// "most frequent" (mode) filter, then merging of segments that are too short.
//
//   auto a = mocapseg::adaptive_median_filter(labels, 7);
//   auto b = mocapseg::mode_filter(a, 5);
//   auto c = mocapseg::merge_short_segments(b, 20);
#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// A run of equal labels: clips [first, first + size).
struct LabelRun {
    Eigen::Index first = 0;
    Eigen::Index size = 0;
    int label = 0;
};

/// The maximal runs of equal labels, in order.
std::vector<LabelRun> label_runs(const std::vector<int>& labels);

/// Adaptive median filter (Gonzalez & Woods), window 3, 5, ... up to max_window (odd, >= 3),
/// windows clipped at the ends of the sequence.
std::vector<int> adaptive_median_filter(const std::vector<int>& labels, int max_window = 7);

/// Each label replaced by the most frequent label in the centred window of `window` (odd) clips,
/// clipped at the ends; a tie keeps the current label if it is among the most frequent, else the
/// one that is nearest in the window.
std::vector<int> mode_filter(const std::vector<int>& labels, int window);

/// Repeatedly merges the shortest run shorter than `min_length` into its shorter neighbour (the
/// earlier one on a tie), until every run has at least `min_length` clips or only one run is left.
std::vector<int> merge_short_segments(const std::vector<int>& labels, int min_length);

}  // namespace mocapseg
