// SPDX-License-Identifier: MIT
#pragma once
// The transition between two behaviours is not a behaviour of its own. With a penalty low enough for
// short behaviours, the change-point search often gives the second or so in which the body goes from
// one movement to the next a segment of its own, and so two cuts where a person marks one. A piece
// between two cuts that is shorter than `longest` becomes one cut, at its middle.
//
//   std::vector<Eigen::Index> merged = mocapseg::merge_transitions(cuts, {10});
//
// The shortest behaviour a person marked in the annotated recordings lasts 1.6 s; the transition
// pieces of the development recordings last 1 to 1.5 s at low penalties. The default, 1.25 s, matters
// below the default penalty: in the prototype's sets (the four recordings, trimmed and shortened) at a
// penalty of 0.52 s the mean F1 is 0.896 with it and 0.848 without; at 0.75 s and above it changes
// nothing. Pieces at the ends of the recording are never merged: a take that starts 1 s before a
// change has a 1 s behaviour there.
#include "mocapseg/detail/option_field.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The stage's settings, in seconds.
struct TransitionOptions {
    double longest = 1.25;   // s: pieces between two cuts shorter than this are transitions (0: off)

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.longest, OptionField{"transition_s", "transition-s",
                                        "kernel method: a piece between two cuts shorter than this many seconds becomes one cut (0: off)",
                                        "transition", "in [0, 3600] seconds", 0, 3600});
    }
};

/// The same settings in clips.
struct TransitionClips {
    Eigen::Index longest = 10;
};

/// `cuts` (increasing clips) with each piece shorter than `longest` between two of them made one cut at
/// its middle (rounded down); pieces are taken from the shortest, so a run of short pieces shrinks
/// evenly. The result is increasing.
std::vector<Eigen::Index> merge_transitions(std::vector<Eigen::Index> cuts, const TransitionClips& settings);

}  // namespace mocapseg
