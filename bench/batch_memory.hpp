// SPDX-License-Identifier: MIT
#pragma once
// A batch's peak memory: mocapseg-cli -j 2 over 1, 2, 4, ... copies of one long file, each run its own
// process, its peak resident memory read by wait4. What one file frees must serve the next, in
// whichever worker: the peak may grow to two pipelines (two workers), not with the number of files.
//
//   const json rows = bench::batch_memory(MOCAPSEG_BENCH_CLI, file, {1, 2, 4, 8, 16});
//   // rows[i]["files"], rows[i]["peak_rss_mb"], rows[i]["over_one_file"]
#include "bench_input.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace bench {

/// Largest peak of a batch over the peak of one file (the workers are 2).
constexpr double kBatchMemoryTarget = 2.1;

/// One row per count in `file_counts`: {"files", "peak_rss_mb", "seconds", "over_one_file"}, the last
/// relative to the first count's peak. Throws mocapseg::Error if the CLI fails.
nlohmann::json batch_memory(const std::string& cli, const MotionFile& file, const std::vector<int>& file_counts);

}  // namespace bench
