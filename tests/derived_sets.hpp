// SPDX-License-Identifier: MIT
#pragma once
// Derived recordings for validation: honest motion made from the four development recordings (CMU
// 86_01 and 86_09 with Barbič et al.'s cuts and ACA's labels; 13_29 and 14_14 with Fox et al.'s), with
// their truth moved along, so that short behaviours, subtle changes and low frame rates can be scored
// on data the defaults were not chosen on. Test-side code: used by the validator (tests/validate.cpp),
// the tests (test_derived_sets.cpp) and mocapseg-derive (writes the sets as AMC + truth TSV).
//
//   std::vector<derived::Take> four = derived::load_development(cmu_dir, exercise_dir);
//   std::vector<derived::DerivedSet> sets = derived::make_sets(four);       // every set, 30 fps too
//   std::vector<derived::CaseSet> cases = derived::prepare(sets);          // features, once
//   std::vector<derived::SetScore> scores = derived::score(cases, options); // one call per candidate
//   derived::print_tables(cases, scores);
//
// How each take is made (all on the raw AMC frames, every channel; features come afterwards from the
// project's reader path, FeatureExtractor::for_amc, as for a file):
//   - trimmed(take, L): frames from L s before the first most likely cut to L s after the last.
//   - shortened(take, segment, D): whole cycles removed from the middle of a labelled segment so that
//     D s of it remain (+-0.05 s), by one splice at the best pose-and-velocity match (find_splice), the
//     segment's first and last 0.25 s untouched. As Kovar et al. do, the join is blended: over 0.125 s
//     either side both sides' frames are slerped bone by bone, and the later part's root continues
//     on the floor from the earlier's (spliced).
//   - control_splices(take): one such splice inside every segment long enough to keep >= 4 s.
//   - grafted(...): the arms (clavicle to fingers) of another behaviour over a stretch of a walk,
//     cross-faded by slerp; kept only if plausible (check_plausibility: forward kinematics and limits).
//   - decimated(take, 4): every 4th frame, 120 -> 30 fps.
//   - retimed(take, 0.8): the same frames at 0.8 x the frame rate (96 fps), as a performer 0.8 x as fast
//     would be recorded: every duration x 1.25, every frame and truth number unchanged.
// Truth is moved by one rule for all of them (map_truth): a truth number b (the last frame of the
// segment a cut ends) becomes the count of the take's frames that come from frames <= b. Frames cut
// away therefore collapse onto the join; a cut whose most likely frame leaves the take (at or before
// its start, at or after its end) is dropped, and an earliest / latest outside it is clipped to the
// first / last boundary inside (1, frames - 1). Label segments are clipped the same way; empty ones go.
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/io/amc.hpp>
#include <mocapseg/io/skeleton.hpp>
#include <mocapseg/pipeline/options.hpp>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace derived {

/// Where frames were joined in a take, and how smooth the join is against the segment's own motion
/// (distances on the quaternions of every rotating bone, the root's included; see find_splice).
struct Splice {
    long boundary = 0;          // frames before the join in the take (the join is between it and +1)
    long removed = 0;           // frames taken out
    // Largest within the blend around the join against the median over the rest of the segment:
    double step = 0, typical_step = 0;                        // frame-to-frame pose distance
    double velocity_change = 0, typical_velocity_change = 0;  // its second difference
    double root_step = 0, typical_root_step = 0;              // the root's step on the floor (x, z)
    double high_step = 0, high_velocity_change = 0, high_root_step = 0;  // the segment's 95th percentiles
};

/// "-421 frames at 676; largest at the join / the segment's median (95th percentile): pose step 2.39 (1.2), ..."
std::string describe(const Splice& splice);

/// A recording as raw AMC frames with its truth.
struct Take {
    std::string name;        // "86_01", "86_01 seg2 jump shortened to 1.5 s"; as a file name: file_stem()
    std::string recording;   // the development recording it is made from ("86_01")
    std::shared_ptr<const mocapseg::Skeleton> skeleton;
    std::string asf;         // the skeleton's file
    mocapseg::AmcMotion motion;
    double fps = 120.0;
    mocapseg::TrialTruth truth;
    std::vector<long> source_frames;  // 1-based frame of the recording each frame comes from
    std::vector<Splice> splices;      // in take frames
    std::vector<long> marks;          // boundaries false cuts are counted near (the splices, or for an
                                      // unspliced reference the places its twin was spliced)
};

/// "subject 86" or "exercise": the source a development recording belongs to.
std::string source_of(const std::string& recording);

/// A take's or set's name as a file stem: spaces become '_' ("86_01_trimmed_1.5_s").
std::string file_stem(const std::string& name);

