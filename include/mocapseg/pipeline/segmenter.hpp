#pragma once
// The whole method in one call: features -> clips -> clip PCA -> similarity band -> graph ->
// spectral embedding -> k-means++ -> filters -> segments. Configuration (Options) is separate from
// the data; the same data and options give the same Result on every run.
//
//   mocapseg::Options options;                 // the documented defaults
//   options.clusters = 10;
//   mocapseg::Result r = mocapseg::segment_file("86_01.amc", options);
//   for (const auto& cut : r.cuts) std::printf("%ld %.3f\n", cut.frame, cut.time_s);
//
// Streaming use (bounded memory for recordings of any length):
//   mocapseg::Segmenter s(options, 56);
//   while (source.next(row)) s.push(row);
//   mocapseg::Result r = s.finish(120.0);
#include "mocapseg/stages/graph.hpp"
#include "mocapseg/features/motion_source.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace mocapseg {

struct Options {
    int clip_length = 15;          // k: frames per clip (>= 2)
    int clusters = 10;             // m: eigenvectors and k-means clusters
    double variance_kept = 0.90;   // share of a clip's variance its PCA axes keep
    double sigma = 50.0;           // temporal Gaussian width, in clips (see README, "Choosing the defaults")
    int neighbours = 10;           // K: graph edges kept per clip
    int median_window = 7;         // largest window of the adaptive median filter (odd)
    int mode_window = 9;           // window of the "most frequent" filter, in clips (odd)
    int min_segment = 20;          // segments shorter than this many clips are merged away
    std::uint64_t seed = 1;        // k-means++ seed
    int restarts = 10;             // k-means++ restarts; the lowest inertia wins
};

/// Throws mocapseg::Error naming the first option that cannot work.
void validate(const Options& options);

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

/// Wall time of each stage, in milliseconds.
struct StageTimes {
    double read = 0, features = 0, clip_pca = 0, graph = 0, embedding = 0, kmeans = 0, filters = 0;
    double total() const { return read + features + clip_pca + graph + embedding + kmeans + filters; }
};

struct Result {
    long frames = 0;
    double fps = 0.0;
    Eigen::Index clips = 0;
    std::vector<Cut> cuts;
    std::vector<Segment> segments;
    std::vector<int> labels_clustered;   // per clip, from k-means
    std::vector<int> labels_median;      // after the adaptive median filter
    std::vector<int> labels_mode;        // after the mode filter
    std::vector<int> labels_final;       // after merging short segments
    SimilarityBand band;                 // raw clip similarities (for reports)
    StageTimes times;
};

/// Streaming segmenter: push feature rows one frame at a time; only the current clip and a window
/// of clip bases are held.
class Segmenter {
public:
    Segmenter(const Options& options, int dimension);
    /// Room for `frames` frames, so that the similarity band does not grow by copying (a million
    /// frames' band is 40 MB); an upper bound will do, as memory reserved but never used is never
    /// touched.
    void reserve(long frames);
    void push(const double* frame);
    long frames() const { return frames_; }
    /// Runs the rest of the pipeline. Throws mocapseg::Error if there are fewer than 2 clips or
    /// more clusters than clips.
    Result finish(double fps);
    /// Adds time spent outside the segmenter (reading, features) to the result's stage times.
    void add_input_times(double read_ms, double features_ms);

private:
    void close_clip();

    Options options_;
    int dimension_;
    Eigen::MatrixXd clip_;          // clip_length x dimension, filled row by row
    int clip_rows_ = 0;
    long frames_ = 0;
    BandBuilder band_;
    StageTimes times_;
};

/// Segments feature rows (frames x dimension) recorded at `fps`.
Result segment(const Eigen::MatrixXd& features, double fps, const Options& options);

/// Segments a motion file (.amc or .bvh), streaming it.
Result segment_file(const std::string& path, const Options& options, const InputOptions& input = {});

}  // namespace mocapseg
