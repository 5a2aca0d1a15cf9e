#include "mocapseg/eval/metrics.hpp"

#include "mocapseg/error.hpp"
#include "eval/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mocapseg {
namespace {

constexpr double not_available = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Cut metrics. Positions are boundaries: a predicted cut at frame c is boundary c - 1 (the last
// frame of the segment it ends), in the same terms as the truth numbers. The recording starts at
// boundary 0 and ends at N.

struct Interval {
    long first = 0;
    long last = 0;
};

long distance(const Interval& interval, long boundary) {
    return std::max({0L, interval.first - boundary, boundary - interval.last});
}

long distance_to_nearer_end(const Interval& interval, long frames) {
    return std::min(distance(interval, 0), distance(interval, frames));
}

std::vector<long> boundaries_of(const std::vector<long>& cuts, long frames) {
    std::vector<long> boundaries;
    for (const long cut : cuts) boundaries.push_back(std::clamp(cut, 1L, frames) - 1);
    std::sort(boundaries.begin(), boundaries.end());
    boundaries.erase(std::unique(boundaries.begin(), boundaries.end()), boundaries.end());
    return boundaries;
}

std::vector<Interval> intervals_of(const std::vector<TruthCut>& cuts) {
    std::vector<Interval> intervals;
    for (const TruthCut& cut : cuts) intervals.push_back({cut.first(), cut.last()});
    return intervals;
}

std::size_t nearest_interval(const std::vector<Interval>& intervals, long boundary) {
    std::size_t best = 0;
    for (std::size_t t = 1; t < intervals.size(); ++t)
        if (distance(intervals[t], boundary) < distance(intervals[best], boundary)) best = t;
    return best;
}

long distance_to_nearest_boundary(const Interval& interval, const std::vector<long>& boundaries) {
    long best = std::numeric_limits<long>::max();
    for (const long boundary : boundaries) best = std::min(best, distance(interval, boundary));
    return best;
}

// The paper's a and e (summed frame distances, divided by N).
void paper_terms(const std::vector<long>& boundaries, const std::vector<Interval>& intervals, long frames,
                 TrialMetrics& metrics) {
    long false_alarm = 0;
    long missed = 0;
    if (intervals.empty()) {
        for (const long boundary : boundaries) false_alarm += std::min(boundary, frames - boundary);
    } else if (boundaries.empty()) {
        for (const Interval& interval : intervals) missed += distance_to_nearer_end(interval, frames);
    } else {
        std::vector<bool> found(intervals.size(), false);
        for (const long boundary : boundaries) {
            const std::size_t nearest = nearest_interval(intervals, boundary);
            false_alarm += distance(intervals[nearest], boundary);
            found[nearest] = true;
        }
        for (std::size_t t = 0; t < intervals.size(); ++t)
            if (!found[t]) missed += distance_to_nearest_boundary(intervals[t], boundaries);
    }
    metrics.false_alarm = static_cast<double>(false_alarm) / static_cast<double>(frames);
    metrics.missed = static_cast<double>(missed) / static_cast<double>(frames);
    metrics.accuracy = 1.0 - metrics.false_alarm - metrics.missed;
}

double share(long part, std::size_t whole, std::size_t other) {
    if (whole == 0) return other == 0 ? 1.0 : 0.0;
    return static_cast<double>(part) / static_cast<double>(whole);
}

// One-to-one hits within `tolerance` frames: a maximum matching, and among those the one with the
// smallest total offset -- a min-cost assignment in which every inadmissible pair costs more than
// any sum of admissible offsets can.
CutScores cut_scores(const std::vector<long>& boundaries, const std::vector<TruthCut>& cuts, long tolerance,
                     double fps) {
    const auto rows = static_cast<Eigen::Index>(boundaries.size());
    const auto cols = static_cast<Eigen::Index>(cuts.size());
    const auto admissible = [&](Eigen::Index i, Eigen::Index j) {
        const TruthCut& cut = cuts[static_cast<std::size_t>(j)];
        return distance({cut.first() - tolerance, cut.last() + tolerance}, boundaries[static_cast<std::size_t>(i)]) == 0;
    };
    const auto offset = [&](Eigen::Index i, Eigen::Index j) {
        return std::abs(boundaries[static_cast<std::size_t>(i)] - cuts[static_cast<std::size_t>(j)].most_likely);
    };
    long largest_offset = 0;
    for (Eigen::Index i = 0; i < rows; ++i)
        for (Eigen::Index j = 0; j < cols; ++j)
            if (admissible(i, j)) largest_offset = std::max(largest_offset, offset(i, j));
    const long inadmissible_cost = largest_offset * static_cast<long>(std::min(rows, cols)) + 1;
    CountMatrix cost(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
        for (Eigen::Index j = 0; j < cols; ++j) cost(i, j) = admissible(i, j) ? offset(i, j) : inadmissible_cost;

    CutScores scores;
    scores.tolerance_frames = static_cast<double>(tolerance);
    long offset_sum = 0;
    const auto assignment = min_cost_assignment(cost);
    for (Eigen::Index i = 0; i < rows; ++i) {
        const Eigen::Index j = assignment[static_cast<std::size_t>(i)];
        if (j < 0 || !admissible(i, j)) continue;
        ++scores.hits;
        offset_sum += offset(i, j);
    }
    scores.precision = share(scores.hits, boundaries.size(), cuts.size());
    scores.recall = share(scores.hits, cuts.size(), boundaries.size());
    const double sum = scores.precision + scores.recall;
    scores.f1 = sum > 0 ? 2.0 * scores.precision * scores.recall / sum : 0.0;
    scores.mean_offset_frames =
        scores.hits > 0 ? static_cast<double>(offset_sum) / static_cast<double>(scores.hits) : not_available;
    scores.mean_offset_s = scores.mean_offset_frames / fps;
    return scores;
}

CutScores unavailable_scores() {
    CutScores scores;
    scores.precision = scores.recall = scores.f1 = not_available;
    scores.mean_offset_frames = scores.mean_offset_s = not_available;
    return scores;
}

long frame_count(const Prediction& prediction, const TrialTruth& truth) {
    if (prediction.frames > 0 && truth.frames > 0 && prediction.frames != truth.frames)
        throw Error("the prediction has " + std::to_string(prediction.frames) + " frames but the truth has " +
                    std::to_string(truth.frames));
    const long frames = prediction.frames > 0 ? prediction.frames : truth.frames;
    if (frames <= 0) throw Error("the frame count is unknown: expected it from the prediction or the truth");
    return frames;
}

// ---------------------------------------------------------------------------------------------
// Means

void add_cut_fields(CutScores& scores, std::vector<double*>& fields) {
    for (double* field : {&scores.tolerance_frames, &scores.precision, &scores.recall, &scores.f1,
                          &scores.mean_offset_frames, &scores.mean_offset_s})
        fields.push_back(field);
}

std::vector<double*> metric_fields(TrialMetrics& metrics) {
    std::vector<double*> fields{&metrics.accuracy, &metrics.false_alarm, &metrics.missed, &metrics.frame_accuracy};
    add_cut_fields(metrics.strict, fields);
    add_cut_fields(metrics.tolerant, fields);
    return fields;
}

std::vector<long*> count_fields(TrialMetrics& metrics) {
    return {&metrics.frames, &metrics.predicted_cuts, &metrics.truth_cuts, &metrics.strict.hits,
            &metrics.tolerant.hits};
}

}  // namespace

Prediction to_prediction(const Segmentation& result) {
    Prediction prediction;
    prediction.frames = result.frames;
    prediction.fps = result.fps;
    for (const Cut& cut : result.cuts) prediction.cuts.push_back(cut.frame);
    prediction.segments = result.segments;
    return prediction;
}

TrialMetrics evaluate_trial(const Prediction& prediction, const TrialTruth& truth, const EvalOptions& options) {
    if (!(prediction.fps > 0)) throw Error("expected a frame rate > 0, found " + std::to_string(prediction.fps));
    if (!(options.tolerance_s >= 0))
        throw Error("expected a tolerance >= 0 s, found " + std::to_string(options.tolerance_s));
    TrialMetrics metrics;
    metrics.frames = frame_count(prediction, truth);
    const std::vector<long> boundaries = boundaries_of(prediction.cuts, metrics.frames);
    metrics.predicted_cuts = static_cast<long>(boundaries.size());
    if (truth.has_cuts) {
        metrics.truth_cuts = static_cast<long>(truth.cuts.size());
        paper_terms(boundaries, intervals_of(truth.cuts), metrics.frames, metrics);
        const long tolerance = std::lround(options.tolerance_s * prediction.fps);
        metrics.strict = cut_scores(boundaries, truth.cuts, 0, prediction.fps);
        metrics.tolerant = cut_scores(boundaries, truth.cuts, tolerance, prediction.fps);
    } else {
        metrics.accuracy = metrics.false_alarm = metrics.missed = not_available;
        metrics.strict = metrics.tolerant = unavailable_scores();
    }
    metrics.frame_accuracy = prediction.segments.empty() || truth.segments.empty()
                                 ? not_available
                                 : frame_accuracy(prediction.segments, truth.segments, metrics.frames);
    return metrics;
}

TrialMetrics mean_of(const std::vector<TrialEvaluation>& trials) {
    TrialMetrics mean;
    std::vector<double*> means = metric_fields(mean);
    std::vector<long*> totals = count_fields(mean);
    std::vector<double> sums(means.size(), 0.0);
    std::vector<long> counted(means.size(), 0);
    for (const TrialEvaluation& trial : trials) {
        TrialMetrics row = trial.metrics;
        const std::vector<double*> values = metric_fields(row);
        for (std::size_t f = 0; f < values.size(); ++f) {
            if (std::isnan(*values[f])) continue;
            sums[f] += *values[f];
            ++counted[f];
        }
        const std::vector<long*> counts = count_fields(row);
        for (std::size_t f = 0; f < counts.size(); ++f) *totals[f] += *counts[f];
    }
    for (std::size_t f = 0; f < means.size(); ++f)
        *means[f] = counted[f] > 0 ? sums[f] / static_cast<double>(counted[f]) : not_available;
    return mean;
}

Evaluation evaluate(const std::map<std::string, Prediction>& predictions, const TruthSet& truth,
                    const EvalOptions& options) {
    Evaluation evaluation;
    for (const auto& [trial, prediction] : predictions) {
        const auto known = truth.find(trial);
        if (known == truth.end()) throw Error("expected ground truth for trial " + trial + ", found none");
        try {
            evaluation.trials.push_back({trial, evaluate_trial(prediction, known->second, options)});
        } catch (const Error& error) {
            throw Error("trial " + trial + ": " + error.message());
        }
    }
    evaluation.mean = mean_of(evaluation.trials);
    return evaluation;
}

double frame_accuracy(const std::vector<Segment>& predicted, const std::vector<TruthSegment>& truth, long frames) {
    if (frames <= 0) throw Error("expected a frame count > 0, found " + std::to_string(frames));
    const auto frame_count = static_cast<std::size_t>(frames);
    // Per frame, the index of its label (in order of first appearance); -1 where no segment lies.
    const auto paint = [&](const auto& segments, auto label_of) {
        std::vector<long> labels(frame_count, -1);
        std::vector<decltype(label_of(segments.front()))> seen;
        for (const auto& segment : segments) {
            const auto label = label_of(segment);
            auto index = std::find(seen.begin(), seen.end(), label) - seen.begin();
            if (index == static_cast<long>(seen.size())) seen.push_back(label);
            const long first = std::clamp(segment.start_frame, 1L, frames);
            const long last = std::clamp(segment.end_frame, 1L, frames);
            for (long f = first; f <= last; ++f) labels[static_cast<std::size_t>(f - 1)] = index;
        }
        return std::make_pair(labels, static_cast<Eigen::Index>(seen.size()));
    };
    // Behaviour ids name alike motion across the recording; k-means labels only where there are none.
    const bool grouped = std::all_of(predicted.begin(), predicted.end(), [](const Segment& s) { return s.behaviour >= 0; });
    const auto [predicted_labels, predicted_count] =
        paint(predicted, [grouped](const Segment& s) { return grouped ? s.behaviour : s.label; });
    const auto [true_labels, true_count] = paint(truth, [](const TruthSegment& s) { return s.label; });
    CountMatrix confusion = CountMatrix::Zero(predicted_count, true_count);
    for (std::size_t f = 0; f < frame_count; ++f)
        if (predicted_labels[f] >= 0 && true_labels[f] >= 0) ++confusion(predicted_labels[f], true_labels[f]);
    const auto assignment = max_weight_assignment(confusion);
    long agreeing = 0;
    for (Eigen::Index p = 0; p < predicted_count; ++p) {
        const Eigen::Index t = assignment[static_cast<std::size_t>(p)];
        if (t >= 0) agreeing += confusion(p, t);
    }
    return static_cast<double>(agreeing) / static_cast<double>(frames);
}

}  // namespace mocapseg
