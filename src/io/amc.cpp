// SPDX-License-Identifier: MIT
#include "mocapseg/io/amc.hpp"

#include "mocapseg/error.hpp"
#include "base/line_reader.hpp"
#include "base/memory_stream.hpp"
#include "detail/line_scan.hpp"
#include "detail/text_scan.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string_view>
#include <utility>

namespace mocapseg {
namespace {

using text::is_digit;
using text::is_space;
using text::in_quotes;

// The fast scanner reads up to line_scan::padding bytes past a line's start, which the reader's
// whole_lines() guarantees.
static_assert(base::LineReader::padding >= line_scan::padding);

std::vector<int> dof_offsets(const Skeleton& skeleton) {
    std::vector<int> offsets{0};
    for (const Bone& bone : skeleton.bones) offsets.push_back(offsets.back() + static_cast<int>(bone.dofs.size()));
    return offsets;
}

std::size_t count_tokens(std::string_view rest) {
    std::size_t count = 0;
    while (!text::next_token(rest).empty()) ++count;
    return count;
}

}  // namespace

struct AmcReader::Impl {
    Impl(base::LineReader reader, std::optional<std::uintmax_t> input_bytes, const Skeleton& skeleton)
        : path(reader.name()), lines(std::move(reader)), bytes(input_bytes), offsets(dof_offsets(skeleton)),
          degrees(skeleton.degrees), seen_in_frame(skeleton.bones.size(), 0),
          in_first_frame(skeleton.bones.size(), false), converted(skeleton.bones.size(), 1) {
        for (const Bone& bone : skeleton.bones) names.push_back(bone.name);
        for (std::size_t b = 0; b < names.size(); ++b) by_name.emplace_back(names[b], static_cast<int>(b));
        std::sort(by_name.begin(), by_name.end());
        read_header();
    }

    [[noreturn]] void fail(const std::string& message) const { throw Error(path, lines.line_number(), message); }

    // Header lines (`#` comments, `:` keywords) up to the first frame number.
    void read_header() {
        std::string_view line;
        for (std::uintmax_t at = lines.offset(); lines.next(line); at = lines.offset()) {
            line = text::trim(line);
            if (line.empty() || line.front() == '#') continue;
            if (line.front() != ':') {
                take_frame_number(line, at);
                return;
            }
            const std::string_view keyword = text::next_token(line);
            if (text::equals_ignoring_case(keyword, ":DEGREES"))
                degrees = true;
            else if (text::equals_ignoring_case(keyword, ":RADIANS"))
                degrees = false;
            else if (!text::equals_ignoring_case(keyword, ":FULLY-SPECIFIED"))
                fail("expected a header keyword (:FULLY-SPECIFIED :DEGREES :RADIANS), found " + in_quotes(keyword));
        }
        if (lines.line_number() == 0) throw Error(path, 1, "file is empty; expected AMC frames");
        fail("end of file before the first frame; expected a frame number");
    }

    // `line`, which starts at byte `at` of the input, as the number of the next frame.
    void take_frame_number(std::string_view line, std::uintmax_t at) {
        const std::string_view token = text::next_token(line);
        const std::optional<long> number = text::to_long(token);
        if (!number || *number < 0) fail("expected a frame number, found " + in_quotes(token));
        const std::string_view extra = text::trim(line);
        if (!extra.empty()) fail("expected the frame number alone on its line, found " + in_quotes(extra));
        pending_number = *number;
        pending_offset = at;
        pending_line = lines.line_number();
        has_pending = true;
    }

    int find(std::string_view name) const {
        const auto it = std::lower_bound(by_name.begin(), by_name.end(), name,
                                         [](const auto& entry, std::string_view key) { return entry.first < key; });
        return it != by_name.end() && it->first == name ? it->second : -1;
    }

