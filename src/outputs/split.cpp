// SPDX-License-Identifier: MIT
#include "mocapseg/outputs/split.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/eval/truth.hpp"
#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/io/motion_format.hpp"
#include "mocapseg/base/atomic_file.hpp"
#include "detail/paths.hpp"
#include "detail/text_scan.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string_view>

namespace mocapseg {
namespace {

namespace fs = std::filesystem;

MotionFormat format_of(const std::string& input) {
    const std::optional<MotionFormat> format = motion_format(input);
    if (format == MotionFormat::scene)
        throw Error(input, "cannot split a scene file (FBX, glTF, Collada): convert it to BVH first (mocapseg-cli convert --to bvh)");
    if (format) return *format;
    throw Error(input, "cannot split: expected a .amc or .bvh file, found extension " +
                           text::in_quotes(detail::lowercase_extension(input)));
}

// A line with its first token replaced by `number`; whatever surrounds the token is kept.
std::string with_number(std::string_view line, long number) {
    std::size_t first = 0;
    while (first < line.size() && text::is_space(line[first])) ++first;
    std::size_t last = first;
    while (last < line.size() && !text::is_space(line[last]) && line[last] != '\n') ++last;
    return std::string(line.substr(0, first)) + std::to_string(number) + std::string(line.substr(last));
}

// The input's bytes, read a second time beside its reader, which says where each frame starts:
// copies are byte for byte (CRLF stays CRLF, a missing final newline stays missing).
class Bytes {
public:
    explicit Bytes(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "rb"), &std::fclose) {
        if (!file_) throw Error(path, std::string("cannot split: cannot open it again: ") + std::strerror(errno));
    }

    /// The bytes from where the last call stopped up to offset `to`, handed to `sink` in chunks.
    template <class Sink>
    void copy_to(std::uintmax_t to, const Sink& sink) {
        if (!copy_until(to, sink)) throw Error(path_, "cannot split: the file ended early when read again; run again");
    }

    /// The bytes up to offset `to`, whole (a header).
    std::string read_to(std::uintmax_t to) {
        std::string text;
        copy_to(to, [&text](std::string_view part) { text += part; });
        return text;
    }

    /// The rest of the current line, its '\n' included.
    std::string line() {
        std::string text;
        for (int c; (c = std::fgetc(file_.get())) != EOF;) {
            text += static_cast<char>(c);
            ++at_;
            if (c == '\n') break;
        }
        return text;
    }

    /// Bytes to the end of the file, handed to `sink`.
    template <class Sink>
    void copy_rest(const Sink& sink) {
        copy_until(std::numeric_limits<std::uintmax_t>::max(), sink);
    }

private:
    // Copies up to offset `to` or the end of the file, whichever comes first; false at an early end.
    template <class Sink>
    bool copy_until(std::uintmax_t to, const Sink& sink) {
        char chunk[1 << 16];
        while (at_ < to) {
            const std::size_t want = static_cast<std::size_t>(std::min<std::uintmax_t>(sizeof chunk, to - at_));
            const std::size_t got = std::fread(chunk, 1, want, file_.get());
            if (got == 0) return false;
            sink(std::string_view(chunk, got));
            at_ += got;
        }
        return true;
    }

    const std::string& path_;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
    std::uintmax_t at_ = 0;
};

void check_segments(const std::string& input, const std::vector<Segment>& segments) {
    if (segments.empty()) throw Error(input, "cannot split: there are no segments");
    long expected = 1;
    for (std::size_t i = 0; i < segments.size(); ++i) {
        const Segment& s = segments[i];
        if (s.start_frame != expected || s.end_frame < s.start_frame)
            throw Error(input, "cannot split: segment " + std::to_string(i + 1) + " covers frames " +
                                   std::to_string(s.start_frame) + "-" + std::to_string(s.end_frame) +
                                   ", expected segments contiguous from frame 1 (this one starting at " +
                                   std::to_string(expected) + ")");
        expected = s.end_frame + 1;
    }
}

// The pieces being written, one per segment, in order. Finished pieces stay temporary files
// until commit(), so that a failure anywhere leaves none of them behind.
class Pieces {
public:
    Pieces(const std::string& input, const std::vector<Segment>& segments, const std::vector<std::string>& paths)
        : input_(input), segments_(segments), paths_(paths) {}

