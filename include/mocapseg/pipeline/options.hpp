// SPDX-License-Identifier: MIT
#pragma once
// The settings of the whole pipeline: one option struct per stage, each with its own defaults and
// checks, composed in the order the stages run.
//
//   mocapseg::Options options;            // the documented defaults: the kernel method
//   options.change_points.penalty = 1.5;  // seconds: fewer cuts
//   mocapseg::validate(options);          // throws mocapseg::OptionError naming the first bad field
//
//   mocapseg::Options paper;
//   paper.method = mocapseg::Method::paper;
//   paper.kmeans.clusters = 6;            // m: an option of the paper's method alone
//   paper.filters.min_segment = 10;       // in clips
//   mocapseg::validate(paper);            // fine; without the method line it throws: m would be ignored
//
// Every field is listed once, in its stage's fields(); Options::fields visits them all in order.
// That one list makes the JSON "parameters", the SVG report's subtitle, the command-line flags and
// their --help defaults:
//
//   mocapseg::Options::fields(options, [](auto& value, const mocapseg::OptionField& field) {
//       std::cout << "--" << field.flag << " " << value << "  " << field.help << "\n";
//   });
#include "mocapseg/result.hpp"
#include "mocapseg/stages/behaviours.hpp"
#include "mocapseg/stages/change_points.hpp"
#include "mocapseg/stages/clip_kernel.hpp"
#include "mocapseg/stages/clip_pca.hpp"
#include "mocapseg/stages/clips.hpp"
#include "mocapseg/stages/cut_placement.hpp"
#include "mocapseg/stages/cut_score.hpp"
#include "mocapseg/stages/cycle_merge.hpp"
#include "mocapseg/stages/filters.hpp"
#include "mocapseg/stages/graph.hpp"
#include "mocapseg/stages/interruptions.hpp"
#include "mocapseg/stages/kmeans.hpp"
#include "mocapseg/stages/take_edges.hpp"
#include "mocapseg/stages/transition_merge.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace mocapseg {

/// Which method cuts the recording.
enum class Method {
    kernel,   // the default: kernel change points (clip_kernel, change_points, cycle_merge, transition_merge,
              // cut_placement, take_edges, interruptions, cut_score)
    paper     // Hu et al. exactly as published: graph, embedding, k-means, filters
};

/// "kernel" or "paper".
const char* method_name(Method method);

struct Options {
    Method method = Method::kernel;
    PcaOptions pca;                   // variance kept (both methods)
    // The paper's method; its lengths are in clips of k frames, as the paper gives them.
    ClipOptions clips;                // k
    GraphOptions graph;               // sigma, K
    KMeansOptions kmeans;             // m (also the embedding's eigenvectors), restarts, seed
    FilterOptions filters;            // median, mode, minimum segment
    // The kernel method; its durations are in seconds, so they mean the same at every frame rate.
    KernelOptions kernel;             // clip duration, pose window, weight, bandwidth
    ChangePointOptions change_points; // penalty, shortest and longest segment
    CycleOptions cycles;              // the halves of a periodic behaviour: longest half, recurrence
    TransitionOptions transitions;    // the longest piece that is a transition
    PlacementOptions placement;       // how far a cut may move, guard
    TakeEdgeOptions edges;            // a behaviour cut short by the take's start or end: its length, contrast
    InterruptionOptions interruptions;  // a short behaviour inside a steady one: its length, the flanks, contrast
    CutScoreOptions score;            // score window, floor
    // Both methods: how alike segments must be to share a behaviour.
    BehaviourOptions behaviours;      // motion and pose scales, cross-recording threshold, trim

    /// Every field of both methods (the command line offers them all).
    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        paper_fields(self, visit);
        BehaviourOptions::fields(self.behaviours, visit);   // both methods
        kernel_fields(self, visit, /*with_pca=*/false);     // listed with the paper's already
    }

    /// The fields `self.method` uses (what a result's "parameters" lists).
    template <class Self, class Visit>
    static void method_fields(Self& self, Visit&& visit) {
        if (self.method == Method::paper) paper_fields(self, visit);
        else kernel_fields(self, visit, /*with_pca=*/true);
        BehaviourOptions::fields(self.behaviours, visit);
    }

    /// The paper method's fields, in the order its stages run.
    template <class Self, class Visit>
    static void paper_fields(Self& self, Visit&& visit) {
        ClipOptions::fields(self.clips, visit);
        PcaOptions::fields(self.pca, visit);
        GraphOptions::fields(self.graph, visit);
        KMeansOptions::fields(self.kmeans, visit);
        FilterOptions::fields(self.filters, visit);
    }

    /// The kernel method's fields, in the order its stages run (the variance kept with the kernel's).
    template <class Self, class Visit>
    static void kernel_fields(Self& self, Visit&& visit, bool with_pca) {
        KernelOptions::fields(self.kernel, visit);
        if (with_pca) PcaOptions::fields(self.pca, visit);
        ChangePointOptions::fields(self.change_points, visit);
        CycleOptions::fields(self.cycles, visit);
        TransitionOptions::fields(self.transitions, visit);
        PlacementOptions::fields(self.placement, visit);
        TakeEdgeOptions::fields(self.edges, visit);
        InterruptionOptions::fields(self.interruptions, visit);
        CutScoreOptions::fields(self.score, visit);
    }
};

/// The kernel method's settings in clips at frame rate `fps` (durations rounded to whole clips).
struct KernelClips {
    int clip_length = 15;            // frames: max(2, round(clip duration x fps))
    double clip_seconds = 0.125;     // clip_length / fps
    int pose_window = 16;            // clips, at least 1
    ChangePointClips change_points;  // min and max segment, penalty in clips
    CycleClips cycles;
    TransitionClips transitions;
    PlacementClips placement;
    TakeEdgeClips edges;
    InterruptionClips interruptions;
    CutScoreClips score;
    int band_width = 159;            // clips: the longest segment's pairs and two score windows fit
};
/// Throws mocapseg::Error if the settings cannot work at `fps` (a clip or the band far too long at that
/// rate: a property of the input's rate, so not an OptionError, which validate() finds before any input).
KernelClips kernel_clips(const Options& options, double fps);

/// The method that alone uses `field` (paper: k, m, sigma, ...; kernel: penalty_s, ...), or none for a
/// field both methods use (the variance kept, the behaviours). Made from Options::method_fields.
std::optional<Method> method_of(const OptionField& field);

/// The method of options set by name (a command line's flags, Python's keywords): `chosen` if the
/// caller chose one, else the method whose own option is set (`is_set(field)`), else the default.
/// Throws OptionError for an option of the method not chosen, or options of both methods: each would
/// otherwise be ignored.
Method method_for(std::optional<Method> chosen, const std::function<bool(const OptionField&)>& is_set);

/// What validate() makes of an option that only the other method uses, set away from its default.
enum class OtherMethodOptions {
    reject,   // an OptionError: the method would silently ignore it (the default)
    ignore    // allowed and unchecked, e.g. for a caller that keeps the settings of both methods
};

/// Throws mocapseg::OptionError naming the first option that cannot work, or (unless `other` is
/// ignore) that only the method not chosen uses and differs from its default.
void validate(const Options& options, OtherMethodOptions other = OtherMethodOptions::reject);

/// "method" and then every field the method uses, with its key, in the order of Options::method_fields.
std::vector<Parameter> parameters(const Options& options);

}  // namespace mocapseg