    // Which bone a line names; the fast path expects the first frame's bone order.
    int bone_of_line(std::string_view name, std::size_t position, bool first, long number) const {
        int bone = -1;
        if (!first && position < frame_order.size() && names[static_cast<std::size_t>(frame_order[position])] == name)
            bone = frame_order[position];
        if (bone < 0) {
            bone = find(name);
            if (bone < 0) fail("expected a bone of the skeleton, found unknown bone " + in_quotes(name));
            if (!first && !in_first_frame[static_cast<std::size_t>(bone)])
                fail("expected the bones of the first frame, found " + in_quotes(name) + ", which it lacks");
        }
        if (seen_in_frame[static_cast<std::size_t>(bone)] == frames_read)
            fail("expected each bone once per frame, found " + in_quotes(name) + " again in frame " +
                 std::to_string(number));
        return bone;
    }

    // Parses the values after a bone's name straight into `out`, which has room for the bone's dofs.
    void read_values(int bone, std::string_view rest, double* out) const {
        const auto b = static_cast<std::size_t>(bone);
        const int expected = offsets[b + 1] - offsets[b];
        const char* p = rest.data();
        const char* const end = p + rest.size();
        int count = 0;
        for (;;) {
            while (p < end && is_space(*p)) ++p;
            if (p == end) break;
            if (count == expected) break;
            const auto [stop, error] = text::parse_double(p, end, out[count]);
            if (error != std::errc() || (stop != end && !is_space(*stop)) || !std::isfinite(out[count])) {
                const char* token_end = p;
                while (token_end < end && !is_space(*token_end)) ++token_end;
                fail("expected a finite number for bone " + in_quotes(names[b]) + ", found " +
                     in_quotes(std::string_view(p, static_cast<std::size_t>(token_end - p))));
            }
            p = stop;
            ++count;
        }
        if (p != end || count != expected)
            fail("expected " + std::to_string(expected) + " values for bone " + in_quotes(names[b]) + ", found " +
                 std::to_string(count_tokens(rest)));
    }

    // The bone line at `p` if it is exactly what the general path would accept for `bone` at its
    // place in the frame: shorter than 64 bytes, the bone's name at its start, not yet seen in this
    // frame, then the bone's dof count of finite numbers, all separated by spaces. Its values go to
    // `values` and the start of the next line is returned; nullptr for any other line.
    const char* take_bone_line(const char* p, int bone, double* values) const {
        const auto b = static_cast<std::size_t>(bone);
        const line_scan::LineMasks masks = line_scan::classify(p);
        line_scan::LineTokens tokens;
        if (!line_scan::tokens_of(masks, tokens) || (tokens.starts & 1) == 0 || is_digit(*p) || *p == '#' ||
            seen_in_frame[b] == frames_read)
            return nullptr;
        const std::string& name = names[b];
        if (line_scan::lowest_bit(tokens.ends) != static_cast<int>(name.size()) ||
            std::memcmp(p, name.data(), name.size()) != 0)
            return nullptr;
        std::uint64_t starts = tokens.starts & (tokens.starts - 1);   // the values' tokens
        std::uint64_t ends = tokens.ends & (tokens.ends - 1);
        double* out = values + offsets[b];
        const bool convert = converted[b] != 0;
        for (int k = 0, expected = offsets[b + 1] - offsets[b]; k < expected; ++k) {
            if (starts == 0) return nullptr;
            const int start = line_scan::lowest_bit(starts);
            const int end = line_scan::lowest_bit(ends);
            starts &= starts - 1;
            ends &= ends - 1;
            line_scan::PlainDecimal shape;
            if (line_scan::plain_decimal(masks, start, end, shape)) {
                if (convert) out[k] = line_scan::plain_decimal_value(p, shape);
            } else {
                const auto [stop, error] = text::parse_double(p + start, p + end, out[k]);
                if (error != std::errc() || stop != p + end || !std::isfinite(out[k])) return nullptr;
            }
        }
        return starts == 0 ? p + tokens.length + 1 : nullptr;
    }

