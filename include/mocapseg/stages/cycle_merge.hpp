// SPDX-License-Identifier: MIT
#pragma once
// The cuts inside one periodic behaviour: a twist to the left and back to the right, or an arm circle
// forwards and back, are one behaviour to a person, yet the clip kernel can tell the halves apart,
// and a penalty low enough to keep a 1.5 s behaviour between two others cuts such a behaviour at
// every half-cycle. What tells the two apart is recurrence: the halves of a cycle come back.
//
//   std::vector<Eigen::Index> kept = mocapseg::merge_cycles(kernel, cuts, {32, 0.6});
//
// Three consecutive pieces A, B, A' (between cuts or the ends), each at most `longest` clips, where
// A' resembles A (the kernel discrepancy of A and A', clip_kernel.hpp, below `similarity`), lie inside
// one behaviour: the two cuts between them go. Every such run is found before any cut goes, so a long
// alternation A B A B A loses all its inner cuts, and the cuts around the run stay. A short behaviour
// between two long ones (a 1.5 s throw between two walks) is not a half-cycle: its neighbours are
// longer than `longest`. Pieces that do not fit the kernel band together are never merged.
//
// The numbers, from the low-penalty pieces of the development recordings: the halves of 14_14's twist
// and 13_29's arm circles recur at 0.24 to 0.51, while different behaviours differ by 0.7 to 1.4; the
// halves last 2 to 2.8 s and a full cycle of the exercises 4 to 5.5 s: any longest half from 3 to 4.5 s
// gives the same cuts on the development recordings and the derived sets; 4 s is inside that range
// at x0.75 and x1.25 too (at 5 s and beyond, 1.5 to 3 s behaviours between two short pieces start to go).
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/clip_kernel.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The stage's settings, in seconds.
struct CycleOptions {
    double longest = 4.0;      // s: the longest piece that can be half of a cycle (0: off)
    double similarity = 0.6;   // discrepancy below which a piece recurs (scale 0..2)

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        const char* longest = "kernel method: longest piece merged as half of a periodic behaviour, in seconds (0: off)";
        visit(self.longest, OptionField{"cycle_piece_s", "cycle-piece-s", longest, "cycle piece", "in [0, 3600] seconds", 0, 3600});
        const char* similarity = "kernel method: discrepancy below which a piece recurs as the same half-cycle (0..2)";
        visit(self.similarity, OptionField{"cycle_similarity", "cycle-similarity", similarity, "cycle similarity", "in [0, 2]", 0, 2});
    }
};

/// The same settings in clips.
struct CycleClips {
    Eigen::Index longest = 32;
    double similarity = 0.6;
};

/// `cuts` (increasing clips) without the cuts inside recurring runs of short pieces.
std::vector<Eigen::Index> merge_cycles(const KernelBand& kernel, const std::vector<Eigen::Index>& cuts,
                                       const CycleClips& settings);

}  // namespace mocapseg
