// SPDX-License-Identifier: MIT
#pragma once
// A short behaviour that interrupts a steady one: a 1.5 s jump or punch between two stretches of
// walking. The change-point search pays for the two cuts around it with what they gain, about the
// piece's length times how much it differs (change_points.hpp), so a behaviour under about 2.5 s
// between two alike ones stays inside them. This stage asks a question that does not grow with the
// piece's length: inside a segment, is there a piece [p, q) of L clips, from `shortest` to `longest`,
//   - whose `flank` clips on each side are steady (no two of their blocks of `block` clips differ by
//     `steady` or more in the kernel's discrepancy, clip_kernel.hpp) and alike each other (less than
//     `steady` apart): one behaviour, going on before and after the piece, and
//   - that is unlike every stretch of L clips of those flanks (least discrepancy at least `contrast`)?
// Of all such pieces of a segment the most unlike is cut out (a cut at p and one at q), and the
// segments either side are tested again.
//
//   std::vector<Eigen::Index> cuts = mocapseg::split_interruptions(kernel, placed, {12, 28, 28, 8, 0.6, 0.5});
//
// Why the flanks must be steady for 3.5 s: an exercise alternates sub-movements (one side of a toe
// touch, then the other, 2 s each) that differ from each other as much as behaviours do (0.9 to 1.3);
// a piece between two flanks of 1.5 s finds them everywhere (README, "Choosing the defaults", the
// fourth round). A flank of 3.5 s holds both sub-movements and is not steady; a walk, whose step
// repeats every second, is. A flank is judged in at least three blocks: the two halves of A | B | A
// are alike. In the development recordings and every derived set (30 fps and tempo 0.8 and 1.25
// included) the pieces between two steady, alike flanks score below 0.4, but for the short behaviours
// between two walks (0.72 to 1.02) and a clap grafted over a walk (0.95). The flank was chosen by
// leave-one-recording-out (make validate's (f)); at 2.6 s a half-cycle of a twist played at 0.8 times
// its speed passes as an interruption.
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/clip_kernel.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The stage's settings, in seconds; blocks are the shortest segment and "steady" is the cycle merge's
/// similarity (both set with those stages).
struct InterruptionOptions {
    double shortest = 1.5;    // s: the shortest interruption
    double longest = 3.5;     // s: the longest interruption (0: off)
    double flank = 3.5;       // s: how long the behaviour it interrupts must go on, steady, on each side
    double contrast = 0.5;    // least discrepancy from the flanks that makes a piece a behaviour (0..2)

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        const char* shortest = "kernel method: shortest behaviour cut out where it interrupts a steady one, in seconds";
        const char* longest = "kernel method: longest behaviour cut out where it interrupts a steady one, in seconds (0: off)";
        const char* flank = "kernel method: how long the interrupted behaviour must go on, steady, on each side, in seconds";
        const char* contrast = "kernel method: discrepancy from the steady behaviour around it that makes a piece a behaviour (0..2)";
        visit(self.shortest, OptionField{"interruption_min_s", "interruption-min-s", shortest, "interruption minimum",
                                         "positive, at most 3600 seconds", 0, 3600, true});
        visit(self.longest, OptionField{"interruption_max_s", "interruption-max-s", longest, "interruption maximum",
                                        "in [0, 3600] seconds", 0, 3600});
        visit(self.flank, OptionField{"interruption_flank_s", "interruption-flank-s", flank, "interruption flank",
                                      "positive, at most 3600 seconds", 0, 3600, true});
        visit(self.contrast,
              OptionField{"interruption_contrast", "interruption-contrast", contrast, "interruption contrast", "in [0, 2]", 0, 2});
    }
};

/// The same settings in clips: shortest and longest piece, flank, block; steady and contrast (no unit).
struct InterruptionClips {
    Eigen::Index shortest = 12, longest = 28, flank = 32, block = 8;
    double steady = 0.6, contrast = 0.5;
};

/// `cuts` (increasing clips) with the interruptions of steady behaviours cut out (see above). Pieces
/// and flanks lie inside one segment of `cuts`, and only those the kernel band holds whole (both flanks
/// and the piece) are tested. The result is increasing.
std::vector<Eigen::Index> split_interruptions(const KernelBand& kernel, std::vector<Eigen::Index> cuts, const InterruptionClips& settings);

}  // namespace mocapseg
