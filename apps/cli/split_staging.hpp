// SPDX-License-Identifier: MIT
#pragma once
// --split: the pieces of every input (and, beside AMC pieces, their skeleton), staged so that they
// are committed together with the command's other outputs.
//
//   cli::Segments segments(files.size());              // segments[i]: input i's, if it was segmented
//   mocapseg::OutputSet outputs;
//   cli::stage_splits(files, segments, stamps, "pieces", false, "", read, targets, outputs);
//   outputs.commit();
#include <mocapseg/outputs/output_plan.hpp>
#include <mocapseg/outputs/split.hpp>
#include <mocapseg/result.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cli {

/// Per input: its segments and their behaviours' names (what the pieces are named by).
using Segments = std::vector<std::optional<mocapseg::Segmentation>>;

/// Stages the pieces in `outputs`. Every target is checked before any is written: against existing
/// files (unless `force`), against each other, the inputs (`read`) and the other outputs (`targets`).
/// Throws mocapseg::Error, having staged nothing that will be committed.
void stage_splits(const std::vector<std::string>& files, const Segments& segments,
                  const std::vector<std::optional<mocapseg::FileStamp>>& stamps, const std::string& folder, bool force,
                  const std::string& asf, const std::vector<std::string>& read, std::vector<std::string> targets,
                  mocapseg::OutputSet& outputs);

}  // namespace cli
