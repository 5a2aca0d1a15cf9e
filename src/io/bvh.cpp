// SPDX-License-Identifier: MIT
#include "mocapseg/io/bvh.hpp"

#include "mocapseg/error.hpp"
#include "base/line_reader.hpp"
#include "detail/text_scan.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

namespace mocapseg {
namespace {

bool is_blank(std::string_view line) { return text::trim(line).empty(); }

// The token starting at `begin`, quoted for a message.
std::string token_at(const char* begin, const char* end) {
    return text::in_quotes(
        std::string_view(begin, static_cast<std::size_t>(std::find_if(begin, end, text::is_space) - begin)));
}

std::optional<BvhChannel> channel_from_name(std::string_view name) {
    static constexpr std::array<std::pair<std::string_view, BvhChannel>, 6> names{{
        {"Xposition", BvhChannel::Xposition},
        {"Yposition", BvhChannel::Yposition},
        {"Zposition", BvhChannel::Zposition},
        {"Xrotation", BvhChannel::Xrotation},
        {"Yrotation", BvhChannel::Yrotation},
        {"Zrotation", BvhChannel::Zrotation},
    }};
    for (const auto& [channel_name, channel] : names)
        if (channel_name == name) return channel;
    return std::nullopt;
}

// Whitespace-separated tokens of the header, across lines, for a parser that sometimes needs to know
// what is left on the current line (CHANNELS and OFFSET take the rest of their line).
class HeaderTokens {
public:
    explicit HeaderTokens(base::LineReader& lines) : lines_(lines) {}

    /// Next token, reading further lines as needed; false at the end of the file.
    bool next(std::string_view& token) {
        while (index_ == tokens_.size()) {
            std::string_view line;
            line_offset_ = lines_.offset();
            if (!lines_.next(line)) return false;
            // The reader's buffer moves on, so keep the line the tokens point into.
            line_.assign(line.data(), line.size());
            text::split_tokens(line_, tokens_);
            index_ = 0;
        }
        token = tokens_[index_++];
        return true;
    }

    /// Next token on the current line only; false if the line has no more.
    bool next_on_line(std::string_view& token) {
        if (index_ == tokens_.size()) return false;
        token = tokens_[index_++];
        return true;
    }

    /// The tokens left on the current line, consumed.
    std::vector<std::string_view> rest_of_line() {
        std::vector<std::string_view> rest(tokens_.begin() + static_cast<std::ptrdiff_t>(index_), tokens_.end());
        index_ = tokens_.size();
        return rest;
    }

    long line() const { return lines_.line_number(); }
    /// Where a token of the current line lies in the input, in bytes.
    std::uintmax_t offset_of(std::string_view token) const {
        return line_offset_ + static_cast<std::uintmax_t>(token.data() - line_.data());
    }

private:
    base::LineReader& lines_;
    std::uintmax_t line_offset_ = 0;
    std::string line_;
    std::vector<std::string_view> tokens_;
    std::size_t index_ = 0;
};

struct BvhHeader {
    BvhHierarchy hierarchy;
    long frame_count = 0;
    double frame_time = 0.0;
    long frames_line = 0;
    std::uintmax_t count_offset = 0;   // where the `Frames:` count lies in the input
    std::size_t count_length = 0;
};

// Parses HIERARCHY ... MOTION / Frames: / Frame Time:, leaving the line reader at the first motion line.
class HeaderParser {
public:
    HeaderParser(const std::string& path, base::LineReader& lines) : path_(path), tokens_(lines) {}

    BvhHeader parse() {
        expect_first_keyword();
        parse_hierarchy();
        parse_motion_header();
        return std::move(header_);
    }

private:
    // An open '{' ... '}' block: a joint, or an End Site (joint == -1).
    struct OpenBlock {
        int joint;
        long line;
    };

    [[noreturn]] void fail(const std::string& message) const { throw Error(path_, tokens_.line(), message); }

    std::string next_or_fail(const std::string& expected) {
        std::string_view token;
        if (!tokens_.next(token)) fail("expected " + expected + ", found the end of the file");
        return std::string(token);
    }

