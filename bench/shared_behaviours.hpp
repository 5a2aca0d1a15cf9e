// SPDX-License-Identifier: MIT
#pragma once
// How the behaviours stage scales: --shared-behaviours over a synthetic archive of N recordings, and
// one recording cut into many segments. Each runs in a fresh process (mocapseg-bench re-executed),
// so that its peak resident memory is its own.
//
//   const std::vector<SegmentSummaries> archive = bench::synthetic_archive(10000);   // 6.6 kB a segment
//   const json row = bench::time_archive_grouping(archive);   // row["ms"], row["behaviours"], row["checksum"]
//
// The archive is what an archive of CMU-like takes gives the stage: 55 features, 4 to 8 segments a
// take drawn from 3 to 5 of 400 behaviours (each a pose, a motion profile and a rank-3 subspace), a
// pose offset per take (another subject, another calibration) and a little noise per segment. Copies of
// one recording, which this benchmark timed before, are every pair a tie and no archive at all.
#include "mocapseg/result.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace bench {

using SegmentSummaries = std::vector<mocapseg::SegmentSummary>;

/// `recordings` synthetic recordings' segment summaries, the same for the same count on every run.
std::vector<SegmentSummaries> synthetic_archive(int recordings);

/// Times group_summaries over `archive` once: recordings, segments, ms (wall), cpu_ms, behaviours, and a checksum of
/// every id (equal checksums: equal results, to compare two builds).
nlohmann::json time_archive_grouping(const std::vector<SegmentSummaries>& archive);

}  // namespace bench