    // Starts frame `ordinal` (1-based) and returns its number within its piece. At the first frame
    // of a segment it opens that segment's piece and writes `header(frames of the segment)` to it.
    template <class Header>
    long start_frame(long ordinal, const Header& header) {
        if (ordinal > segments_.back().end_frame)
            throw Error(input_, "cannot split: the file has more frames than the segments cover (" +
                                    std::to_string(segments_.back().end_frame) + ")");
        if (!current_ || ordinal > segments_[index_].end_frame) {
            if (current_) {
                current_->close();
                finished_.push_back(std::move(*current_));
                ++index_;
            }
            current_.emplace(paths_[index_]);
            const Segment& s = segments_[index_];
            current_->write(header(s.end_frame - s.start_frame + 1));
        }
        return ordinal - segments_[index_].start_frame + 1;
    }

    void write(std::string_view text) { current_->write(text); }

    // Closes the last piece once the input is read to the end (`frames` frames).
    void finish(long frames) {
        if (frames != segments_.back().end_frame)
            throw Error(input_, "cannot split: the file has " + std::to_string(frames) + " frames, the segments cover " +
                                    std::to_string(segments_.back().end_frame));
        current_->close();
        finished_.push_back(std::move(*current_));
        current_.reset();
    }

    std::vector<AtomicFile> take() { return std::move(finished_); }

private:
    const std::string& input_;
    const std::vector<Segment>& segments_;
    const std::vector<std::string>& paths_;
    std::size_t index_ = 0;
    std::optional<AtomicFile> current_;
    std::vector<AtomicFile> finished_;
};

// AMC: the header is every byte before the first frame; a frame runs from its number line to the
// next frame's, renumbered within its piece. The reader says where frames start (and checks them).
void split_amc(const std::string& input, const std::string& skeleton_path, Pieces& pieces) {
    const Skeleton skeleton = read_asf(skeleton_path);
    AmcReader reader(input, skeleton);
    reader.convert_only({});   // only where the frames lie is wanted; every line is checked all the same
    Bytes bytes(input);
    std::string header;
    AmcFrame frame;
    long frames = 0;
    const auto amc_header = [&header](long) -> const std::string& { return header; };
    const auto write = [&pieces](std::string_view part) { pieces.write(part); };
    while (reader.next(frame)) {
        if (frames == 0)
            header = bytes.read_to(reader.frame_offset());
        else
            bytes.copy_to(reader.frame_offset(), write);
        const long number = pieces.start_frame(++frames, amc_header);
        pieces.write(with_number(bytes.line(), number));
    }
    bytes.copy_rest(write);
    pieces.finish(frames);
}

// BVH: the header is every byte before the first motion line, its `Frames:` count rewritten per
// piece; a frame is its motion line and the blank lines after it.
void split_bvh(const std::string& input, Pieces& pieces) {
    BvhReader reader(input);
    Bytes bytes(input);
    const auto [count_at, count_length] = reader.frame_count_span();
    std::string before_count, after_count;
    std::vector<double> values;
    long frames = 0;
    const auto bvh_header = [&](long count) { return before_count + std::to_string(count) + after_count; };
    const auto write = [&pieces](std::string_view part) { pieces.write(part); };
    while (reader.next(values)) {
        if (frames == 0) {
            before_count = bytes.read_to(count_at);
            bytes.read_to(count_at + count_length);   // the count itself: each piece writes its own
            after_count = bytes.read_to(reader.frame_offset());
        } else {
            bytes.copy_to(reader.frame_offset(), write);
        }
        pieces.start_frame(++frames, bvh_header);
    }
    bytes.copy_rest(write);
    pieces.finish(frames);
}

// The whole of a small file (a skeleton), byte for byte.
std::string read_file(const std::string& path, const char* what) {
    std::ifstream in(path, std::ios::binary);
    std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw Error(path, std::string("cannot read the ") + what);
    if (!fs::is_regular_file(path)) throw Error(path, std::string("cannot read the ") + what + ": not a file");
    return content;
}

std::string zero_padded(long value, int digits) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%0*ld", digits, value);
    return buffer;
}

// Bytes of a behaviour name in a piece's file name, at most; less when the rest of the name leaves
// less of the 255 bytes file systems allow in one name.
constexpr std::size_t max_name_part = 64;
constexpr std::size_t max_file_name = 255;

