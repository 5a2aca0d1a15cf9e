// SPDX-License-Identifier: MIT
#pragma once
// Human ground truth of segmentations (CMU subject 86: Barbič et al. 2004 cut triples and the
// ACA/HACA labelling; the CMU exercise trials of Fox et al. 2014).
//
//   mocapseg::TruthSet truth = mocapseg::read_truth("truth/barbic2004.tsv");          // cuts
//   truth = mocapseg::merge_truth(truth, mocapseg::read_truth("truth/aca_labels.tsv")); // + labels
//   const mocapseg::TrialTruth& t = truth.at(mocapseg::trial_name("86_01.amc"));
//
// Truth files (read_truth tells them apart by their first non-blank line):
//   - "trial<TAB>cut_index..." (barbic2004.tsv): trial cut_index earliest most_likely latest
//     label_before_cut, one row per cut;
//   - "trial<TAB>segment_index..." (aca_labels.tsv): trial segment_index label start_frame
//     end_frame, 1-based inclusive, segments contiguous from frame 1;
//   - "86 01"-style block headers (ACA's mocap.txt): lines "label a b c", one per cut, the last line
//     of a block repeating the trial's frame count three times (the end, not a cut); trial "86_01".
// LF and CRLF, trailing spaces and blank lines are accepted. Malformed rows, non-numeric frames,
// missing or extra columns throw mocapseg::Error naming the file and line.
//
//
// Frame conventions: a truth cut's numbers are kept as the files give them, each the LAST frame of
// the segment the cut ends (ACA reads "walk 500 550 600" as walk = 1..550, next from 551); see
// eval/metrics.hpp for how they are compared with predicted cuts.
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace mocapseg {

/// A human-marked cut: earliest, most likely and latest frame, and the label of the segment it ends.
struct TruthCut {
    long earliest = 0;
    long most_likely = 0;
    long latest = 0;
    std::string label_before;

    /// The acceptable interval [first(), last()]: some triples in the data are out of order.
    long first() const;
    long last() const;
};

struct TruthSegment {
    std::string label;
    long start_frame = 0;  // 1-based, inclusive
    long end_frame = 0;    // 1-based, inclusive
};

bool operator==(const TruthCut& a, const TruthCut& b);
bool operator==(const TruthSegment& a, const TruthSegment& b);

/// What is known about one trial; a reader fills what its format carries.
struct TrialTruth {
    bool has_cuts = false;               // false: cut metrics are NaN (e.g. only labels were read)
    std::vector<TruthCut> cuts;          // in the order of the file
    long frames = 0;                     // 0 when unknown
    std::vector<TruthSegment> segments;  // empty when unknown
};

using TruthSet = std::map<std::string, TrialTruth>;  // trial name ("86_01") -> truth

/// Reads any of the three truth formats, chosen by content.
TruthSet read_truth(const std::string& path);
/// The same from a stream; `name` is used in error messages.
TruthSet read_truth(std::istream& in, const std::string& name);

/// Union of two truth sets: per trial, what one of them knows fills what the other lacks. Throws
/// mocapseg::Error if both know a trial's cuts, frame count or segments and they differ.
TruthSet merge_truth(TruthSet a, const TruthSet& b);

/// The trial name of a motion file: its file name without folders and extension ("86_01").
std::string trial_name(const std::string& path);

}  // namespace mocapseg
