// SPDX-License-Identifier: MIT
#pragma once
// A behaviour cut short by the start or the end of the take. The change-point search buys a cut with
// what it gains, about the piece's length times how much it differs (change_points.hpp), so the 1.5 s
// of jumping jacks a take starts with, because the recording began late, rarely pays the penalty that
// keeps a long behaviour whole. This stage asks a question that does not grow with length: are the
// first (or the last) L clips of the take, for some L from `shortest` to `longest`, unlike every
// stretch of L clips in the rest of their segment? When the least kernel discrepancy (clip_kernel.hpp)
// between the piece and those stretches is at least `contrast`, the piece is a behaviour of its own and
// is cut off, at the L whose least discrepancy is largest. The test decides both ways: a first or last
// piece of `shortest` to `longest` that the search set off itself, and that fails the test against the
// segment next to it, is joined to that segment again, so the take's two ends do not hang on the
// penalty (at a quarter less, the search sets off the last 2.5 s of 14_14's twist, where the subject
// stops; the piece recurs in the twist before it).
//
//   std::vector<Eigen::Index> cuts = mocapseg::split_take_edges(kernel, placed, {12, 28, 0.5});
//
// What keeps it from cutting what is no behaviour: the start of a periodic exercise recurs later in
// its segment, so its least discrepancy is small; the stretches are as long as the piece, so a slow
// change inside a behaviour is compared at the same scale; and only the two ends of a take are
// tested, where nothing follows or precedes the piece to pay for a cut with. Inside a take the same
// test fails: the sub-movements of an exercise (one knee before both, one side of a toe touch) differ
// from the rest of their segment by 0.70 to 0.94, as much as behaviours do (README, "Choosing the
// defaults", issue 18's fourth round); inside a take, interruptions.hpp asks in addition that the
// behaviour around the piece be steady.
//
// The numbers, from the development recordings and their trimmed and shortened takes: different
// behaviours differ by 0.7 to 1.4 in the kernel; leave-one-recording-out (make validate's (e)) over
// shortest 1.25, 1.5 and 1.75 s and contrast 0.4, 0.45, 0.5 and 0.6 chose 1.5 s in every fold and 0.5
// in three (0.45 in the fourth). Below 1.5 s, 13_29's last second (the subject rises from the last
// squat) is cut off; from a contrast of 0.4125 up the four recordings as they are keep every cut.
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/clip_kernel.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The stage's settings, in seconds.
struct TakeEdgeOptions {
    double shortest = 1.5;    // s: the shortest piece tested (and the least the rest of its segment keeps)
    double longest = 3.5;     // s: the longest piece tested (0: off)
    double contrast = 0.5;    // least discrepancy from the rest of its segment that makes a piece a behaviour (0..2)

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        const char* shortest = "kernel method: shortest behaviour cut off at the start or end of a take, in seconds";
        const char* longest = "kernel method: longest behaviour cut off at the start or end of a take, in seconds (0: off)";
        const char* contrast =
            "kernel method: discrepancy from the rest of its segment that makes a take's first or last piece a behaviour (0..2)";
        visit(self.shortest, OptionField{"edge_piece_min_s", "edge-piece-min-s", shortest, "edge piece minimum",
                                         "positive, at most 3600 seconds", 0, 3600, true});
        visit(self.longest,
              OptionField{"edge_piece_max_s", "edge-piece-max-s", longest, "edge piece maximum", "in [0, 3600] seconds", 0, 3600});
        visit(self.contrast, OptionField{"edge_contrast", "edge-contrast", contrast, "edge contrast", "in [0, 2]", 0, 2});
    }
};

/// The same settings in clips: shortest and longest piece, and the contrast (no unit).
struct TakeEdgeClips {
    Eigen::Index shortest = 12, longest = 28;
    double contrast = 0.5;
};

/// `cuts` (increasing clips) with a cut added after the take's first piece and before its last when
/// each is a behaviour of its own (see above); the start is tested first, then the end of the take's
/// last segment as it is then. Before that, a first (last) segment of `shortest` to `longest` clips
/// next to one of at least `shortest` loses its cut when it fails the test against that segment. No
/// piece or rest is shorter than `shortest`, and a piece is compared only with the stretches the kernel
/// band holds together with it. The result is increasing.
std::vector<Eigen::Index> split_take_edges(const KernelBand& kernel, std::vector<Eigen::Index> cuts, const TakeEdgeClips& settings);

}  // namespace mocapseg