    // The common case after the first frame: its bone lines again, in the same order. They are taken
    // straight from the buffer, up to the first line of any other kind (a frame number, a comment, an
    // error), which is left to the general path. Returns how many bone lines were taken.
    std::size_t take_expected_bone_lines(double* values) {
        std::size_t taken = 0;
        for (;;) {
            const std::string_view block = lines.whole_lines();
            const char* p = block.data();
            const char* const end = p + block.size();
            const std::size_t taken_before = taken;
            while (p != end && taken < frame_order.size()) {
                const int bone = frame_order[taken];
                const char* next_line = take_bone_line(p, bone, values);
                if (!next_line) break;
                seen_in_frame[static_cast<std::size_t>(bone)] = frames_read;
                p = next_line;
                ++taken;
            }
            lines.consume(static_cast<std::size_t>(p - block.data()), static_cast<long>(taken - taken_before));
            if (p != end || block.empty() || taken == frame_order.size()) return taken;
        }
    }

    bool next(AmcFrame& frame) {
        if (!has_pending) return false;
        const long number = pending_number;
        const long frame_line = pending_line;
        // Frame numbers are >= 0, so unsigned arithmetic cannot overflow even after LONG_MAX.
        const unsigned long expected_number = static_cast<unsigned long>(previous_number) + 1;
        if (frames_read > 0 && static_cast<unsigned long>(number) != expected_number)
            throw Error(path, frame_line, "expected frame number " + std::to_string(expected_number) +
                                              ", found " + std::to_string(number));
        has_pending = false;
        frame_offset = pending_offset;
        const bool first = frames_read == 0;
        ++frames_read;  // also this frame's mark in seen_in_frame

        frame.number = number;
        frame.offsets = offsets;
        frame.values.assign(static_cast<std::size_t>(offsets.back()), 0.0);
        std::size_t bone_lines = first ? 0 : take_expected_bone_lines(frame.values.data());
        std::string_view line;
        for (std::uintmax_t at = lines.offset(); lines.next(line); at = lines.offset()) {
            std::size_t start = 0;
            while (start < line.size() && is_space(line[start])) ++start;
            if (start == line.size() || line[start] == '#') continue;
            line.remove_prefix(start);
            if (is_digit(line.front())) {
                take_frame_number(line, at);
                break;
            }
            std::size_t name_end = 0;
            while (name_end < line.size() && !is_space(line[name_end])) ++name_end;
            const int bone = bone_of_line(line.substr(0, name_end), bone_lines, first, number);
            read_values(bone, line.substr(name_end), frame.values.data() + offsets[static_cast<std::size_t>(bone)]);
            seen_in_frame[static_cast<std::size_t>(bone)] = frames_read;
            if (first) frame_order.push_back(bone);
            ++bone_lines;
        }

        if (first) {
            if (bone_lines == 0)
                throw Error(path, frame_line,
                            "expected bone lines in frame " + std::to_string(number) + ", found none");
            present = frame_order;
            std::sort(present.begin(), present.end());
            for (const int bone : present) in_first_frame[static_cast<std::size_t>(bone)] = true;
        } else if (bone_lines != frame_order.size()) {
            const auto missing = *std::find_if(frame_order.begin(), frame_order.end(), [&](int bone) {
                return seen_in_frame[static_cast<std::size_t>(bone)] != frames_read;
            });
            const std::string counts =
                std::to_string(bone_lines) + " of " + std::to_string(frame_order.size()) + " bones";
            const std::string name = in_quotes(names[static_cast<std::size_t>(missing)]);
            if (!has_pending)
                throw Error(path, frame_line, "expected a complete last frame " + std::to_string(number) +
                                                  ", found the file ending at line " +
                                                  std::to_string(lines.line_number()) + " after " + counts +
                                                  " (missing " + name + ")");
            throw Error(path, frame_line, "expected the bones of the first frame in frame " + std::to_string(number) +
                                              ", found " + counts + " (missing " + name + ")");
        }
        previous_number = number;
        return true;
    }

