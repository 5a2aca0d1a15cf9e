// SPDX-License-Identifier: MIT
#pragma once
// The whole method in one call. Configuration (Options) is separate from the data; the same data and
// options give the same Segmentation on every run.
//   kernel method (default): features -> clips of 0.125 s -> clip PCA -> similarity band -> clip
//     kernel -> change points -> cut placement -> cut scores and floor -> segments;
//   paper method: features -> clips of k frames -> clip PCA -> similarity band -> graph -> spectral
//     embedding -> k-means++ -> filters -> segments;
//   then, for both, behaviours: segments of alike motion share an id (stages/behaviours.hpp).
//
//   mocapseg::Options options;                 // the documented defaults
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options);
//   for (const auto& cut : s.cuts) std::printf("%ld %.3f %.2f\n", cut.frame, cut.time_s, cut.score);
//
// Streaming use (bounded memory for recordings of any length):
//   mocapseg::Segmenter segmenter(options, 56, 120.0);
//   while (source.next(row)) segmenter.push(row);
//   mocapseg::Segmentation s = segmenter.finish();
// or, from any MotionSource (a file, bytes in memory, a std::istream):
//   mocapseg::MotionSource source(bytes, "s3://lab/take.bvh", mocapseg::MotionFormat::bvh);
//   mocapseg::Segmentation s = mocapseg::segment_source(source, options);
//
// The costly part (paper: up to the embedding) does not depend on how many segments come out; a
// Fit keeps it, so the labelling can be repeated, e.g. with the number of cuts the caller wants:
//   mocapseg::Fit fit = mocapseg::fit_file("86_01.amc", options);
//   mocapseg::Segmentation own = fit.segment();      // as segment_file()
//   mocapseg::Segmentation six = fit.segment(6);     // exactly 6 cuts (stages/cut_count.hpp)
//
// What happens along the way (the band, the labels of each step, stage times) goes to an optional
// mocapseg::Observer (pipeline/observer.hpp), not into the result.
#include "mocapseg/features/motion_source.hpp"
#include "mocapseg/pipeline/observer.hpp"
#include "mocapseg/pipeline/options.hpp"
#include "mocapseg/result.hpp"

#include "mocapseg/stages/embedding.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>

namespace mocapseg {

/// A recording taken through the costly part of its method: the kernel method through its change
/// points, placement and scores, keeping each clip's mean features; the paper's method up to the
/// spectral embedding (k-means and the filters are cheap and may be repeated). The same Fit and
/// arguments give the same Segmentation.
class Fit {
public:
    /// The method's own segmentation (the kernel method's cuts; the paper's: k-means, then the filters).
    Segmentation segment(Observer* observer = nullptr) const;
    /// Exactly `cuts` cuts: the method's segments with cuts merged away or added (with_cut_count), on
    /// the clips' mean features (kernel; a cut the method made keeps its score, a placed one has NaN)
    /// or the spectral embedding (paper). Throws mocapseg::Error unless 0 <= cuts < clips().
    Segmentation segment(long cuts, Observer* observer = nullptr) const;

    long frames() const { return frames_; }
    double fps() const { return fps_; }
    long clips() const { return clips_; }
    /// Paper method: the clips x m spectral embedding, on which k-means runs and another number of cuts
    /// is placed. Throws mocapseg::Error for the kernel method, which has none.
    const Embedding& embedding() const;
    /// Kernel method: each clip's mean feature row (clips x dimension), on which another number of
    /// cuts is placed. Throws mocapseg::Error for the paper's method.
    const Eigen::MatrixXd& clip_means() const;
    const Options& options() const { return options_; }

private:
    friend class Segmenter;
    Segmentation segment(const long* cuts, Observer* observer) const;

    Options options_;
    long frames_ = 0;
    double fps_ = 0.0;
    int clip_length_ = 0;
    long clips_ = 0;
    Embedding embedding_;         // paper method
    Eigen::MatrixXd clip_means_;  // kernel method
    std::vector<int> labels_;     // kernel method: each clip's segment
    std::vector<double> scores_;  // kernel method: each cut's score
    StageTimes times_;            // of the stages run so far
    std::optional<BehaviourSummariser> summariser_;   // the segments' summaries, for behaviours
};

/// Streaming segmenter: push feature rows one frame at a time; only the current clip and a window
/// of clip bases are held (and, for the kernel method, each clip's feature sums).
class Segmenter {
public:
    /// `fps`: the recording's frame rate (the kernel method's durations become clips with it).
    /// Throws mocapseg::OptionError if `options` cannot work, mocapseg::Error if the rate is not
    /// positive and finite or the kernel method's durations are far too long at it. `observer`, if any, must outlive finish().
    Segmenter(const Options& options, int dimension, double fps, Observer* observer = nullptr);
    /// Room for `frames` frames, so that the similarity band does not grow by copying (a million
    /// frames' band is 40 MB); an upper bound will do, as memory reserved but never used is never
    /// touched.
    void reserve(long frames);
    void push(const double* frame);
    long frames() const { return frames_; }
    /// Runs the rest of the pipeline. Throws mocapseg::Error if there are fewer than 2 clips or
    /// (paper method) more clusters than clips.
    Segmentation finish();
    /// Runs the pipeline up to what does not depend on the number of cuts (see Fit); throws as
    /// finish() does.
    Fit fit();
    /// Adds time spent outside the segmenter (reading, features) to the stage times it reports.
    void add_input_times(double read_ms, double features_ms);

private:
    void close_clip();
    void fit_paper(Observer& observer, Fit& fit);
    void fit_kernel(Observer& observer, Fit& fit);

    Options options_;
    int dimension_;
    double fps_;
    KernelClips kernel_;            // the kernel method's settings in clips at fps_
    int clip_length_;
    Observer* observer_;
    ClipMeans means_;               // kernel method only
    Eigen::MatrixXd clip_;          // clip length x dimension, filled row by row
    int clip_rows_ = 0;
    long frames_ = 0;
    BandBuilder band_;
    BehaviourSummariser summariser_;
    StageTimes times_;
};

/// Fits feature rows (frames x dimension) recorded at `fps`, or a motion file, through the embedding.
Fit fit(const Eigen::MatrixXd& features, double fps, const Options& options, Observer* observer = nullptr);
Fit fit_file(const std::string& path, const Options& options, const InputOptions& input = {},
             Observer* observer = nullptr);

/// Segments feature rows (frames x dimension) recorded at `fps`.
Segmentation segment(const Eigen::MatrixXd& features, double fps, const Options& options, Observer* observer = nullptr);

/// Fits or segments what `source` delivers (a file, bytes in memory, a stream), streaming it; errors
/// name source.path().
Fit fit_source(MotionSource& source, const Options& options, Observer* observer = nullptr);
Segmentation segment_source(MotionSource& source, const Options& options, Observer* observer = nullptr);

/// Segments a motion file (.amc or .bvh), streaming it.
Segmentation segment_file(const std::string& path, const Options& options, const InputOptions& input = {},
                          Observer* observer = nullptr);

}  // namespace mocapseg
