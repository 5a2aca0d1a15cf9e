// SPDX-License-Identifier: MIT
#pragma once
// The 10,616-frame case end to end (segment_file from the AMC on disk to the cuts), run after run,
// with each stage's time as the segmenter itself measures it (through its observer).
//
//   const bench::EndToEnd e = bench::time_end_to_end(case_file, mocapseg::Options{}, 10);
//   // e.stats.median (ms), e.stages[i].name / .stats, e.deterministic
#include "bench_input.hpp"
#include "measure.hpp"

#include "mocapseg/pipeline/options.hpp"

#include <string>
#include <vector>

namespace bench {

struct StageResult {
    std::string name;
    Stats stats;
};

struct EndToEnd {
    Stats stats;
    std::vector<StageResult> stages;      // inside segment_file, from its observer
    mocapseg::StageTimes median_times;    // the median of each
    long clips = 0;
    std::size_t cuts = 0;
    bool deterministic = true;            // the same cuts and labels every run
};

/// One warm-up, then `runs` timed runs of segment_file on `file` with `options`.
EndToEnd time_end_to_end(const MotionFile& file, const mocapseg::Options& options, int runs);

}  // namespace bench