/// True when the four recordings and their truth are at `cmu_dir` and `exercise_dir`.
bool development_available(const std::string& cmu_dir, const std::string& exercise_dir);
/// 86_01, 86_09, 13_29, 14_14 with their merged truth (cuts and labels).
std::vector<Take> load_development(const std::string& cmu_dir, const std::string& exercise_dir);

/// The take's features as a file of it would give them (the default 14 joints, FeatureExtractor::for_amc).
Eigen::MatrixXd features(const Take& take);

/// Truth of a take made of `source_frames` (1-based frames of the truth's recording, increasing).
mocapseg::TrialTruth map_truth(const mocapseg::TrialTruth& truth, const std::vector<long>& source_frames);

/// The frames at `rows` (0-based, increasing) of `take`, truth mapped; marks and splices are dropped.
Take select_rows(const Take& take, const std::vector<long>& rows, const std::string& name);

/// Trimmed take: from `keep_s` before the first most likely cut to `keep_s` after the last, so the
/// first and the last segment keep round(keep_s x fps) frames each.
Take trimmed(const Take& take, double keep_s);

/// What find_splice may choose: remove rows [p, q) with first + guard <= p, q <= last + 1 - guard,
/// and min_removed <= q - p <= max_removed (shortened and control_splices: guard 0.25 s + the blend's
/// 0.125 s).
struct SpliceSearch {
    long first = 0, last = 0;     // 0-based rows of the segment, inclusive
    long guard = 30;              // rows kept at either end (the segment's transitions)
    long min_removed = 0, max_removed = 0;
    int window = 2;               // pose distance over rows -window..window around p and q
};
struct SpliceChoice {
    long p = -1, q = -1;          // remove rows [p, q); p < 0: no pair satisfies the search
    double distance = 0;          // the window's summed squared pose distance
};
/// Motion-graph transition rule (Kovar, Gleicher, Pighin 2002): the pair whose poses and velocities
/// (the pose distance summed over the window around p and around q) are closest; ties to the first.
SpliceChoice find_splice(const Take& take, const SpliceSearch& search);

/// `take` with rows [p, q) removed for each (p, q) of `cuts` (increasing, disjoint, 0.125 s from either
/// end): the root's x and z continue across each join (later frames offset by root(p) - root(q)), the
/// 0.25 s around each join blended from both sides (smoothstep weights, slerp per bone), truth mapped,
/// each join measured against the truth segment it falls in and marked. p == q changes nothing.
Take spliced(const Take& take, const std::vector<SpliceChoice>& cuts, const std::string& name);

/// The middle segment `segment` (index into take.truth.segments, neither first nor last) shortened
/// to remain_s within `tolerance_s`. Throws std::runtime_error if no splice fits.
Take shortened(const Take& take, std::size_t segment, double remain_s, double tolerance_s = 0.05);

/// Splice controls: in every labelled segment that keeps >= keep_s after losing >= 0.5 s, the best
/// splice removing between 0.5 s and all but keep_s (transitions kept as for shortened); for spliced().
std::vector<SpliceChoice> control_splices(const Take& take, double keep_s = 4.0);

/// The arm bones the graft moves: l/r clavicle, humerus, radius, wrist, hand, fingers, thumb.
std::vector<int> arm_bones(const mocapseg::Skeleton& skeleton);

/// `legs` with the arm bones of `arms` (same skeleton) over rows [from, to], taken from the arms
/// take's rows starting at arms_from, cross-faded in and out over fade_s by quaternion slerp (one-
/// and two-dof bones: their angles interpolated). Truth: a cut at the middle of each fade, earliest /
/// latest +-max(0.25 s, fade / 2); the frames between are labelled "<label>+<arm_label>".
Take grafted(const Take& legs, long from, long to, const Take& arms, long arms_from, const std::string& arm_label,
             const std::string& name, double fade_s = 0.25);

/// Positions of every bone's end (index = bone; the root: its position) by the ASF's forward
/// kinematics: G(bone) = G(parent) C M C^-1 with C the bone's axis and M its dof rotations (the
/// extractor's convention), end = end(parent) + length G direction.
std::vector<Eigen::Vector3d> bone_ends(const mocapseg::Skeleton& skeleton, const double* values, const std::vector<int>& offsets,
                                       bool degrees);

/// Over rows [from, to]: the hands' (wrist, hand, fingers, thumb ends) least distance to the torso's
/// axis (root to the thorax's end) and to the legs' (femur and tibia) axes, and the dof values out of
/// the ASF's limits.
struct Plausibility {
    double hand_to_torso = 0, hand_to_legs = 0;   // least over the frames, skeleton units
    long limit_violations = 0;                    // (frame, dof) pairs out of limits by > 1e-6
    std::string worst_limit;                      // the farthest one, "rhumerus dof 3 12.3 beyond"
};
Plausibility check_plausibility(const Take& take, long from, long to);
/// The radii a hand must stay outside of: torso = 1.2 x half the hip width (CMU 86: 10 cm), legs =
/// half that (5 cm), a body as slim as a slim adult's, so a hand inside goes through the body.
double torso_radius(const mocapseg::Skeleton& skeleton);
double leg_radius(const mocapseg::Skeleton& skeleton);
/// Per value of frame `row`: how far (degrees) it lies beyond its dof's ASF limits, 0 inside them.
std::vector<double> beyond_limits(const Take& take, long row);

