// SPDX-License-Identifier: MIT
#pragma once
// Clip boundaries: N frames cut into clips of k frames, floor(N/k)+1 clips with the last one shorter
// (a last clip of 0 frames does not exist, so there are ceil(N/k) clips).
//
//   auto clips = mocapseg::clip_ranges(40, 15);   // {0,15} {15,15} {30,10}
#include "mocapseg/detail/option_field.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The clip stage's setting.
struct ClipOptions {
    int length = 15;   // k: frames per clip

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.length, OptionField{"k", "k", "frames per clip", "clip length k", "from 2 to 100000", 2, 100000});
    }
};

struct Clip {
    Eigen::Index first = 0;   // 0-based index of the clip's first frame
    Eigen::Index size = 0;    // number of frames, 1..k
};

/// Number of clips for `frames` frames of clip length `k` (>= 1); 0 when there are no frames.
Eigen::Index clip_count(Eigen::Index frames, Eigen::Index k);

/// The clips themselves, in time order. Throws mocapseg::Error if k < 1 or frames < 0.
std::vector<Clip> clip_ranges(Eigen::Index frames, Eigen::Index k);

}  // namespace mocapseg
