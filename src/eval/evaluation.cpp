#include "mocapseg/eval/evaluation.hpp"

#include "mocapseg/error.hpp"
#include "detail/text_scan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <optional>
#include <string_view>

namespace mocapseg {

long TruthCut::first() const { return std::min({earliest, most_likely, latest}); }
long TruthCut::last() const { return std::max({earliest, most_likely, latest}); }

bool operator==(const TruthCut& a, const TruthCut& b) {
    return a.earliest == b.earliest && a.most_likely == b.most_likely && a.latest == b.latest &&
           a.label_before == b.label_before;
}

bool operator==(const TruthSegment& a, const TruthSegment& b) {
    return a.label == b.label && a.start_frame == b.start_frame && a.end_frame == b.end_frame;
}

namespace {

constexpr double not_available = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Reading

struct Line {
    long number = 0;  // 1-based
    std::string text; // without the line ending and trailing blanks
};

std::vector<Line> read_lines(std::istream& in) {
    std::vector<Line> lines;
    std::string text;
    long number = 0;
    while (std::getline(in, text)) {
        std::size_t end = text.size();
        while (end > 0 && text::is_space(text[end - 1])) --end;  // CR and trailing blanks
        text.resize(end);
        lines.push_back({++number, text});
    }
    return lines;
}

std::vector<std::string> split_tabs(const std::string& line) {
    std::vector<std::string> fields;
    std::string_view rest(line);
    while (true) {
        const std::size_t tab = rest.find('\t');
        fields.emplace_back(text::trim(rest.substr(0, tab)));
        if (tab == std::string_view::npos) return fields;
        rest.remove_prefix(tab + 1);
    }
}

std::vector<std::string> split_blanks(const std::string& line) {
    std::vector<std::string> tokens;
    std::string_view rest(line);
    for (std::string_view token = text::next_token(rest); !token.empty(); token = text::next_token(rest))
        tokens.emplace_back(token);
    return tokens;
}

long parse_frame(const std::string& token, const std::string& what, const std::string& file, long line) {
    const std::optional<long> value = text::to_long(token);
    if (!value || *value < 1)
        throw Error(file, line, "expected a frame number >= 1 for " + what + ", found " + text::in_quotes(token));
    return *value;
}

void expect_index(const std::string& token, long expected, const std::string& column, const std::string& file,
                  long line) {
    if (text::to_long(token) != expected)
        throw Error(file, line,
                    "expected " + column + " " + std::to_string(expected) + ", found " + text::in_quotes(token));
}

std::string joined(const std::vector<std::string>& words) {
    std::string text;
    for (const auto& word : words) text += (text.empty() ? "" : " ") + word;
    return text;
}

std::vector<std::string> table_row(const Line& line, std::size_t columns, const std::string& file) {
    std::vector<std::string> fields = split_tabs(line.text);
    if (fields.size() != columns)
        throw Error(file, line.number,
                    "expected " + std::to_string(columns) + " tab-separated columns, found " +
                        std::to_string(fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c)
        if (fields[c].empty())
            throw Error(file, line.number, "expected a value in column " + std::to_string(c + 1) + ", found none");
    return fields;
}

void expect_header(const Line& line, const std::vector<std::string>& columns, const std::string& file) {
    if (split_tabs(line.text) != columns)
        throw Error(file, line.number,
                    "expected the tab-separated header '" + joined(columns) + "', found " + text::in_quotes(line.text));
}

// Rows `trial cut_index earliest most_likely latest label_before_cut`.
TruthSet read_cut_table(const std::vector<Line>& lines, std::size_t header, const std::string& file) {
    static const std::vector<std::string> columns{"trial",       "cut_index", "earliest",
                                                  "most_likely", "latest",    "label_before_cut"};
    expect_header(lines[header], columns, file);
    TruthSet truth;
    for (std::size_t i = header + 1; i < lines.size(); ++i) {
        const Line& line = lines[i];
        if (line.text.empty()) continue;
        const auto fields = table_row(line, columns.size(), file);
        TrialTruth& trial = truth[fields[0]];
        trial.has_cuts = true;
        expect_index(fields[1], static_cast<long>(trial.cuts.size()) + 1, "cut_index", file, line.number);
        TruthCut cut;
        cut.earliest = parse_frame(fields[2], "earliest", file, line.number);
        cut.most_likely = parse_frame(fields[3], "most_likely", file, line.number);
        cut.latest = parse_frame(fields[4], "latest", file, line.number);
        cut.label_before = fields[5];
        trial.cuts.push_back(cut);
    }
    return truth;
}

// Rows `trial segment_index label start_frame end_frame`, contiguous from frame 1.
TruthSet read_segment_table(const std::vector<Line>& lines, std::size_t header, const std::string& file) {
    static const std::vector<std::string> columns{"trial", "segment_index", "label", "start_frame", "end_frame"};
    expect_header(lines[header], columns, file);
    TruthSet truth;
    for (std::size_t i = header + 1; i < lines.size(); ++i) {
        const Line& line = lines[i];
        if (line.text.empty()) continue;
        const auto fields = table_row(line, columns.size(), file);
        TrialTruth& trial = truth[fields[0]];
        expect_index(fields[1], static_cast<long>(trial.segments.size()) + 1, "segment_index", file, line.number);
        TruthSegment segment;
        segment.label = fields[2];
        segment.start_frame = parse_frame(fields[3], "start_frame", file, line.number);
        segment.end_frame = parse_frame(fields[4], "end_frame", file, line.number);
        if (segment.start_frame != trial.frames + 1)
            throw Error(file, line.number,
                        "expected start_frame " + std::to_string(trial.frames + 1) +
                            " (one after the previous segment), found " + std::to_string(segment.start_frame));
        if (segment.end_frame < segment.start_frame)
            throw Error(file, line.number,
                        "expected end_frame >= start_frame " + std::to_string(segment.start_frame) + ", found " +
                            std::to_string(segment.end_frame));
        trial.frames = segment.end_frame;
        trial.segments.push_back(segment);
    }
    return truth;
}

bool is_block_header(const std::vector<std::string>& tokens) {
    return tokens.size() == 2 && text::to_long(tokens[0]) && text::to_long(tokens[1]);
}

struct MocapLine {
    long number = 0;
    TruthCut cut;
};

// A block's lines: every one a cut except the last, which gives the frame count three times.
TrialTruth mocap_block(const std::string& trial, long header_line, const std::vector<MocapLine>& block,
                       const std::string& file) {
    if (block.empty())
        throw Error(file, header_line, "expected lines 'label earliest most_likely latest' after block " + trial +
                                           ", found none");
    const MocapLine& end = block.back();
    if (end.cut.earliest != end.cut.most_likely || end.cut.most_likely != end.cut.latest)
        throw Error(file, end.number,
                    "expected the frame count of " + trial + " three times on the block's last line, found " +
                        std::to_string(end.cut.earliest) + " " + std::to_string(end.cut.most_likely) + " " +
                        std::to_string(end.cut.latest));
    TrialTruth truth;
    truth.has_cuts = true;
    truth.frames = end.cut.most_likely;
    long previous_end = 0;
    for (const MocapLine& line : block) {
        const long segment_end = line.cut.most_likely;
        if (segment_end <= previous_end)
            throw Error(file, line.number,
                        "expected a most likely frame after " + std::to_string(previous_end) + ", found " +
                            std::to_string(segment_end));
        truth.segments.push_back({line.cut.label_before, previous_end + 1, segment_end});
        if (&line != &end) truth.cuts.push_back(line.cut);
        previous_end = segment_end;
    }
    return truth;
}

// ACA's mocap.txt: blocks headed `86 NN` of lines `label earliest most_likely latest`.
TruthSet read_mocap_blocks(const std::vector<Line>& lines, const std::string& file) {
    TruthSet truth;
    std::string trial;
    long header_line = 0;
    std::vector<MocapLine> block;
    const auto close_block = [&]() {
        if (trial.empty()) return;
        if (!truth.emplace(trial, mocap_block(trial, header_line, block, file)).second)
            throw Error(file, header_line, "expected each trial once, found a second block " + trial);
        block.clear();
    };
    for (const Line& line : lines) {
        const auto tokens = split_blanks(line.text);
        if (tokens.empty()) continue;
        if (is_block_header(tokens)) {
            close_block();
            trial = tokens[0] + "_" + tokens[1];
            header_line = line.number;
            continue;
        }
        if (trial.empty())
            throw Error(file, line.number, "expected a block header like '86 01', found " + text::in_quotes(line.text));
        if (tokens.size() != 4)
            throw Error(file, line.number,
                        "expected 'label earliest most_likely latest' (4 fields), found " +
                            std::to_string(tokens.size()) + " fields");
        MocapLine cut_line;
        cut_line.number = line.number;
        cut_line.cut.label_before = tokens[0];
        cut_line.cut.earliest = parse_frame(tokens[1], "earliest", file, line.number);
        cut_line.cut.most_likely = parse_frame(tokens[2], "most_likely", file, line.number);
        cut_line.cut.latest = parse_frame(tokens[3], "latest", file, line.number);
        block.push_back(cut_line);
    }
    close_block();
    return truth;
}

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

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

template <typename T>
void require_same(const T& a, const T& b, const std::string& what, const std::string& trial) {
    if (!(a == b)) throw Error("truth files disagree on the " + what + " of trial " + trial);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TruthSet read_truth(std::istream& in, const std::string& name) {
    const std::vector<Line> lines = read_lines(in);
    const auto first = std::find_if(lines.begin(), lines.end(), [](const Line& line) { return !line.text.empty(); });
    if (first == lines.end()) throw Error(name, "expected ground truth, found an empty file");
    const auto header = static_cast<std::size_t>(first - lines.begin());
    const std::string_view start = text::trim(first->text);
    if (starts_with(start, "trial\tcut_index")) return read_cut_table(lines, header, name);
    if (starts_with(start, "trial\tsegment_index")) return read_segment_table(lines, header, name);
    if (is_block_header(split_blanks(first->text))) return read_mocap_blocks(lines, name);
    throw Error(name, first->number,
                "expected a header 'trial<TAB>cut_index...' or 'trial<TAB>segment_index...' or a block header "
                "like '86 01', found " + text::in_quotes(start));
}

TruthSet read_truth(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open the ground-truth file");
    return read_truth(in, path);
}

TruthSet merge_truth(TruthSet a, const TruthSet& b) {
    for (const auto& [trial, more] : b) {
        TrialTruth& known = a[trial];
        if (more.has_cuts) {
            if (known.has_cuts) require_same(known.cuts, more.cuts, "cuts", trial);
            known.has_cuts = true;
            known.cuts = more.cuts;
        }
        if (more.frames > 0) {
            if (known.frames > 0) require_same(known.frames, more.frames, "frame count", trial);
            known.frames = more.frames;
        }
        if (!more.segments.empty()) {
            if (!known.segments.empty()) require_same(known.segments, more.segments, "segments", trial);
            known.segments = more.segments;
        }
    }
    return a;
}

std::string trial_name(const std::string& path) { return std::filesystem::path(path).stem().string(); }

Prediction to_prediction(const Result& result) {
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

// ---------------------------------------------------------------------------------------------
// Hungarian algorithm (shortest augmenting paths with row and column potentials) on the matrix
// padded to square with zeros. Indices are 1-based inside; column 0 is the virtual start of each
// augmenting path.

std::vector<Eigen::Index> min_cost_assignment(const CountMatrix& cost) {
    const Eigen::Index rows = cost.rows();
    const Eigen::Index cols = cost.cols();
    const Eigen::Index n = std::max(rows, cols);
    const auto padded = [&](Eigen::Index i, Eigen::Index j) {
        return i <= rows && j <= cols ? cost(i - 1, j - 1) : 0L;
    };
    const long infinity = std::numeric_limits<long>::max() / 4;
    const auto size = static_cast<std::size_t>(n + 1);
    std::vector<long> row_potential(size, 0), col_potential(size, 0);
    std::vector<Eigen::Index> row_of_col(size, 0), previous_col(size, 0);
    for (Eigen::Index i = 1; i <= n; ++i) {
        row_of_col[0] = i;
        Eigen::Index col = 0;
        std::vector<long> slack(size, infinity);
        std::vector<bool> visited(size, false);
        do {  // grow the tree of tight edges until it reaches a free column
            visited[static_cast<std::size_t>(col)] = true;
            const Eigen::Index row = row_of_col[static_cast<std::size_t>(col)];
            long delta = infinity;
            Eigen::Index next_col = 0;
            for (Eigen::Index j = 1; j <= n; ++j) {
                const auto js = static_cast<std::size_t>(j);
                if (visited[js]) continue;
                const long reduced = padded(row, j) - row_potential[static_cast<std::size_t>(row)] - col_potential[js];
                if (reduced < slack[js]) {
                    slack[js] = reduced;
                    previous_col[js] = col;
                }
                if (slack[js] < delta) {
                    delta = slack[js];
                    next_col = j;
                }
            }
            for (Eigen::Index j = 0; j <= n; ++j) {
                const auto js = static_cast<std::size_t>(j);
                if (visited[js]) {
                    row_potential[static_cast<std::size_t>(row_of_col[js])] += delta;
                    col_potential[js] -= delta;
                } else {
                    slack[js] -= delta;
                }
            }
            col = next_col;
        } while (row_of_col[static_cast<std::size_t>(col)] != 0);
        do {  // flip the augmenting path back to its start
            const Eigen::Index back = previous_col[static_cast<std::size_t>(col)];
            row_of_col[static_cast<std::size_t>(col)] = row_of_col[static_cast<std::size_t>(back)];
            col = back;
        } while (col != 0);
    }
    std::vector<Eigen::Index> assignment(static_cast<std::size_t>(rows), -1);
    for (Eigen::Index j = 1; j <= cols; ++j) {
        const Eigen::Index row = row_of_col[static_cast<std::size_t>(j)];
        if (row <= rows) assignment[static_cast<std::size_t>(row - 1)] = j - 1;
    }
    return assignment;
}

std::vector<Eigen::Index> max_weight_assignment(const CountMatrix& weight) {
    // Every assignment of a rectangular matrix pairs min(rows, cols) real cells, so subtracting
    // from the largest weight turns the maximum into a minimum without changing the optimum.
    const long largest = weight.size() > 0 ? weight.maxCoeff() : 0;
    return min_cost_assignment((CountMatrix::Constant(weight.rows(), weight.cols(), largest) - weight).eval());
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
    const auto [predicted_labels, predicted_count] = paint(predicted, [](const Segment& s) { return s.label; });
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