/// Every `step`-th frame from the first, at fps / step, truth mapped.
Take decimated(const Take& take, int step);

/// The same frames, truth and marks at fps x `tempo` (> 0): the motion `tempo` times as fast.
Take retimed(const Take& take, double tempo);

/// A set of derived takes and how it was made.
struct DerivedSet {
    std::string name;           // "trimmed 1.5 s"
    std::string how;            // one line: how the takes were made
    std::vector<Take> takes;
    bool edge_cuts = false;     // score the share of first/last cuts found
    std::vector<std::string> notes;  // what a reader should know beyond `how` (the grafts' plausibility)
};

/// Every set: trimmed (1, 1.5, 2, 3 s), shortened (1.5, 2, 3 s), splice controls and their unspliced
/// twins, subtle changes, then the 30 fps version of each, then the recordings as they are and
/// trimmed 1.5 s at tempo 0.8 and 1.25.
std::vector<DerivedSet> make_sets(const std::vector<Take>& development);

/// What scoring a take needs, computed once.
struct Case {
    std::string name, recording;
    double fps = 120;
    Eigen::MatrixXd features;
    mocapseg::TrialTruth truth;
    std::vector<long> marks;
};
struct CaseSet {
    std::string name, how;
    bool edge_cuts = false;
    bool marked = false;        // some case has marks: count false cuts near them
    std::vector<Case> cases;
};
std::vector<CaseSet> prepare(const std::vector<DerivedSet>& sets);

struct CaseScore {
    double accuracy = 0, f1 = 0;
    long edge_found = 0, edge_cuts = 0;   // first/last truth cuts with a predicted cut within 0.5 s
    long false_cuts = 0;                  // predicted cuts 0.5 s or more from every truth cut's interval
    long false_near_marks = 0;            // of them, those within 1 s of a mark
};
struct SetScore {
    std::vector<CaseScore> cases;         // as CaseSet::cases
};
/// One case segmented with `options` and scored.
CaseScore score_case(const Case& c, const mocapseg::Options& options);
/// Every case of every set segmented with `options` and scored against its truth (F1 at 0.5 s).
std::vector<SetScore> score(const std::vector<CaseSet>& sets, const mocapseg::Options& options);

/// Per recording (mean over its cases), per source (mean of its recordings) and the mean of the
/// recordings, of A and F1, and the pooled share of first/last cuts found.
struct Summary {
    std::vector<std::string> recordings;   // those the set has cases of, in development order
    std::vector<double> accuracy, f1;      // per recording
    std::vector<long> edge_found, edge_cuts;
    double accuracy_86 = 0, f1_86 = 0, accuracy_exercise = 0, f1_exercise = 0, mean_accuracy = 0, mean_f1 = 0;
    long all_edge_found = 0, all_edge_cuts = 0, false_cuts = 0, false_near_marks = 0, cases = 0;
};
Summary summarize(const CaseSet& set, const SetScore& score);

/// How the sets were made, for a reader: per set its line, the splices' smoothness (median and largest
/// ratio of the join's pose step, velocity change and root step to the segment's median) and its notes.
void print_how(const std::vector<DerivedSet>& sets);

/// Mean F1 at 0.5 s of every set with one option scaled, beside the defaults', one column per option
/// (its factors in order, "0.852 / 0.762"), and each set's largest drop.
struct Variant {
    std::string option;   // "penalty_s"
    double factor = 1;    // 0.75
    std::vector<SetScore> scores;
};
void print_sensitivity(const std::vector<CaseSet>& sets, const std::vector<SetScore>& defaults, const std::vector<Variant>& variants);

/// Writes `set` to `folder` (created; refused if it holds anything): every take as <file_stem>.amc
/// (degrees, every bone of the motion), the skeletons beside them as <subject>.asf, and the truth of
/// all takes as cuts.tsv (barbic2004.tsv's columns) and labels.tsv (aca_labels.tsv's). Returns the
/// files written. Throws std::runtime_error naming the file on any failure.
std::vector<std::string> write_set(const DerivedSet& set, const std::string& folder);
/// One take as an AMC file at `path`.
void write_amc(const Take& take, const std::string& path);

/// One table per set: per recording, per source and mean; A / F1 at 0.5 s, edge cuts found, false cuts
/// near marks.
void print_tables(const std::vector<CaseSet>& sets, const std::vector<SetScore>& scores);

}  // namespace derived
