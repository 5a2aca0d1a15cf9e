// SPDX-License-Identifier: MIT
#pragma once
// Where the behaviours change: the exact minimum of a penalised kernel segmentation cost, found by
// dynamic programming over the kernel band. The number of cuts comes out of the data: a cut is made
// where it explains more than `penalty` seconds' worth of dissimilarity, so a long recording gets as
// many cuts as it has changes (nothing caps them by a number of clusters), and a recording without
// change gets none.
//
//   mocapseg::KernelBand k = mocapseg::clip_kernel(...);
//   std::vector<Eigen::Index> cuts = mocapseg::change_points(k, {8, 160, 10.0});
//   // cuts[c]: the first clip of segment c + 1, increasing
//
// Cost of a segment of clips [a, b), n = b - a (kernel k-means / "kernel change-point" cost):
//   C(a, b) = sum_i K(i, i) - (1/n) sum_ij K(i, j) = n - block_sum(a, b) / n,
// i.e. n times one minus the mean similarity inside the segment. Minimised: sum of C over the
// segments + penalty x number of cuts, over segmentations whose segments all have min..max clips.
// Segments are at most the band's width + 1 clips (the DP needs every pair of a segment): a behaviour
// longer than that is split, and the split is removed again by the cut-score floor when both sides
// are alike (stages/cut_score.hpp). Cost O(clips x max_clips) time, O(clips) memory besides the band.
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/clip_kernel.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The change-point stage's settings, in seconds (turned into clips with the clip duration).
struct ChangePointOptions {
    double penalty = 1.25;        // s: cost of one cut, in seconds of full dissimilarity
    double min_segment = 1.0;     // s: no segment shorter
    double max_segment = 20.0;    // s: longest segment the search sees whole (the kernel band's width)

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.penalty, OptionField{"penalty_s", "penalty-s", "kernel method: cost of one cut, in seconds of dissimilarity",
                                        "penalty", "positive, at most 1e6 seconds", 0, 1e6, true});
        visit(self.min_segment, OptionField{"min_segment_s", "min-segment-s", "kernel method: shortest segment, in seconds",
                                            "minimum segment", "positive, at most 3600 seconds", 0, 3600, true});
        visit(self.max_segment, OptionField{"max_segment_s", "max-segment-s",
                                            "kernel method: longest segment seen whole, in seconds (band width)",
                                            "maximum segment", "positive, at most 3600 seconds", 0, 3600, true});
    }
};

/// The same settings in clips, as the search uses them.
struct ChangePointClips {
    Eigen::Index min_clips = 8;
    Eigen::Index max_clips = 160;   // at most kernel.width + 1
    double penalty = 10.0;          // in clips of dissimilarity
};

/// Cut clips (first clip of each new segment), increasing; empty when one segment is best or the
/// recording is shorter than two minimum segments. Ties go to the earliest start, so the result is
/// deterministic. Throws mocapseg::Error if max_clips exceeds the band or min_clips < 1.
std::vector<Eigen::Index> change_points(const KernelBand& kernel, const ChangePointClips& settings);

/// The segmentation cost (sum of C over segments, without penalty) of `cuts`; for tests and reports.
double segmentation_cost(const KernelBand& kernel, const std::vector<Eigen::Index>& cuts);

}  // namespace mocapseg
