// SPDX-License-Identifier: MIT
#include "mocapseg/eval/metrics.hpp"

#include "mocapseg/error.hpp"
#include "eval/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>
#include <type_traits>
#include <utility>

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

// Frame numbers of a truth file may be anything up to LONG_MAX: sums and widened ends saturate
// instead of overflowing.
long saturating_add(long a, long b) {
    long sum = 0;
    if (!__builtin_add_overflow(a, b, &sum)) return sum;
    return b > 0 ? std::numeric_limits<long>::max() : std::numeric_limits<long>::min();
}

long distance(const Interval& interval, long boundary) {
    return std::max({0L, saturating_add(interval.first, -boundary), saturating_add(boundary, -interval.last)});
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

// For each boundary (ascending), the interval nearest to it, a tie going to the one listed first:
// O((n + m) log m). An interval holding the boundary is nearest; among them the first listed is
// found by a sweep that adds intervals as their first frame is passed and asks, in a Fenwick tree
// over their last frames, for the smallest index among those ending at or after the boundary.
// Otherwise the nearest is the one ending last before it or the one starting first after it.
std::vector<std::size_t> nearest_intervals(const std::vector<Interval>& intervals, const std::vector<long>& boundaries) {
    const std::size_t m = intervals.size();
    std::vector<std::size_t> by_first(m), by_last(m);
    for (std::size_t t = 0; t < m; ++t) by_first[t] = by_last[t] = t;
    std::sort(by_first.begin(), by_first.end(), [&](std::size_t a, std::size_t b) {
        return std::make_pair(intervals[a].first, a) < std::make_pair(intervals[b].first, b);
    });
    // Last frames descending, so that "ends at or after b" is a prefix; equal ends by index.
    std::sort(by_last.begin(), by_last.end(), [&](std::size_t a, std::size_t b) {
        return std::make_pair(-intervals[a].last, a) < std::make_pair(-intervals[b].last, b);
    });
    std::vector<std::size_t> rank(m);
    for (std::size_t r = 0; r < m; ++r) rank[by_last[r]] = r;
    std::vector<std::size_t> smallest(m + 1, m);   // Fenwick tree of prefix minima of indices
    const auto add = [&](std::size_t t) {
        for (std::size_t i = rank[t] + 1; i <= m; i += i & (~i + 1)) smallest[i] = std::min(smallest[i], t);
    };
    const auto first_listed_of_prefix = [&](std::size_t count) {
        std::size_t best = m;
        for (std::size_t i = count; i > 0; i -= i & (~i + 1)) best = std::min(best, smallest[i]);
        return best;
    };
    // Ascending last frames, equal ones with the smallest index last (for "the last one before b").
    std::vector<std::size_t> ascending_last(by_last.rbegin(), by_last.rend());
    std::stable_sort(ascending_last.begin(), ascending_last.end(), [&](std::size_t a, std::size_t b) {
        return std::make_pair(intervals[a].last, b) < std::make_pair(intervals[b].last, a);
    });
    std::vector<std::size_t> nearest;
    std::size_t added = 0;
    for (const long b : boundaries) {
        for (; added < m && intervals[by_first[added]].first <= b; ++added) add(by_first[added]);
        // Intervals ending at or after b: a prefix of by_last.
        const auto ending_after = static_cast<std::size_t>(
            std::partition_point(by_last.begin(), by_last.end(), [&](std::size_t t) { return intervals[t].last >= b; }) -
            by_last.begin());
        if (const std::size_t holding = first_listed_of_prefix(ending_after); holding < m) {
            nearest.push_back(holding);
            continue;
        }
        std::size_t best = m;
        long best_distance = 0;
        const auto consider = [&](std::size_t t) {
            const long d = distance(intervals[t], b);
            if (best == m || d < best_distance || (d == best_distance && t < best)) {
                best = t;
                best_distance = d;
            }
        };
        const auto before = std::partition_point(ascending_last.begin(), ascending_last.end(),
                                                 [&](std::size_t t) { return intervals[t].last < b; });
        if (before != ascending_last.begin()) consider(*(before - 1));
        const auto after = std::partition_point(by_first.begin(), by_first.end(),
                                                [&](std::size_t t) { return intervals[t].first <= b; });
        if (after != by_first.end()) consider(*after);
        nearest.push_back(best);
    }
    return nearest;
}

long distance_to_nearest_boundary(const Interval& interval, const std::vector<long>& boundaries) {
    const auto at_or_after = std::lower_bound(boundaries.begin(), boundaries.end(), interval.first);
    long best = std::numeric_limits<long>::max();
    if (at_or_after != boundaries.end()) best = distance(interval, *at_or_after);
    if (at_or_after != boundaries.begin()) best = std::min(best, distance(interval, *(at_or_after - 1)));
    return best;
}

// The paper's a and e (summed frame distances, divided by N).
void paper_terms(const std::vector<long>& boundaries, const std::vector<Interval>& intervals, long frames,
                 TrialMetrics& metrics) {
    double false_alarm = 0;   // sums of distances up to LONG_MAX each
    double missed = 0;
    if (intervals.empty()) {
        for (const long boundary : boundaries) false_alarm += static_cast<double>(std::min(boundary, frames - boundary));
    } else if (boundaries.empty()) {
        for (const Interval& interval : intervals) missed += static_cast<double>(distance_to_nearer_end(interval, frames));
    } else {
        std::vector<bool> found(intervals.size(), false);
        const std::vector<std::size_t> nearest = nearest_intervals(intervals, boundaries);
        for (std::size_t i = 0; i < boundaries.size(); ++i) {
            false_alarm += static_cast<double>(distance(intervals[nearest[i]], boundaries[i]));
            found[nearest[i]] = true;
        }
        for (std::size_t t = 0; t < intervals.size(); ++t)
            if (!found[t]) missed += static_cast<double>(distance_to_nearest_boundary(intervals[t], boundaries));
    }
    metrics.false_alarm = false_alarm / static_cast<double>(frames);
    metrics.missed = missed / static_cast<double>(frames);
    metrics.accuracy = 1.0 - metrics.false_alarm - metrics.missed;
}

double share(long part, std::size_t whole, std::size_t other) {
    if (whole == 0) return other == 0 ? 1.0 : 0.0;
    return static_cast<double>(part) / static_cast<double>(whole);
}

// Groups larger than this (boundaries or truth cuts that all compete for each other, e.g. under a
// tolerance of minutes) are matched greedily; smaller ones exactly.
constexpr std::size_t kExactGroup = 64;
// Offsets are capped at this when comparing matchings, so that the costs cannot overflow.
constexpr long kOffsetCap = long{1} << 40;

// One truth cut's widened interval and the boundaries inside it: [begin, end) of the sorted list.
struct Window {
    std::size_t cut = 0;
    std::size_t begin = 0, end = 0;
};

// A maximum matching of `windows` (sorted by begin) to the boundaries they hold, by earliest
// deadline: each boundary, in order, goes to the open window that closes first. O(n log n).
void greedy_matching(const std::vector<Window>& windows, std::size_t first_boundary, std::size_t end_boundary,
                     std::vector<std::ptrdiff_t>& cut_of_boundary) {
    using Open = std::pair<std::size_t, std::size_t>;   // end, window
    std::priority_queue<Open, std::vector<Open>, std::greater<Open>> open;
    std::size_t next = 0;
    for (std::size_t b = first_boundary; b < end_boundary; ++b) {
        for (; next < windows.size() && windows[next].begin <= b; ++next) open.push({windows[next].end, next});
        while (!open.empty() && open.top().first <= b) open.pop();
        if (open.empty()) continue;
        cut_of_boundary[b] = static_cast<std::ptrdiff_t>(windows[open.top().second].cut);
        open.pop();
    }
}

// The exact matching of one small group: maximum, and among maximum matchings the one with the
// smallest total offset -- a min-cost assignment in which every inadmissible pair costs more than
// any sum of admissible offsets can.
void exact_matching(const std::vector<Window>& windows, std::size_t first_boundary, std::size_t end_boundary,
                    const std::vector<long>& boundaries, const std::vector<TruthCut>& cuts,
                    std::vector<std::ptrdiff_t>& cut_of_boundary) {
    const auto rows = static_cast<Eigen::Index>(end_boundary - first_boundary);
    const auto cols = static_cast<Eigen::Index>(windows.size());
    const long inadmissible = kOffsetCap * static_cast<long>(std::min(rows, cols)) + 1;
    CountMatrix cost(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
        for (Eigen::Index j = 0; j < cols; ++j) {
            const Window& w = windows[static_cast<std::size_t>(j)];
            const std::size_t b = first_boundary + static_cast<std::size_t>(i);
            cost(i, j) = b >= w.begin && b < w.end
                             ? std::min(kOffsetCap, std::abs(boundaries[b] - cuts[w.cut].most_likely))
                             : inadmissible;
        }
    const auto assignment = min_cost_assignment(cost);
    for (Eigen::Index i = 0; i < rows; ++i) {
        const Eigen::Index j = assignment[static_cast<std::size_t>(i)];
        if (j >= 0 && cost(i, j) != inadmissible)
            cut_of_boundary[first_boundary + static_cast<std::size_t>(i)] =
                static_cast<std::ptrdiff_t>(windows[static_cast<std::size_t>(j)].cut);
    }
}

// One-to-one hits within `tolerance` frames. Each truth cut's widened interval holds a run of the
// sorted boundaries; runs that overlap form groups that compete for nothing outside them, each
// matched on its own: O(n log n) for the grouping, and small groups exactly.
CutScores cut_scores(const std::vector<long>& boundaries, const std::vector<TruthCut>& cuts, long tolerance,
                     double fps) {
    std::vector<Window> windows;
    for (std::size_t t = 0; t < cuts.size(); ++t) {
        const long low = saturating_add(cuts[t].first(), -tolerance);
        const long high = saturating_add(cuts[t].last(), tolerance);
        const auto begin = static_cast<std::size_t>(std::lower_bound(boundaries.begin(), boundaries.end(), low) - boundaries.begin());
        const auto end = static_cast<std::size_t>(std::upper_bound(boundaries.begin(), boundaries.end(), high) - boundaries.begin());
        if (begin < end) windows.push_back({t, begin, end});
    }
    std::sort(windows.begin(), windows.end(), [](const Window& a, const Window& b) {
        return std::tie(a.begin, a.end, a.cut) < std::tie(b.begin, b.end, b.cut);
    });
    std::vector<std::ptrdiff_t> cut_of_boundary(boundaries.size(), -1);
    for (std::size_t g = 0; g < windows.size();) {
        std::size_t group_end = g + 1;
        std::size_t reach = windows[g].end;
        while (group_end < windows.size() && windows[group_end].begin < reach) reach = std::max(reach, windows[group_end++].end);
        const std::vector<Window> group(windows.begin() + static_cast<std::ptrdiff_t>(g),
                                        windows.begin() + static_cast<std::ptrdiff_t>(group_end));
        const std::size_t first_boundary = windows[g].begin;
        if (group.size() <= kExactGroup && reach - first_boundary <= kExactGroup)
            exact_matching(group, first_boundary, reach, boundaries, cuts, cut_of_boundary);
        else
            greedy_matching(group, first_boundary, reach, cut_of_boundary);
        g = group_end;
    }

    CutScores scores;
    scores.tolerance_frames = static_cast<double>(tolerance);
    double offset_sum = 0;
    for (std::size_t b = 0; b < boundaries.size(); ++b) {
        if (cut_of_boundary[b] < 0) continue;
        ++scores.hits;
        offset_sum += static_cast<double>(std::abs(boundaries[b] - cuts[static_cast<std::size_t>(cut_of_boundary[b])].most_likely));
    }
    scores.precision = share(scores.hits, boundaries.size(), cuts.size());
    scores.recall = share(scores.hits, cuts.size(), boundaries.size());
    const double sum = scores.precision + scores.recall;
    scores.f1 = sum > 0 ? 2.0 * scores.precision * scores.recall / sum : 0.0;
    scores.mean_offset_frames = scores.hits > 0 ? offset_sum / static_cast<double>(scores.hits) : not_available;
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
    // Cut-only truth gives no frame count to compare, but its cuts must lie within the recording:
    // wholly past its end they are another (longer) take's, and would be scored as misses at the end.
    for (std::size_t c = 0; c < truth.cuts.size(); ++c)
        if (truth.cuts[c].first() > frames)
            throw Error("truth cut " + std::to_string(c + 1) + " (frames " + std::to_string(truth.cuts[c].first()) + " to " +
                        std::to_string(truth.cuts[c].last()) + ") lies past the recording's " + std::to_string(frames) +
                        " frames: is it the truth of another take?");
    return frames;
}

// ---------------------------------------------------------------------------------------------
// Means

// The mean row of `rows`, field by field (Metrics: TrialMetrics or CutScores): counts are summed,
// metrics are the plain mean over the rows that know them (NaN when none does).
template <class Metrics>
Metrics mean_of_rows(const std::vector<const Metrics*>& rows) {
    Metrics mean;
    Metrics::fields([&](auto member, const MetricField&) {
        auto& out = mean.*member;
        using Value = std::decay_t<decltype(out)>;
        if constexpr (std::is_same_v<Value, CutScores>) {
            std::vector<const CutScores*> scores;
            for (const Metrics* row : rows) scores.push_back(&(row->*member));
            out = mean_of_rows(scores);
        } else if constexpr (std::is_integral_v<Value>) {
            for (const Metrics* row : rows) out += row->*member;
        } else {
            double sum = 0;
            long counted = 0;
            for (const Metrics* row : rows) {
                if (std::isnan(row->*member)) continue;
                sum += row->*member;
                ++counted;
            }
            out = counted > 0 ? sum / static_cast<double>(counted) : not_available;
        }
    });
    return mean;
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
        // Capped so that it stays a long (the widened intervals saturate).
        const long tolerance = std::lround(std::min(options.tolerance_s * prediction.fps, 0x1p62));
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
    std::vector<const TrialMetrics*> rows;
    for (const TrialEvaluation& trial : trials) rows.push_back(&trial.metrics);
    return mean_of_rows(rows);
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
    // Behaviour ids name alike motion across the recording; k-means clusters only where there are none,
    // and without either each segment is its own (its first frame names it).
    const bool grouped = std::all_of(predicted.begin(), predicted.end(), [](const Segment& s) { return s.behaviour >= 0; });
    const bool clustered = std::all_of(predicted.begin(), predicted.end(), [](const Segment& s) { return s.cluster >= 0; });
    const auto [predicted_labels, predicted_count] = paint(predicted, [grouped, clustered](const Segment& s) {
        return grouped ? static_cast<long>(s.behaviour) : clustered ? static_cast<long>(s.cluster) : s.start_frame;
    });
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
