// SPDX-License-Identifier: MIT
#pragma once
// What the pipeline shows along the way, for whoever wants to watch: the similarity band, the
// per-clip labels after each step, and each stage's time. A report draws the band and labels, a
// benchmark times the stages, a test checks them; the result itself carries none of it, so a
// segmentation nobody watches keeps nothing but its cuts.
//
//   mocapseg::Trace trace;                                  // keeps everything it is shown
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options, {}, &trace);
//   trace.labels(mocapseg::LabelStage::clustered);          // one label per clip, from k-means
//   trace.times[mocapseg::Stage::embedding];                // ms
//
// Calls come from the thread that runs the segmenter, in pipeline order: on_input while a file is
// read (segment_file, segment_source), on_band, then on_labels for each LabelStage in order, then
// on_stage_time for each Stage in order.
#include "mocapseg/result.hpp"
#include "mocapseg/stages/graph.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace mocapseg {

/// The per-clip label sequences of the pipeline, in order.
enum class LabelStage { clustered, median, mode, final };
constexpr std::size_t label_stage_count = 4;

class Observer {
public:
    virtual ~Observer() = default;
    /// While a motion source is read, every few thousand frames and at its end: the frames read so
    /// far, the bytes read and the input's size (0 when unknown), for progress.
    virtual void on_input(long frames, std::uintmax_t bytes_read, std::uintmax_t input_bytes) {
        (void)frames, (void)bytes_read, (void)input_bytes;
    }
    /// The raw clip similarities, before the graph is built from them; clips are `clip_length` frames.
    virtual void on_band(const SimilarityBand& band, int clip_length) { (void)band, (void)clip_length; }
    /// One label per clip: after k-means, the median filter, the mode filter, merging.
    virtual void on_labels(LabelStage stage, const std::vector<int>& labels) { (void)stage, (void)labels; }
    /// The stage's wall time in milliseconds, once per stage.
    virtual void on_stage_time(Stage stage, double ms) { (void)stage, (void)ms; }
};

/// An observer that keeps what it is shown (the band only if asked to: it is the largest part).
class Trace : public Observer {
public:
    explicit Trace(bool keep_band = true) : keep_band_(keep_band) {}

    int clip_length = 0;
    SimilarityBand band;
    std::array<std::vector<int>, label_stage_count> label_rows;
    StageTimes times;

    const std::vector<int>& labels(LabelStage stage) const { return label_rows[static_cast<std::size_t>(stage)]; }

    void on_band(const SimilarityBand& b, int length) override {
        clip_length = length;
        if (keep_band_) band = b;
    }
    void on_labels(LabelStage stage, const std::vector<int>& labels) override {
        label_rows[static_cast<std::size_t>(stage)] = labels;
    }
    void on_stage_time(Stage stage, double ms) override { times[stage] = ms; }

private:
    bool keep_band_;
};

}  // namespace mocapseg