    void expect_first_keyword() {
        std::string_view token;
        if (!tokens_.next(token)) {
            if (tokens_.line() == 0) throw Error(path_, "empty file, expected a BVH file starting with HIERARCHY");
            fail("expected HIERARCHY, found only blank lines");
        }
        if (token != "HIERARCHY") fail("expected HIERARCHY at the start of a BVH file, found " + text::in_quotes(token));
    }

    void expect_open_brace(const std::string& after) {
        const std::string token = next_or_fail("'{' after " + after);
        if (token != "{") fail("expected '{' after " + after + ", found " + text::in_quotes(token));
    }

    void open_joint(const std::string& keyword, int parent) {
        std::string_view name;
        if (!tokens_.next_on_line(name)) fail("expected a joint name after " + keyword);
        BvhJoint joint;
        joint.name = std::string(name);
        joint.parent = parent;
        joint.first_channel = header_.hierarchy.channel_count;
        header_.hierarchy.joints.push_back(std::move(joint));
        expect_open_brace(keyword + " " + text::in_quotes(name));
        open_.push_back({static_cast<int>(header_.hierarchy.joints.size()) - 1, tokens_.line()});
    }

    void open_end_site() {
        std::string_view site;
        if (!tokens_.next_on_line(site) || site != "Site") fail("expected 'End Site'");
        expect_open_brace("End Site");
        open_.push_back({-1, tokens_.line()});
    }

    std::string open_block_name(const OpenBlock& block) const {
        const std::string name =
            block.joint < 0 ? "End Site" : "joint " + text::in_quotes(header_.hierarchy.joints[static_cast<std::size_t>(block.joint)].name);
        return name + " opened on line " + std::to_string(block.line);
    }

    void parse_offset(int joint) {
        const std::vector<std::string_view> numbers = tokens_.rest_of_line();
        if (numbers.size() != 3) fail("expected 3 numbers after OFFSET, found " + std::to_string(numbers.size()));
        Eigen::Vector3d offset;
        for (int i = 0; i < 3; ++i) {
            const std::optional<double> value = text::to_finite_double(numbers[static_cast<std::size_t>(i)]);
            if (!value)
                fail("expected a finite number in OFFSET, found " + text::in_quotes(numbers[static_cast<std::size_t>(i)]));
            offset[i] = *value;
        }
        if (joint >= 0) header_.hierarchy.joints[static_cast<std::size_t>(joint)].offset = offset;
    }

    void parse_channels(int joint_index) {
        if (joint_index < 0) fail("expected OFFSET or '}' in an End Site, found CHANNELS");
        BvhJoint& joint = header_.hierarchy.joints[static_cast<std::size_t>(joint_index)];
        if (!joint.channels.empty()) fail("joint " + text::in_quotes(joint.name) + " has a second CHANNELS line");
        std::string_view count_token;
        if (!tokens_.next_on_line(count_token)) fail("expected a channel count after CHANNELS");
        const std::optional<long> count = text::to_long(count_token);
        if (!count || *count < 0) fail("expected a channel count (0 or more) after CHANNELS, found " + text::in_quotes(count_token));
        const std::vector<std::string_view> names = tokens_.rest_of_line();
        if (static_cast<long>(names.size()) != *count)
            fail("CHANNELS declares " + std::to_string(*count) + " channels but lists " + std::to_string(names.size()) +
                 " names");
        for (const std::string_view name : names) {
            const std::optional<BvhChannel> channel = channel_from_name(name);
            if (!channel)
                fail("unknown channel " + text::in_quotes(name) +
                     ", expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation");
            if (std::find(joint.channels.begin(), joint.channels.end(), *channel) != joint.channels.end())
                fail("channel " + text::in_quotes(name) + " listed twice for joint " + text::in_quotes(joint.name));
            joint.channels.push_back(*channel);
        }
        // Values follow the order of the CHANNELS lines in the file.
        joint.first_channel = header_.hierarchy.channel_count;
        header_.hierarchy.channel_count += static_cast<int>(names.size());
    }

