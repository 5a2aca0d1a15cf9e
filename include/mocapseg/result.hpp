// SPDX-License-Identifier: MIT
#pragma once
// What a segmentation produces, as plain values: the cuts and the segments between them, and the
// settings and stage times that outputs print beside them. Depends on nothing else of mocapseg, so
// every output (JSON, CSV, ELAN, the SVG report, split files) and the evaluation depend on this
// header and not on the pipeline that filled it.
//
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options);
//   for (const mocapseg::Cut& cut : s.cuts) std::printf("%ld %.3f\n", cut.frame, cut.time_s);
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace mocapseg {

struct Cut {
    long frame = 0;        // 1-based first frame of the new segment
    double time_s = 0.0;   // (frame - 1) / fps
    // How different the two sides are: the kernel's MMD^2 between up to 2 s either side, 0 (alike)
    // to 2 (nothing in common); cuts below the floor (0.3) are not made. NaN where the method gives
    // no score (--method paper).
    double score = std::numeric_limits<double>::quiet_NaN();
};

struct Segment {
    long start_frame = 0;  // 1-based, inclusive
    long end_frame = 0;    // 1-based, inclusive
    double start_s = 0.0;  // (start_frame - 1) / fps
    double end_s = 0.0;    // end_frame / fps
    int cluster = -1;      // paper method: the segment's k-means cluster (0..m-1), equal clusters the same
                           // kind of motion; kernel method: -1 (it finds changes and clusters nothing; a
                           // segment's number is its place in Segmentation::segments)
    int behaviour = -1;    // behaviour id (0-based, by first appearance): equal ids are alike motion, also
                           // across the recordings of one batch; -1 if the segments were not grouped
};

/// What grouping segments into behaviours needs of one segment (stages/behaviours.hpp computes and
/// compares them); its size depends only on the feature dimension d, never on the segment's length.
struct SegmentSummary {
    std::vector<float> pose;      // d: mean feature row
    std::vector<float> motion;    // d: mean |x(t) - x(t-1)| per feature
    // d(d+1)/2 + 1: the mean projector of the clips' leading PCA axes, its upper triangle row by row
    // with off-diagonal entries times sqrt(2) (so a dot product is the Frobenius product), scaled to
    // unit norm; the last entry is 1 (the rest 0) when every clip holds still.
    std::vector<float> subspace;
};

/// One segmented recording: `segments` cover frames 1..frames contiguously, and each cut is the
/// first frame of every segment but the first.
struct Segmentation {
    long frames = 0;
    double fps = 0.0;
    long clips = 0;                  // the clips of k frames the recording was cut into
    std::vector<Cut> cuts;
    std::vector<Segment> segments;
    std::vector<SegmentSummary> summaries;     // one per segment, to group several recordings alike
    std::vector<std::string> behaviour_names;  // names of behaviour ids (index = id); missing or empty: "B<id>"
};

/// The name outputs give behaviour `id`: segmentation.behaviour_names[id] if given, else "B<id>".
std::string behaviour_name(const Segmentation& segmentation, int id);

/// What outputs call a segment: its behaviour's name, or if the segments were not grouped "cluster N"
/// (paper method) or "segment N", its place in `segmentation` (kernel method).
std::string segment_name(const Segmentation& segmentation, const Segment& segment);

/// One behaviour's share of a recording.
struct BehaviourTotal {
    int id = 0;
    long segments = 0;
    long frames = 0;
    double seconds = 0.0;
};

/// Every behaviour of `segmentation` in id order (ids without segments left out).
std::vector<BehaviourTotal> behaviour_totals(const Segmentation& segmentation);

/// One setting that produced a segmentation, as outputs print it: "k" = 15, "sigma" = 50.0.
struct Parameter {
    std::string key;
    std::variant<long long, unsigned long long, double, std::string> value;
};

/// The timed stages of both methods, in the order they run. A run times only its own method's:
///   both:   read, features (motion files only), clip_pca, ..., behaviours;
///   paper:  graph (the similarity band and the graph on it), embedding, kmeans, filters;
///   kernel: clip_kernel (the similarity band and the kernel on it), change_points (the search),
///           cut_placement, cut_scores (the scores and the floor).
enum class Stage {
    read, features, clip_pca, graph, embedding, kmeans, filters, clip_kernel, change_points, cut_placement, cut_scores,
    behaviours
};
constexpr std::size_t stage_count = 12;

/// The stage's key in outputs: "read", "features", "clip_pca", "graph", "embedding", "kmeans", "filters",
/// "clip_kernel", "change_points", "cut_placement", "cut_scores", "behaviours".
const char* stage_key(Stage stage);

/// Wall time of each stage a run timed, in milliseconds.
struct StageTimes {
    std::array<double, stage_count> ms{};
    std::array<bool, stage_count> timed{};   // the stages the run went through (its method's)

    /// Adds `time_ms` to `stage`, which the run went through.
    void add(Stage stage, double time_ms) {
        ms[static_cast<std::size_t>(stage)] += time_ms;
        timed[static_cast<std::size_t>(stage)] = true;
    }
    double operator[](Stage stage) const { return ms[static_cast<std::size_t>(stage)]; }
    bool ran(Stage stage) const { return timed[static_cast<std::size_t>(stage)]; }
    double total() const;
};

/// Every stage, in order, for loops over StageTimes.
constexpr std::array<Stage, stage_count> all_stages = [] {
    std::array<Stage, stage_count> stages{};
    for (std::size_t i = 0; i < stage_count; ++i) stages[i] = static_cast<Stage>(i);
    return stages;
}();

}  // namespace mocapseg