// Whether the UTF-8 character `c` (2 to 4 bytes, valid) is a space or an invisible format character
// (no-break and other Unicode spaces, zero-width characters, direction marks and overrides, the
// byte-order mark): in a file name these only hide what the name says.
bool unicode_gap(std::string_view c) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(c[i]); };
    char32_t code = c.size() == 2 ? (byte(0) & 0x1Fu) : c.size() == 3 ? (byte(0) & 0x0Fu) : (byte(0) & 0x07u);
    for (std::size_t i = 1; i < c.size(); ++i) code = (code << 6) | (byte(i) & 0x3Fu);
    return code == 0xA0 || code == 0xAD || code == 0x1680 || code == 0x180E || (code >= 0x2000 && code <= 0x200F) ||
           (code >= 0x2028 && code <= 0x202F) || (code >= 0x205F && code <= 0x206F) || code == 0x3000 || code == 0xFEFF;
}

// `name` as one field of a file name (segment_file_name), at most `budget` bytes: ASCII letters and
// digits and whole non-ASCII UTF-8 characters other than spaces kept, each run of anything else one
// '-', none at either end.
std::string file_name_part(std::string_view name, std::size_t budget) {
    std::string part;
    bool gap = false;
    for (std::size_t i = 0; i < name.size();) {
        const char c = name[i];
        const std::size_t length = text::printable_length(name.substr(i));
        const bool ascii_alnum = (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
        const bool kept = (length > 1 && !unicode_gap(name.substr(i, length))) || (length == 1 && ascii_alnum);
        if (!kept) {
            gap = true;
            i += std::max<std::size_t>(length, 1);
            continue;
        }
        if (part.size() + (gap && !part.empty()) + length > budget) break;
        if (gap && !part.empty()) part += '-';
        gap = false;
        part.append(name.substr(i, length));
        i += length;
    }
    return part;
}

// Whether split copies the skeleton of an input of `format` beside its pieces.
bool copies_skeleton(MotionFormat format, const SplitOptions& options) {
    return format == MotionFormat::amc && !options.skeleton.empty() && options.copy_skeleton;
}

}  // namespace

std::string segment_file_name(const std::string& input, const Segmentation& segmentation, std::size_t index) {
    const Segment& segment = segmentation.segments.at(index);
    const int digits = std::max(2, static_cast<int>(std::to_string(segmentation.segments.size()).size()));
    const std::string before = trial_name(input) + "_seg" + zero_padded(static_cast<long>(index + 1), digits) + "_";
    const std::string after = "_" + zero_padded(segment.start_frame, 6) + "-" + zero_padded(segment.end_frame, 6) +
                              fs::path(input).extension().string();
    const std::size_t rest = before.size() + after.size();
    std::string name = file_name_part(segment_name(segmentation, segment),
                                      std::min(max_name_part, rest < max_file_name ? max_file_name - rest : 0));
    if (name.empty()) name = "B" + std::to_string(segment.behaviour);   // a given name of only punctuation
    if (rest + name.size() > max_file_name)
        throw Error(input, "cannot split: its pieces' names (" + text::in_quotes(before + name + after) + ") would be longer than " +
                               std::to_string(max_file_name) + " bytes; give the input a shorter name");
    return before + name + after;
}

void check_splittable(const std::string& input) {
    format_of(input);
    // The shortest piece name: two-digit segment number, a one-byte behaviour, six-digit frames.
    const std::size_t shortest = trial_name(input).size() + std::string("_seg01_B_000001-000001").size() +
                                 fs::path(input).extension().string().size();
    if (shortest > max_file_name)
        throw Error(input, "cannot split: its pieces' names (" + trial_name(input).substr(0, 20) +
                               "..._seg01_...) would be longer than " + std::to_string(max_file_name) +
                               " bytes; give the input a name of at most " +
                               std::to_string(max_file_name - (shortest - trial_name(input).size())) + " bytes");
}

