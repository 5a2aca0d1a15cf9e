// SPDX-License-Identifier: MIT
#pragma once
// How different the two sides of a cut are, and the floor below which a cut is not made.
//
//   mocapseg::ScoredCuts s = mocapseg::score_cuts(kernel, cuts, {16, 0.05});
//   // s.cuts: the cuts kept; s.scores[i]: the score of s.cuts[i], each >= the floor
//
// Score: the squared maximum mean discrepancy (MMD^2) of the kernel between the clips just before
// and just after the cut, each side at most `window` clips and never past the neighbouring cut:
//   score = mean K(before, before) + mean K(after, after) - 2 mean K(before, after).
// It is 0 when the two sides are alike (a held pose, a long behaviour that the search had to split)
// and at most 2 (K is in [0, 1]). On the four development recordings every cut scores 0.64 to 1.19;
// in 10,000 frames of pure noise the search's chance cuts score 0.05 to 0.16 (eight seeds): the
// floor, 0.3, lies between. Cuts are removed weakest first, and the neighbours of a removed cut are
// scored again, until every cut left scores at least the floor.
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/clip_kernel.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The cut-score stage's settings.
struct CutScoreOptions {
    double window = 2.0;   // s: at most this much either side of a cut is compared
    double floor = 0.3;    // cuts scoring less are not made (scale 0..2, see above)

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        // The window must be positive (a cut compares at least one clip either side); any floor in the scale works.
        visit(self.window,
              OptionField{"score_window_s", "score-window-s", "kernel method: seconds either side a cut's score compares", "score window",
                          "positive, at most 3600 seconds", 0, 3600, true});
        visit(self.floor,
              OptionField{"score_floor", "score-floor", "kernel method: cuts scoring less are not made (0..2)", "score floor", "in [0, 2]", 0, 2});
    }
};

/// The same settings in clips.
struct CutScoreClips {
    Eigen::Index window = 16;
    double floor = 0.05;
};

struct ScoredCuts {
    std::vector<Eigen::Index> cuts;   // increasing
    std::vector<double> scores;       // one per cut
};

/// The score of a cut at clip `cut` whose neighbours are `before` and `after` (cuts or the ends).
double cut_score(const KernelBand& kernel, Eigen::Index before, Eigen::Index cut, Eigen::Index after, Eigen::Index window);

/// `cuts` without those that leave a segment shorter than `min_frames` frames (clips of `clip_length`
/// frames in a recording of `frames`, so the last clip may be shorter): while one is, the lower-scoring
/// (window as for score_cuts) of its two cuts goes, or its only one at either end. The search keeps
/// whole clips of the minimum, but cut placement may move a cut closer, and a short last clip is
/// fewer frames; this makes the minimum hold in frames.
std::vector<Eigen::Index> drop_short_segments(const KernelBand& kernel, std::vector<Eigen::Index> cuts, Eigen::Index window,
                                              long min_frames, int clip_length, long frames);

/// Drops cuts below the floor (weakest first) and scores the rest. `window` must fit the band
/// (2 window - 1 <= kernel.width, or the band spans the whole recording), else mocapseg::Error.
ScoredCuts score_cuts(const KernelBand& kernel, const std::vector<Eigen::Index>& cuts, const CutScoreClips& settings);

}  // namespace mocapseg
