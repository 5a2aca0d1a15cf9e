// SPDX-License-Identifier: MIT
#pragma once
// Accuracy of a segmentation against human ground truth (eval/truth.hpp).
//
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options);
//   mocapseg::TrialMetrics m = mocapseg::evaluate_trial(mocapseg::to_prediction(s),
//                                                       truth.at(mocapseg::trial_name("86_01.amc")));
//   std::printf("A %.3f  F1 %.3f  frame accuracy %.3f\n", m.accuracy, m.tolerant.f1, m.frame_accuracy);
//
// Many trials: fill a std::map<std::string, Prediction> (trial name -> prediction) and call
// evaluate(); it returns one row per trial and the mean row.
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
// Frame accuracy (as ACA/HACA report it): every frame 1..N gets its predicted and its true label
// (the predicted label is the segment's behaviour id, or its k-means label when some segment has no
// behaviour, Segment::behaviour < 0); predicted labels are matched one-to-one to true labels so that
// the most frames agree (Hungarian algorithm); accuracy = agreeing frames / N. Frames no segment covers never agree; on overlapping
// predicted segments the later one wins.
// A metric that cannot be computed (no truth cuts known, no segments, no hits for the offset) is NaN.
//
// TrialMetrics::fields lists the metrics once, with their names; eval's JSON, Python's dict and the
// mean row are all made from it:
//
//   mocapseg::TrialMetrics::fields([&](auto member, const mocapseg::MetricField& field) {
//       if constexpr (std::is_arithmetic_v<std::decay_t<decltype(m.*member)>>)
//           std::printf("%s %g\n", field.name, static_cast<double>(m.*member));
//   });
#include "mocapseg/eval/truth.hpp"
#include "mocapseg/result.hpp"

#include <map>
#include <string>
#include <vector>

namespace mocapseg {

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

Prediction to_prediction(const Segmentation& segmentation);

/// A metric's names, for whatever lists the metrics (eval's JSON, Python's dict, the mean row).
struct MetricField {
    const char* name;              // "false_alarm": the member's name (Python's key)
    const char* symbol = nullptr;  // "a": the paper's symbol where it has one (eval's JSON key)

    const char* short_name() const { return symbol != nullptr ? symbol : name; }
};

struct CutScores {
    double tolerance_frames = 0;    // round(tolerance_s * fps); 0 for the strict scores
    long hits = 0;
    double precision = 0, recall = 0, f1 = 0;
    double mean_offset_frames = 0;  // mean |hit - most likely| over hits; NaN without hits
    double mean_offset_s = 0;

    /// Every field once, in output order: visit(&CutScores::member, MetricField).
    template <class Visit> static void fields(Visit&& visit) {
        visit(&CutScores::tolerance_frames, MetricField{"tolerance_frames"});
        visit(&CutScores::hits, MetricField{"hits"});
        visit(&CutScores::precision, MetricField{"precision"});
        visit(&CutScores::recall, MetricField{"recall"});
        visit(&CutScores::f1, MetricField{"f1"});
        visit(&CutScores::mean_offset_frames, MetricField{"mean_offset_frames"});
        visit(&CutScores::mean_offset_s, MetricField{"mean_offset_s"});
    }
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

    /// Every field once, in output order: visit(&TrialMetrics::member, MetricField); a member is a
    /// count (long), a metric (double, NaN when unknown) or CutScores (see CutScores::fields).
    template <class Visit> static void fields(Visit&& visit) {
        visit(&TrialMetrics::frames, MetricField{"frames"});
        visit(&TrialMetrics::predicted_cuts, MetricField{"predicted_cuts"});
        visit(&TrialMetrics::truth_cuts, MetricField{"truth_cuts"});
        visit(&TrialMetrics::accuracy, MetricField{"accuracy", "A"});
        visit(&TrialMetrics::false_alarm, MetricField{"false_alarm", "a"});
        visit(&TrialMetrics::missed, MetricField{"missed", "e"});
        visit(&TrialMetrics::strict, MetricField{"strict"});
        visit(&TrialMetrics::tolerant, MetricField{"tolerant"});
        visit(&TrialMetrics::frame_accuracy, MetricField{"frame_accuracy"});
    }
};

/// Throws mocapseg::Error if the prediction and the truth disagree on the frame count, neither knows
/// it, or a truth cut lies wholly past the recording's end (truth of another take).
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

/// Frame accuracy of predicted segments against true segments over frames 1..frames.
double frame_accuracy(const std::vector<Segment>& predicted, const std::vector<TruthSegment>& truth, long frames);

}  // namespace mocapseg