std::vector<std::string> split_skeletons(const std::vector<std::string>& inputs, const std::vector<std::string>& skeletons,
                                         const std::string& directory) {
    std::vector<std::string> copies(inputs.size());
    std::map<std::string, std::size_t> first_for;   // skeleton copy path -> the first input copying there
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        if (skeletons[i].empty()) continue;
        const auto [first, added] = first_for.emplace(split_skeleton_path(inputs[i], directory), i);
        if (added) {
            copies[i] = skeletons[i];
            continue;
        }
        const std::string& other = skeletons[first->second];
        if (!same_file(other, skeletons[i]) && read_file(other, "skeleton") != read_file(skeletons[i], "skeleton"))
            throw Error(first->first, "would be the skeleton of " + inputs[first->second] + " (" + other + ") and of " +
                                          inputs[i] + " (" + skeletons[i] + "), which differ; split them into separate folders");
    }
    return copies;
}

std::vector<std::string> split_paths(const std::string& input, const Segmentation& segmentation,
                                     const std::string& directory) {
    std::vector<std::string> paths;
    for (std::size_t i = 0; i < segmentation.segments.size(); ++i)
        paths.push_back((fs::path(directory) / segment_file_name(input, segmentation, i)).string());
    return paths;
}

void require_absent(const std::vector<std::string>& paths) {
    for (const std::string& path : paths) {
        std::error_code ec;
        if (fs::exists(fs::symlink_status(path, ec)))
            throw Error(path, "already exists; not overwriting it (option 'force' replaces existing files)");
    }
}

std::string split_skeleton_path(const std::string& input, const std::string& directory) {
    const std::string trial = trial_name(input);
    return (fs::path(directory) / (trial.substr(0, trial.find('_')) + ".asf")).string();
}

std::vector<AtomicFile> stage_split(const std::string& input, const Segmentation& segmentation,
                                    const std::string& directory, const SplitOptions& options) {
    const std::vector<Segment>& segments = segmentation.segments;
    const MotionFormat format = format_of(input);
    const FileStamp before = stamp_of(input);
    if (!before.regular)
        throw Error(input, "cannot split: expected a regular file (it is read again for the pieces), found a pipe or device");
    const auto require_unchanged = [&](const FileStamp& now) {
        if (options.expected && !(now == *options.expected))
            throw Error(input, "cannot split: the file changed after it was segmented; run again");
    };
    require_unchanged(before);
    check_segments(input, segments);
    const std::string read_with =
        format != MotionFormat::amc ? "" : options.skeleton.empty() ? find_skeleton(input) : options.skeleton;
    const std::vector<std::string> paths = split_paths(input, segmentation, directory);
    if (!options.overwrite) require_absent(paths);
    const bool copy_skeleton = copies_skeleton(format, options);
    const std::string skeleton_copy = copy_skeleton ? split_skeleton_path(input, directory) : "";
    std::string skeleton;
    bool same_there = false;   // the same skeleton already there (the input's own folder) is left as it is
    if (copy_skeleton) {
        skeleton = read_file(options.skeleton, "skeleton");
        std::error_code ec;
        if (fs::exists(fs::symlink_status(skeleton_copy, ec)) && (!options.overwrite || fs::is_regular_file(skeleton_copy, ec))) {
            same_there = read_file(skeleton_copy, "skeleton") == skeleton;
            if (!same_there && !options.overwrite)
                throw Error(skeleton_copy, "already exists and is another skeleton; not overwriting it (option 'force' "
                                           "replaces existing files)");
        }
    }
    std::error_code ec;
    fs::create_directories(directory, ec);
    if (ec) throw Error(directory, "cannot create output directory: " + ec.message());
    Pieces pieces(input, segments, paths);
    if (format == MotionFormat::amc)
        split_amc(input, read_with, pieces);
    else
        split_bvh(input, pieces);
    require_unchanged(stamp_of(input));
    std::vector<AtomicFile> staged = pieces.take();
    if (copy_skeleton && !same_there) {   // committed with the pieces: a failed split leaves no skeleton either
        AtomicFile copy(skeleton_copy);
        copy.write(skeleton);
        copy.close();
        staged.push_back(std::move(copy));
    }
    return staged;
}

std::vector<std::string> split_motion_file(const std::string& input, const Segmentation& segmentation,
                                           const std::string& directory, const SplitOptions& options) {
    OutputSet outputs;
    for (AtomicFile& file : stage_split(input, segmentation, directory, options)) outputs.add(std::move(file));
    outputs.commit();
    std::vector<std::string> paths = split_paths(input, segmentation, directory);
    if (copies_skeleton(format_of(input), options))
        paths.push_back(split_skeleton_path(input, directory));
    return paths;
}

}  // namespace mocapseg
