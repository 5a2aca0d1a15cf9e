// SPDX-License-Identifier: MIT
#pragma once
// What runs in a fresh process (this binary re-executed with a hidden option), so that its peak
// resident memory is its own: one size of the scaling sweep, a synthetic archive grouped by
// --shared-behaviours, one recording cut into as many segments as it has clips. Each returns the
// JSON the child prints; run_self() starts such a child and returns what it printed.
//
//   const json row = json::parse(bench::run_self({"--child-archive", "1000"}));
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace bench {

/// `runs` runs of segment_file on `amc` with the default options: time, peak memory, threads.
nlohmann::json run_child_job(const std::string& amc, const std::string& asf, int runs);
/// --shared-behaviours over a synthetic archive of `recordings`: the grouping's time, the memory the
/// summaries take (resident before grouping) and the peak.
nlohmann::json run_archive_child(int recordings);
/// One recording cut into many segments: the behaviours stage's time and the process's peak.
nlohmann::json run_many_segments_child(const std::string& amc, const std::string& asf);

/// Runs this binary again with `args` and returns what it wrote to standard output; throws
/// mocapseg::Error if the child fails.
std::string run_self(const std::vector<std::string>& args);

}  // namespace bench
