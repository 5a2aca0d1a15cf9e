// SPDX-License-Identifier: MIT
#pragma once
// What the pipeline shows along the way, for whoever wants to watch, in each method's own terms:
// the band it decides on, what it decided there, and each stage's time. A report draws them, a
// benchmark times the stages, a test checks them; the result itself carries none of it, so a
// segmentation nobody watches keeps nothing but its cuts.
//
//   mocapseg::Trace trace;                                  // keeps everything it is shown
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options, {}, &trace);
//   trace.cuts.kept.scores;                                 // kernel method: each cut's score
//   trace.labels(mocapseg::LabelStage::clustered);          // paper method: one label per clip, from k-means
//   trace.times[mocapseg::Stage::change_points];            // ms
//
// Calls come from the thread that runs the segmenter, in pipeline order: on_input while a file is
// read (segment_file, segment_source), then
//   kernel method: on_kernel, on_cuts, on_labels(final);
//   paper method:  on_band, then on_labels for each LabelStage in order;
// then on_stage_time for each Stage the method ran, in order.
#include "mocapseg/result.hpp"
#include "mocapseg/stages/clip_kernel.hpp"
#include "mocapseg/stages/cut_score.hpp"
#include "mocapseg/stages/similarity_band.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace mocapseg {

/// The per-clip label sequences: the paper method's after each of its steps, in order, and for
/// both methods the final one (the kernel method's: each clip's segment number).
enum class LabelStage { clustered, median, mode, final };
constexpr std::size_t label_stage_count = 4;

/// The kernel method's cuts as its last stages decided them, in clips.
struct CutDecisions {
    std::vector<Eigen::Index> placed;   // after the search and the placement, before the floor
    ScoredCuts kept;                    // those the floor kept, with their scores
    double floor = 0.0;                 // the score a cut needed
};

class Observer {
public:
    virtual ~Observer() = default;
    /// While a motion source is read, every few thousand frames and at its end: the frames read so
    /// far, the bytes read and the input's size (0 when unknown), for progress.
    virtual void on_input(long frames, std::uintmax_t bytes_read, std::uintmax_t input_bytes) {
        (void)frames, (void)bytes_read, (void)input_bytes;
    }
    /// Paper method: the raw clip similarities the graph is built from; clips are `clip_length` frames.
    virtual void on_band(const SimilarityBand& band, int clip_length) { (void)band, (void)clip_length; }
    /// Kernel method: the clip kernel the change points are searched on; clips are `clip_length` frames.
    virtual void on_kernel(const KernelBand& kernel, int clip_length) { (void)kernel, (void)clip_length; }
    /// Kernel method: the cuts placed, and those the score floor kept.
    virtual void on_cuts(const CutDecisions& cuts) { (void)cuts; }
    /// One label per clip: paper method after k-means, the median filter, the mode filter, and
    /// (both methods) at the end.
    virtual void on_labels(LabelStage stage, const std::vector<int>& labels) { (void)stage, (void)labels; }
    /// The stage's wall time in milliseconds, once per stage the method ran.
    virtual void on_stage_time(Stage stage, double ms) { (void)stage, (void)ms; }
};

/// An observer that keeps what it is shown (the band or kernel only if asked to: it is the largest part).
class Trace : public Observer {
public:
    explicit Trace(bool keep_band = true) : keep_band_(keep_band) {}

    int clip_length = 0;
    SimilarityBand band;     // paper method
    KernelBand kernel;       // kernel method
    CutDecisions cuts;       // kernel method
    std::array<std::vector<int>, label_stage_count> label_rows;
    StageTimes times;

    const std::vector<int>& labels(LabelStage stage) const { return label_rows[static_cast<std::size_t>(stage)]; }

    void on_band(const SimilarityBand& b, int length) override {
        clip_length = length;
        if (keep_band_) band = b;
    }
    void on_kernel(const KernelBand& k, int length) override {
        clip_length = length;
        if (keep_band_) kernel = k;
    }
    void on_cuts(const CutDecisions& c) override { cuts = c; }
    void on_labels(LabelStage stage, const std::vector<int>& labels) override {
        label_rows[static_cast<std::size_t>(stage)] = labels;
    }
    void on_stage_time(Stage stage, double ms) override {
        times.ms[static_cast<std::size_t>(stage)] = ms;
        times.timed[static_cast<std::size_t>(stage)] = true;
    }

private:
    bool keep_band_;
};

}  // namespace mocapseg
