// SPDX-License-Identifier: MIT
#pragma once
// Cleaning of the per-clip label sequence, in the paper's order: an adaptive median filter, then a
// "most frequent" (mode) filter, then merging of segments that are too short.
//
//   auto a = mocapseg::adaptive_median_filter(labels, 7);
//   auto b = mocapseg::mode_filter(a, 5);
//   auto c = mocapseg::merge_short_segments(b, 20);
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/label_runs.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The filter stage's settings, in clips.
struct FilterOptions {
    int median_window = 7;   // largest window of the adaptive median filter (odd)
    int mode_window = 9;     // window of the "most frequent" filter (odd)
    int min_segment = 20;    // segments shorter than this are merged away

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.median_window, OptionField{"median_window", "median-window", "largest adaptive-median window (odd)",
                                              "median window", "odd, from 3 to 10001", 3, 10001, false, true});
        visit(self.mode_window, OptionField{"mode_window", "mode-window", "most-frequent filter window in clips (odd)",
                                            "mode window", "odd, from 1 to 10001", 1, 10001, false, true});
        visit(self.min_segment, OptionField{"min_segment", "min-segment", "merge segments shorter than this many clips",
                                            "minimum segment", "from 1 to 1000000 clips", 1, 1000000});
    }
};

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
