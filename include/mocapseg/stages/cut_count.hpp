// SPDX-License-Identifier: MIT
#pragma once
// Exactly n cuts from a segmentation of per-clip points (the kernel method's clip means, the paper
// method's spectral embedding), for callers who know how many behaviours a take holds (and for code
// written for ruptures' predict(n_bkps=...)).
//
//   std::vector<mocapseg::LabelRun> runs = mocapseg::label_runs(filtered_labels);
//   runs = mocapseg::with_cut_count(embedding.vectors, runs, clusters.centers, 6, 20);   // 7 runs
//
// Starting from the pipeline's own segments, too many cuts are removed by merging the two
// neighbours whose union adds least to the within-segment squared distance among the points
// (Ward's criterion, bottom-up); too few are added by splitting the segment where one cut lowers
// that cost most (binary segmentation). The count the pipeline found itself returns its segments
// unchanged, and fewer cuts only remove cuts, more only add them.
#include "mocapseg/stages/label_runs.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// Runs over the rows of `points` (clips x dimensions) with exactly `cuts` + 1 runs. A merged
/// run keeps the label of its longer part; a new piece takes the label of the nearest row of
/// `centres` (the paper's k-means centres, or the kernel method's segment means, in the same space). New pieces are at least `min_length` rows where
/// the runs allow it, else at least one. Throws mocapseg::Error unless 0 <= cuts < rows.
std::vector<LabelRun> with_cut_count(const Eigen::MatrixXd& points, std::vector<LabelRun> runs,
                                     const Eigen::MatrixXd& centres, long cuts, int min_length);

}  // namespace mocapseg
