#pragma once
// Accuracy of a segmentation against human ground truth (CMU subject 86: Barbič et al. 2004 cut
// triples and the ACA/HACA labelling).
//
//   mocapseg::TruthSet truth = mocapseg::read_truth("truth/barbic2004.tsv");          // cuts
//   truth = mocapseg::merge_truth(truth, mocapseg::read_truth("truth/aca_labels.tsv")); // + labels
//   mocapseg::Result r = mocapseg::segment_file("86_01.amc", options);
//   mocapseg::TrialMetrics m = mocapseg::evaluate_trial(mocapseg::to_prediction(r),
//                                                       truth.at(mocapseg::trial_name("86_01.amc")));
//   std::printf("A %.3f  F1 %.3f  frame accuracy %.3f\n", m.accuracy, m.tolerant.f1, m.frame_accuracy);
//
// Many trials: fill a std::map<std::string, Prediction> (trial name -> prediction) and call
// evaluate(); it returns one row per trial and the mean row.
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
// Frame conventions. A truth cut's numbers are kept as the files give them: each is the LAST frame
// of the segment the cut ends (ACA reads "walk 500 550 600" as walk = 1..550, next from 551). A
// predicted cut (Cut::frame) is the FIRST frame of the new segment. The metrics therefore compare
// the predicted boundary `frame - 1` with the truth numbers, so a prediction at 551 is exactly on a
// most likely frame of 550. In these terms the recording starts at boundary 0 and ends at N.
//
// Cut metrics of one trial with N frames (predicted cuts are first clamped to [1, N], then
// duplicates are dropped; a truth cut's interval is [min, max] of its three numbers):
//   - a = sum over predicted cuts of the distance (frames) to the nearest truth interval (0 inside;
//     a tie goes to the interval listed first), / N;
//   - e = sum over truth cuts that are no predicted cut's nearest interval (missed) of the distance
//     from the interval to the nearest predicted cut, / N;
//   - A = 1 - a - e (the paper's accuracy; not clamped, so it can be negative).
//   With no predicted cuts every truth cut is missed and costs its distance to the nearer end of
//   the recording; with no truth cuts every predicted cut costs its distance to the nearer end.
//   - precision / recall / F1: a predicted cut is a hit when it lies in a truth interval widened by
//     the tolerance on each side, every truth cut taking at most one hit (a maximum one-to-one
//     matching; among maximum matchings the one with the smallest total |offset|). The offset of a
//     hit is its distance to the truth cut's most likely frame. P = hits / predicted and R = hits /
//     truth; an empty side scores 1 only when the other side is empty too (else P, R = 0);
//     F1 = 2PR / (P + R), 0 when P + R = 0.
// Frame accuracy (as ACA/HACA report it): every frame 1..N gets its predicted and its true label;
// predicted labels are matched one-to-one to true labels so that the most frames agree (Hungarian
// algorithm); accuracy = agreeing frames / N. Frames no segment covers never agree; on overlapping
// predicted segments the later one wins.
// A metric that cannot be computed (no truth cuts known, no segments, no hits for the offset) is NaN.
#include "mocapseg/pipeline/segmenter.hpp"

#include <Eigen/Core>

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

struct EvalOptions {
    double tolerance_s = 0.5;  // widening of each truth interval for the tolerant scores
};

/// A segmentation of one trial.
struct Prediction {
    long frames = 0;               // N; 0: take the truth's frame count
    double fps = 120.0;            // converts the tolerance to frames and offsets to seconds
    std::vector<long> cuts;        // first frame of each new segment, any order
    std::vector<Segment> segments; // for frame accuracy; may be empty
};

Prediction to_prediction(const Result& result);

struct CutScores {
    double tolerance_frames = 0;    // round(tolerance_s * fps); 0 for the strict scores
    long hits = 0;
    double precision = 0, recall = 0, f1 = 0;
    double mean_offset_frames = 0;  // mean |hit - most likely| over hits; NaN without hits
    double mean_offset_s = 0;
};

struct TrialMetrics {
    long frames = 0;
    long predicted_cuts = 0;  // after clamping and dropping duplicates
    long truth_cuts = 0;
    double accuracy = 0;      // A = 1 - a - e
    double false_alarm = 0;   // a
    double missed = 0;        // e
    CutScores strict;         // tolerance 0
    CutScores tolerant;       // EvalOptions::tolerance_s
    double frame_accuracy = 0;
};

/// Throws mocapseg::Error if the prediction and the truth disagree on the frame count, or neither
/// knows it.
TrialMetrics evaluate_trial(const Prediction& prediction, const TrialTruth& truth, const EvalOptions& options = {});

struct TrialEvaluation {
    std::string trial;
    TrialMetrics metrics;
};

struct Evaluation {
    std::vector<TrialEvaluation> trials;  // in trial-name order
    TrialMetrics mean;                    // per metric the plain mean over trials (NaNs skipped);
                                          // counts (frames, cuts, hits) are sums
};

/// The mean row of `trials` (see Evaluation::mean).
TrialMetrics mean_of(const std::vector<TrialEvaluation>& trials);

/// Evaluates every predicted trial; throws mocapseg::Error if one has no truth.
Evaluation evaluate(const std::map<std::string, Prediction>& predictions, const TruthSet& truth,
                    const EvalOptions& options = {});

// Building blocks, public for testing and reuse.

using CountMatrix = Eigen::Matrix<long, Eigen::Dynamic, Eigen::Dynamic>;

/// Hungarian algorithm, O(n^3): for each row the column assigned to it (-1 when there are more rows
/// than columns and the row is left out) so that the summed cost is smallest. Rectangular matrices
/// are padded with zero-cost rows or columns.
std::vector<Eigen::Index> min_cost_assignment(const CountMatrix& cost);
/// The same maximising the summed weight.
std::vector<Eigen::Index> max_weight_assignment(const CountMatrix& weight);

/// Frame accuracy of predicted segments against true segments over frames 1..frames.
double frame_accuracy(const std::vector<Segment>& predicted, const std::vector<TruthSegment>& truth, long frames);

}  // namespace mocapseg
