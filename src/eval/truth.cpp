// SPDX-License-Identifier: MIT
#include "mocapseg/eval/truth.hpp"

#include "mocapseg/error.hpp"
#include "detail/paths.hpp"
#include "detail/text_scan.hpp"
#include "base/line_reader.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <new>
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

// ---------------------------------------------------------------------------------------------
// Reading

struct Line {
    long number = 0;  // 1-based
    std::string text; // without the line ending and trailing blanks
};

std::vector<Line> read_lines(std::istream& in, const std::string& name) {
    std::vector<Line> lines;
    base::LineReader reader(in, name);
    std::string_view text;
    while (reader.next(text)) {
        std::size_t end = text.size();
        while (end > 0 && text::is_space(text[end - 1])) --end;  // trailing blanks
        lines.push_back({reader.line_number(), std::string(text.substr(0, end))});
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

// Calls row(line, fields) for each non-blank row after the header of a table with `columns`.
template <class Row>
void for_each_row(const std::vector<Line>& lines, std::size_t header, const std::vector<std::string>& columns,
                  const std::string& file, Row&& row) {
    expect_header(lines[header], columns, file);
    for (std::size_t i = header + 1; i < lines.size(); ++i)
        if (!lines[i].text.empty()) row(lines[i], table_row(lines[i], columns.size(), file));
}

// Rows `trial cut_index earliest most_likely latest label_before_cut`.
TruthSet read_cut_table(const std::vector<Line>& lines, std::size_t header, const std::string& file) {
    static const std::vector<std::string> columns{"trial",       "cut_index", "earliest",
                                                  "most_likely", "latest",    "label_before_cut"};
    TruthSet truth;
    for_each_row(lines, header, columns, file, [&](const Line& line, const std::vector<std::string>& fields) {
        TrialTruth& trial = truth[fields[0]];
        trial.has_cuts = true;
        expect_index(fields[1], static_cast<long>(trial.cuts.size()) + 1, "cut_index", file, line.number);
        TruthCut cut;
        cut.earliest = parse_frame(fields[2], "earliest", file, line.number);
        cut.most_likely = parse_frame(fields[3], "most_likely", file, line.number);
        cut.latest = parse_frame(fields[4], "latest", file, line.number);
        cut.label_before = fields[5];
        trial.cuts.push_back(cut);
    });
    return truth;
}

// Rows `trial segment_index label start_frame end_frame`, contiguous from frame 1.
TruthSet read_segment_table(const std::vector<Line>& lines, std::size_t header, const std::string& file) {
    static const std::vector<std::string> columns{"trial", "segment_index", "label", "start_frame", "end_frame"};
    TruthSet truth;
    for_each_row(lines, header, columns, file, [&](const Line& line, const std::vector<std::string>& fields) {
        TrialTruth& trial = truth[fields[0]];
        expect_index(fields[1], static_cast<long>(trial.segments.size()) + 1, "segment_index", file, line.number);
        TruthSegment segment;
        segment.label = fields[2];
        segment.start_frame = parse_frame(fields[3], "start_frame", file, line.number);
        segment.end_frame = parse_frame(fields[4], "end_frame", file, line.number);
        // A segment may end at LONG_MAX; none can follow it (and frames + 1 would overflow).
        if (trial.frames == std::numeric_limits<long>::max())
            throw Error(file, line.number, "expected no segment after one that ends at frame " + std::to_string(trial.frames));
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
    });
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
        throw Error(file, header_line, "expected lines 'label earliest most_likely latest' after block " + text::shown(trial) +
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
            throw Error(file, header_line, "expected each trial once, found a second block " + text::shown(trial));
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

template <typename T>
void require_same(const T& a, const T& b, const std::string& what, const std::string& trial) {
    if (!(a == b)) throw Error("truth files disagree on the " + what + " of trial " + text::shown(trial));
}

}  // namespace

TruthSet read_truth(std::istream& in, const std::string& name) {
    const std::vector<Line> lines = read_lines(in, name);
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
    detail::require_not_directory(path, "ground-truth file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open the ground-truth file");
    try {
        return read_truth(in, path);
    } catch (const std::bad_alloc&) {   // a huge file: say which, rather than abort or print "std::bad_alloc"
        throw Error(path, "out of memory reading the ground-truth file");
    }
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

}  // namespace mocapseg
