// SPDX-License-Identifier: MIT
#pragma once
// Segmentations as text for people and tools: JSON (the CLI's default), CSV, a plain-text table,
// ELAN (EAF) and Audacity label tracks. Each is a pure function of the segmentation (and for JSON
// the parameters that made it), so outputs need nothing of the pipeline but result.hpp.
//
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options);
//   mocapseg::write_file_atomically("86_01.json", mocapseg::to_json(s, mocapseg::parameters(options), "86_01.amc"));
#include "mocapseg/result.hpp"

#include <string>
#include <vector>

namespace mocapseg {

/// The JSON document described in the README ("Output format"): input, frames, fps, clips,
/// parameters, cuts, segments, and with `timing` the per-stage milliseconds. Pretty-printed.
std::string to_json(const Segmentation& segmentation, const std::vector<Parameter>& parameters, const std::string& input,
                    const StageTimes* timing = nullptr);

/// One CSV row per segment: start_frame,end_frame,start_s,end_s,label,behaviour (-1: not grouped), with a header line.
std::string to_csv(const Segmentation& segmentation);

/// A short readable summary: one line per segment.
std::string to_text(const Segmentation& segmentation, const std::string& input);

/// An ELAN annotation document (EAF 3.0): one tier "mocapseg" with one annotation per segment named
/// after its behaviour ("label N" without behaviours), times in milliseconds, those names as its
/// controlled vocabulary, linked to `media` (a video or audio recorded with the motion; empty: none).
/// `date` is the document's ISO 8601 DATE; empty: the current UTC time.
std::string to_eaf(const Segmentation& segmentation, const std::string& media, const std::string& date = "");

/// An Audacity label track: one line "start_s<TAB>end_s<TAB>label N" per segment, 6 decimals.
std::string to_labels(const Segmentation& segmentation);

}  // namespace mocapseg
