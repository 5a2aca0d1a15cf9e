// SPDX-License-Identifier: MIT
#include "end_to_end.hpp"

#include "mocapseg/pipeline/observer.hpp"
#include "mocapseg/pipeline/segmenter.hpp"

#include <array>

namespace bench {
namespace {

/// Each stage's time as segment_file itself measures it, run after run: the product's own code
/// and float band, told through the pipeline's observer rather than re-enacted here.
class StageRecorder : public mocapseg::Observer {
public:
    std::vector<int> final_labels;   // each clip's final label in the latest run (either method)

    void on_labels(mocapseg::LabelStage stage, const std::vector<int>& labels) override {
        if (stage == mocapseg::LabelStage::final) final_labels = labels;
    }
    void on_stage_time(mocapseg::Stage stage, double ms) override {
        samples_[static_cast<std::size_t>(stage)].push_back(ms);
    }
    std::vector<StageResult> stages() const {
        std::vector<StageResult> stages;
        for (const mocapseg::Stage stage : mocapseg::all_stages) {
            const std::vector<double>& ms = samples_[static_cast<std::size_t>(stage)];
            if (ms.empty()) continue;   // a stage of the other method
            stages.push_back({mocapseg::stage_key(stage), wall_stats(ms)});   // the segmenter measures wall time only
        }
        return stages;
    }
    mocapseg::StageTimes median_times() const {
        mocapseg::StageTimes t;
        for (const mocapseg::Stage stage : mocapseg::all_stages)
            if (!samples_[static_cast<std::size_t>(stage)].empty()) t.add(stage, median_of(samples_[static_cast<std::size_t>(stage)]));
        return t;
    }

private:
    std::array<std::vector<double>, mocapseg::stage_count> samples_;
};

std::vector<long> cut_frames(const mocapseg::Segmentation& s) {
    std::vector<long> frames;
    for (const mocapseg::Cut& cut : s.cuts) frames.push_back(cut.frame);
    return frames;
}

}  // namespace

EndToEnd time_end_to_end(const MotionFile& file, const mocapseg::Options& options, int runs) {
    EndToEnd e;
    mocapseg::Trace first_trace(/*keep_band=*/false);
    const mocapseg::Segmentation first = mocapseg::segment_file(file.amc, options, input_for(file), &first_trace);  // warm-up
    e.clips = first.clips;
    e.cuts = first.cuts.size();
    Stopwatch watch;
    StageRecorder recorder;
    for (int r = 0; r < runs; ++r) {
        watch.start();
        const mocapseg::Segmentation result = mocapseg::segment_file(file.amc, options, input_for(file), &recorder);
        watch.stop();
        e.deterministic = e.deterministic && cut_frames(result) == cut_frames(first) &&
                          recorder.final_labels == first_trace.labels(mocapseg::LabelStage::final);
    }
    e.stats = watch.stats();
    e.stages = recorder.stages();
    e.median_times = recorder.median_times();
    return e;
}

}  // namespace bench