    std::string path;
    base::LineReader lines;
    std::optional<std::uintmax_t> bytes;   // the input's size, if known
    std::vector<std::string> names;                        // skeleton bone names, by index
    std::vector<std::pair<std::string_view, int>> by_name;  // views into `names`, sorted
    std::vector<int> offsets;                              // as AmcFrame::offsets
    bool degrees;                  // the ASF's angle unit unless the file says :DEGREES or :RADIANS
    std::vector<int> frame_order;  // bones in the order of the first frame's lines
    std::vector<int> present;      // the same bones in skeleton order
    std::vector<long> seen_in_frame;
    std::vector<bool> in_first_frame;
    std::vector<char> converted;   // bones whose values the fast path converts (all, unless convert_only)
    bool has_pending = false;      // a frame-number line was read and its frame not yet
    long pending_number = 0;
    long pending_line = 0;
    std::uintmax_t pending_offset = 0;
    std::uintmax_t frame_offset = 0;   // of the frame next() delivered last
    long frames_read = 0;
    long previous_number = 0;
};

AmcReader::AmcReader(const std::string& path, const Skeleton& skeleton) {
    base::LineReader lines(path, "AMC file");
    std::error_code no_size;   // e.g. a pipe
    const std::uintmax_t size = std::filesystem::file_size(path, no_size);
    impl_ = std::make_unique<Impl>(std::move(lines), no_size ? std::nullopt : std::optional(size), skeleton);
}
AmcReader::AmcReader(std::istream& in, const std::string& name, const Skeleton& skeleton)
    : impl_(std::make_unique<Impl>(base::LineReader(in, name), base::stream_bytes(in), skeleton)) {}
AmcReader::~AmcReader() = default;
AmcReader::AmcReader(AmcReader&&) noexcept = default;
AmcReader& AmcReader::operator=(AmcReader&&) noexcept = default;

bool AmcReader::next(AmcFrame& frame) { return impl_->next(frame); }
void AmcReader::convert_only(const std::vector<int>& bones) {
    Impl& m = *impl_;
    m.converted.assign(m.converted.size(), 0);
    for (const int bone : bones) {
        if (bone < 0 || static_cast<std::size_t>(bone) >= m.converted.size())
            throw Error(m.path, "convert_only: expected bone indices below " + std::to_string(m.converted.size()) +
                                    ", found " + std::to_string(bone));
        m.converted[static_cast<std::size_t>(bone)] = 1;
    }
}

bool AmcReader::degrees() const { return impl_->degrees; }
const std::vector<int>& AmcReader::bones_present() const { return impl_->present; }
const std::string& AmcReader::path() const { return impl_->path; }
std::uintmax_t AmcReader::bytes_read() const { return impl_->lines.bytes_read(); }
std::uintmax_t AmcReader::frame_offset() const { return impl_->frame_offset; }

std::size_t AmcReader::max_frames() const {
    const Impl& m = *impl_;
    if (!m.bytes || m.present.empty()) return 0;
    // A frame takes at least its number ("1\n") plus, per bone, the name, " v" per value and "\n".
    std::size_t min_frame_bytes = 2;
    for (const int bone : m.present) {
        const auto b = static_cast<std::size_t>(bone);
        min_frame_bytes += m.names[b].size() + 2 * static_cast<std::size_t>(m.offsets[b + 1] - m.offsets[b]) + 1;
    }
    return static_cast<std::size_t>(*m.bytes / min_frame_bytes) + 1;
}

AmcMotion read_amc(const std::string& path, const Skeleton& skeleton) {
    AmcReader reader(path, skeleton);
    AmcMotion motion;
    AmcFrame frame;
    std::vector<double> rows;  // frame after frame; Eigen's column-major layout needs the count first
    if (reader.next(frame)) {
        // Reserving the most the file can hold avoids regrowth; untouched reserved pages cost nothing.
        rows.reserve(reader.max_frames() * frame.values.size());
        do {
            motion.frame_numbers.push_back(frame.number);
            rows.insert(rows.end(), frame.values.begin(), frame.values.end());
        } while (reader.next(frame));
    }
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const auto frames = static_cast<Eigen::Index>(motion.frame_numbers.size());
    motion.values = Eigen::Map<const RowMajor>(rows.data(), frames, static_cast<Eigen::Index>(frame.offsets.back()));
    motion.offsets = frame.offsets;
    motion.bones_present = reader.bones_present();
    motion.degrees = reader.degrees();
    return motion;
}

}  // namespace mocapseg
