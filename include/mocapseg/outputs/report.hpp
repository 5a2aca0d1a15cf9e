// SPDX-License-Identifier: MIT
#pragma once
// A visual report of one segmentation: a single self-contained SVG (no external files or fonts)
// that shows, on one time axis in seconds, what the method decided:
//   - the band it decided on as a heat map (cells outside the band blank, diagonal 1), pooled to at
//     most max_cells x max_cells so that hour-long recordings stay small: the clip kernel for the
//     kernel method, the clip-similarity matrix for the paper's;
//   - kernel method: each cut's score as a bar (<rect class="cut-score">) against the floor
//     (<line class="score-floor">), and the cuts the floor removed (<rect class="removed-cut"
//     data-frame="...">);
//   - paper method: the per-clip labels after k-means, after the median filter and after the mode
//     filter and merging, as coloured bars: one <rect class="run clustered|median|final lN"> per run;
//   - both: the behaviours (<rect class="run behaviour bN">, in a palette of their own) and the cuts
//     as vertical lines (<line class="cut" data-frame="...">);
//   - with truth: the truth intervals (<rect class="truth-interval">) with their most likely cuts
//     (<line class="truth-cut">), the truth segments when known, and A and F1 in the title;
//   - a legend naming the colours and the heat map's scale.
// The subtitle lists the parameters, wrapped to the page.
//
// The band, the cut decisions and the label rows are not part of a Segmentation: the report takes
// them from a mocapseg::Trace that watched the segmenter run.
//
//   mocapseg::Trace trace;
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options, {}, &trace);
//   mocapseg::ReportOptions report;
//   report.truth = mocapseg::read_truth("truth.tsv").at(mocapseg::trial_name("86_01.amc"));
//   mocapseg::write_file_atomically("86_01.svg",
//       mocapseg::to_svg(s, trace, mocapseg::parameters(options), "86_01.amc", report));
#include "mocapseg/eval/metrics.hpp"
#include "mocapseg/pipeline/observer.hpp"
#include "mocapseg/result.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace mocapseg {

/// The clip-similarity matrix pooled into square cells of `clips_per_cell` clips per side.
struct HeatMap {
    Eigen::MatrixXd cells;            // mean of the in-band entries a cell covers; NaN when it covers none
    Eigen::Index clips_per_cell = 1;  // cell c covers clips [c * clips_per_cell, (c + 1) * clips_per_cell)
};

/// Entry (i, j) of the full matrix is band.at(min(i, j), |i - j|) for 1 <= |i - j| <= band.width,
/// 1 on the diagonal and absent outside the band. clips_per_cell = ceil(clips / max_cells), so
/// the map has at most max_cells (>= 1) cells per side. Mean pooling keeps a cell's colour
/// independent of how many of its entries lie in the band.
HeatMap similarity_heat_map(const SimilarityBand& band, Eigen::Index max_cells);
/// The same for the kernel method's clip kernel.
HeatMap kernel_heat_map(const KernelBand& kernel, Eigen::Index max_cells);

struct ReportOptions {
    Eigen::Index max_cells = 200;      // heat-map cells per side, at most (~15 bytes of SVG per cell)
    std::optional<TrialTruth> truth;   // draws the truth and scores the cuts against it
    EvalOptions evaluation;            // tolerance of the F1 in the title
};

/// The SVG report of `segmentation` of the file `input`, with what `trace` recorded of the run (the
/// paper method's band and labels, or the kernel method's kernel and cuts) and `parameters` in the
/// subtitle. Throws mocapseg::Error if the truth and the segmentation
/// disagree on the frame count.
std::string to_svg(const Segmentation& segmentation, const Trace& trace, const std::vector<Parameter>& parameters,
                   const std::string& input, const ReportOptions& report = {});

}  // namespace mocapseg