    void parse_hierarchy() {
        const std::string root = next_or_fail("ROOT after HIERARCHY");
        if (root != "ROOT") fail("expected ROOT after HIERARCHY, found " + text::in_quotes(root));
        open_joint("ROOT", -1);
        while (!open_.empty()) {
            const int joint = open_.back().joint;
            std::string_view token;
            if (!tokens_.next(token)) fail("unbalanced braces: the file ends inside " + open_block_name(open_.back()) + ", expected '}'");
            if (token == "}") {
                open_.pop_back();
            } else if (token == "OFFSET") {
                parse_offset(joint);
            } else if (token == "CHANNELS") {
                parse_channels(joint);
            } else if (token == "JOINT" && joint >= 0) {
                open_joint("JOINT", joint);
            } else if (token == "End" && joint >= 0) {
                open_end_site();
            } else if (token == "MOTION") {
                fail("unbalanced braces: MOTION inside " + open_block_name(open_.back()) + ", expected '}'");
            } else if (joint < 0) {
                fail("expected OFFSET or '}' in an End Site, found " + text::in_quotes(token));
            } else {
                fail("expected OFFSET, CHANNELS, JOINT, End Site or '}', found " + text::in_quotes(token));
            }
        }
        if (header_.hierarchy.channel_count == 0) fail("the hierarchy declares no CHANNELS");
    }

    void parse_motion_header() {
        const std::string motion = next_or_fail("MOTION after the hierarchy");
        if (motion == "}") fail("unbalanced braces: '}' without a matching '{'");
        if (motion != "MOTION") fail("expected MOTION after the hierarchy, found " + text::in_quotes(motion));

        const std::string frames = next_or_fail("'Frames: N' after MOTION");
        if (frames != "Frames:") fail("expected 'Frames: N' after MOTION, found " + text::in_quotes(frames));
        std::string_view count_token;
        if (!tokens_.next_on_line(count_token)) fail("expected a frame count after 'Frames:'");
        const std::optional<long> count = text::to_long(count_token);
        if (!count || *count <= 0) fail("expected a frame count > 0 after 'Frames:', found " + text::in_quotes(count_token));
        header_.frame_count = *count;
        header_.frames_line = tokens_.line();
        header_.count_offset = tokens_.offset_of(count_token);
        header_.count_length = count_token.size();
        expect_line_end("the frame count");

        const std::string frame = next_or_fail("'Frame Time: T' after 'Frames:'");
        std::string_view time;
        if (frame != "Frame" || !tokens_.next_on_line(time) || time != "Time:")
            fail("expected 'Frame Time: T' after 'Frames:', found " + text::in_quotes(frame));
        std::string_view seconds_token;
        if (!tokens_.next_on_line(seconds_token)) fail("expected seconds per frame after 'Frame Time:'");
        const std::optional<double> seconds = text::to_finite_double(seconds_token);
        if (!seconds || *seconds <= 0.0)
            fail("expected seconds per frame > 0 after 'Frame Time:', found " + text::in_quotes(seconds_token));
        header_.frame_time = *seconds;
        expect_line_end("the frame time");
    }

    void expect_line_end(const std::string& after) {
        const std::vector<std::string_view> rest = tokens_.rest_of_line();
        if (!rest.empty()) fail("expected the end of the line after " + after + ", found " + text::in_quotes(rest.front()));
    }

    const std::string& path_;
    HeaderTokens tokens_;
    BvhHeader header_;
    std::vector<OpenBlock> open_;
};

}  // namespace

struct BvhReader::Impl {
    explicit Impl(base::LineReader reader) : path(reader.name()), lines(std::move(reader)), header(HeaderParser(path, lines).parse()) {}

    std::string path;
    base::LineReader lines;
    BvhHeader header;
    long frames_read = 0;
    std::uintmax_t frame_offset = 0;   // of the motion line next() delivered last

    [[noreturn]] void fail(const std::string& message) const { throw Error(path, lines.line_number(), message); }

