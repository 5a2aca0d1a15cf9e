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
#include <string>
#include <variant>
#include <vector>

namespace mocapseg {

struct Cut {
    long frame = 0;        // 1-based first frame of the new segment
    double time_s = 0.0;   // (frame - 1) / fps
};

struct Segment {
    long start_frame = 0;  // 1-based, inclusive
    long end_frame = 0;    // 1-based, inclusive
    double start_s = 0.0;  // (start_frame - 1) / fps
    double end_s = 0.0;    // end_frame / fps
    int label = 0;         // cluster label from k-means (0..m-1); equal labels: the same kind of motion
};

/// One segmented recording: `segments` cover frames 1..frames contiguously, and each cut is the
/// first frame of every segment but the first.
struct Segmentation {
    long frames = 0;
    double fps = 0.0;
    long clips = 0;                  // the clips of k frames the recording was cut into
    std::vector<Cut> cuts;
    std::vector<Segment> segments;
};

/// One setting that produced a segmentation, as outputs print it: "k" = 15, "sigma" = 50.0.
struct Parameter {
    std::string key;
    std::variant<long long, unsigned long long, double> value;
};

/// The timed stages of the pipeline, in the order they run.
enum class Stage { read, features, clip_pca, graph, embedding, kmeans, filters };
constexpr std::size_t stage_count = 7;

/// The stage's key in outputs: "read", "features", "clip_pca", "graph", "embedding", "kmeans", "filters".
const char* stage_key(Stage stage);

/// Wall time of each stage, in milliseconds.
struct StageTimes {
    std::array<double, stage_count> ms{};

    double& operator[](Stage stage) { return ms[static_cast<std::size_t>(stage)]; }
    double operator[](Stage stage) const { return ms[static_cast<std::size_t>(stage)]; }
    double total() const;
};

/// Every stage, in order, for loops over StageTimes.
constexpr std::array<Stage, stage_count> all_stages = [] {
    std::array<Stage, stage_count> stages{};
    for (std::size_t i = 0; i < stage_count; ++i) stages[i] = static_cast<Stage>(i);
    return stages;
}();

}  // namespace mocapseg
