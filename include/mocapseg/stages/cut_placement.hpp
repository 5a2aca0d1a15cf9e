// SPDX-License-Identifier: MIT
#pragma once
// Fine placement of each cut by the pose on either side. The change-point search sees poses averaged
// over seconds (clip_kernel.hpp), which blurs where a change happens; here each cut moves, within
// `window` clips, to where the clips' own mean poses switch from resembling the segment before to
// resembling the segment after it.
//
//   std::vector<Eigen::Index> placed = mocapseg::place_cuts(means, cuts, {8, 4, 9.0});
//
// For a cut c between neighbours a and b (the cuts around it, or the ends): the reference poses are
// the frame-weighted means of clips [a, c - guard) and [c + guard, b) (the guard keeps the
// transition itself out of them); each clip in [c - window, c + window] (kept inside (a, b)) costs
// its squared distance to the reference of the side it falls on, times its frames; the cut goes where
// the total is least. Features are first divided by their standard deviation over the recording
// (plus 1e-3), so that every joint counts alike whatever its range of motion. Cuts move
// independently; the result is sorted and without duplicates.
//
// Only a change of posture moves a cut: the squared distance between the two reference poses must
// be at least `separation` times the mean spread of the clips around them (the summed variance of
// each side's clip means, averaged over the two sides; a side of a single clip, which has no spread,
// never moves a cut unless `separation` is 0). Where the kind of movement changes but the
// pose does not clearly (one exercise to the next, walk to punch), the clip means wander inside each
// side as much as they differ between them, and the search's own cut, which sees the movement too,
// is as good or better: on the four development recordings moving every cut cost 0.004 of mean A
// against moving none (the two exercise routines 0.008 and 0.013). Their cuts separate by 0.6 to 6.7, sit to stand by 37,
// and moving that one keeps it inside the human tolerance when the clip length changes. The default
// 9 asks for a change of three standard deviations.
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/clip_kernel.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The placement stage's settings, in seconds.
struct PlacementOptions {
    double window = 1.0;   // s: how far a cut may move either way
    double guard = 0.5;    // s: around the cut, left out of the reference poses
    double separation = 9; // squared pose change, in units of the sides' variance, that lets a cut move

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.window, OptionField{"placement_window_s", "placement-window-s",
                                       "kernel method: seconds a cut may move to fit the poses (0: off)", "placement window",
                                       "in [0, 3600] seconds", 0, 3600});
        visit(self.guard, OptionField{"placement_guard_s", "placement-guard-s",
                                      "kernel method: seconds around a cut left out of the reference poses",
                                      "placement guard", "in [0, 3600] seconds", 0, 3600});
        visit(self.separation,
              OptionField{"placement_separation", "placement-separation",
                          "kernel method: a cut moves only where the mean poses either side differ by this many times "
                          "their spread (squared distance over variance; 0: every cut moves)",
                          "placement separation", "in [0, 1e6]", 0, 1e6});
    }
};

/// The same settings in clips (the separation has no unit).
struct PlacementClips {
    Eigen::Index window = 8;
    Eigen::Index guard = 4;
    double separation = 9;
};

std::vector<Eigen::Index> place_cuts(const ClipMeans& means, const std::vector<Eigen::Index>& cuts,
                                     const PlacementClips& settings);

}  // namespace mocapseg