    void parse_motion_line(std::string_view line, double* values) const {
        const char* p = line.data();
        const char* const end = p + line.size();
        const long expected = header.hierarchy.channel_count;
        long count = 0;
        for (;;) {
            while (p != end && text::is_space(*p)) ++p;
            if (p == end) break;
            double value = 0.0;
            const auto [stop, error] = text::parse_double(p, end, value);
            if (error != std::errc() || (stop != end && !text::is_space(*stop)))
                fail("expected a number, found " + token_at(p, end) + " (value " + std::to_string(count + 1) +
                     " of the motion line)");
            if (!std::isfinite(value))
                fail("expected a finite number, found " + token_at(p, end) + " (value " + std::to_string(count + 1) +
                     " of the motion line)");
            // Extra values are counted, not stored, so the message can say how many there were.
            if (count < expected) values[count] = value;
            ++count;
            p = stop;
        }
        if (count != expected)
            fail("channel count mismatch: the motion line has " + std::to_string(count) + " values, expected " +
                 std::to_string(expected) + " (the number of CHANNELS in the hierarchy)");
    }

    bool next(std::vector<double>& values) {
        std::string_view line;
        if (frames_read == header.frame_count) {
            while (lines.next(line))
                if (!is_blank(line))
                    fail("more motion lines than the " + std::to_string(header.frame_count) + " declared by 'Frames:' on line " +
                         std::to_string(header.frames_line));
            return false;
        }
        do {
            frame_offset = lines.offset();
            if (!lines.next(line))
                fail("truncated: the file ends after " + std::to_string(frames_read) + " of the " +
                     std::to_string(header.frame_count) + " motion lines declared by 'Frames:' on line " +
                     std::to_string(header.frames_line));
        } while (is_blank(line));
        values.resize(static_cast<std::size_t>(header.hierarchy.channel_count));
        parse_motion_line(line, values.data());
        ++frames_read;
        return true;
    }
};

BvhReader::BvhReader(const std::string& path) : impl_(std::make_unique<Impl>(base::LineReader(path, "file", base::max_bvh_line))) {}
BvhReader::BvhReader(std::istream& in, const std::string& name)
    : impl_(std::make_unique<Impl>(base::LineReader(in, name, base::max_bvh_line))) {}
BvhReader::~BvhReader() = default;
BvhReader::BvhReader(BvhReader&&) noexcept = default;
BvhReader& BvhReader::operator=(BvhReader&&) noexcept = default;

const BvhHierarchy& BvhReader::hierarchy() const { return impl_->header.hierarchy; }
long BvhReader::frame_count() const { return impl_->header.frame_count; }
double BvhReader::frame_time() const { return impl_->header.frame_time; }
const std::string& BvhReader::path() const { return impl_->path; }
std::uintmax_t BvhReader::bytes_read() const { return impl_->lines.bytes_read(); }
std::uintmax_t BvhReader::frame_offset() const { return impl_->frame_offset; }
std::pair<std::uintmax_t, std::size_t> BvhReader::frame_count_span() const {
    return {impl_->header.count_offset, impl_->header.count_length};
}
bool BvhReader::next(std::vector<double>& values) { return impl_->next(values); }

BvhMotion read_bvh(const std::string& path) {
    BvhReader reader(path);
    BvhMotion motion;
    motion.hierarchy = reader.hierarchy();
    motion.frame_time = reader.frame_time();
    // `Frames:` is not trusted until the end, so reserve no more than the file could hold (a value and
    // a separator take at least 2 bytes).
    std::vector<double> all_values;
    const auto declared_values = static_cast<std::uintmax_t>(reader.frame_count()) *
                                 static_cast<std::uintmax_t>(motion.hierarchy.channel_count);
    std::error_code no_size;  // e.g. a pipe: then reserve nothing
    const std::uintmax_t file_size = std::filesystem::file_size(path, no_size);
    all_values.reserve(static_cast<std::size_t>(no_size ? 0 : std::min(declared_values, file_size / 2)));
    std::vector<double> frame;
    while (reader.next(frame)) all_values.insert(all_values.end(), frame.begin(), frame.end());
    const auto columns = static_cast<Eigen::Index>(motion.hierarchy.channel_count);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    motion.values = Eigen::Map<const RowMajor>(all_values.data(), static_cast<Eigen::Index>(all_values.size()) / columns, columns);
    return motion;
}

double bvh_frame_rate(double frame_time) {
    const double rate = 1.0 / frame_time;
    const double whole = std::round(rate);
    return whole >= 1.0 && std::abs(frame_time - 1.0 / whole) <= 1e-6 ? whole : rate;
}

}  // namespace mocapseg
