// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: the one line reader of every text format mocapseg reads (ASF, AMC, BVH, joint
// maps, truth files, and the lines split copies). Memory stays bounded whatever the input holds: a
// line longer than `max_line` bytes is an error, not an allocation, and a NUL byte (binary or
// corrupt data) is reported on its line instead of surfacing as a confusing parse error later. A
// leading UTF-8 byte order mark is skipped.
//
//   base::LineReader lines(path, "AMC file");
//   std::string_view line;
//   while (lines.next(line)) { ... lines.line_number() ... }
//
// A delivered line is a view into the reader's buffer, valid until the next call.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

namespace mocapseg::base {

/// The longest line of ASF, AMC, joint-map and truth files, in bytes.
constexpr std::size_t max_text_line = std::size_t{1} << 20;
/// BVH motion lines of many channels are long, so BVH allows more.
constexpr std::size_t max_bvh_line = std::size_t{64} << 20;

class LineReader {
public:
    /// Readable bytes after the end of whole_lines(), for scanners that read a word past a line.
    static constexpr std::size_t padding = 80;

    /// Opens `path`; `what` names it in errors ("cannot open AMC file: ...").
    LineReader(const std::string& path, const std::string& what, std::size_t max_line = max_text_line);
    /// Reads `in`; `name` is the source named in errors.
    LineReader(std::istream& in, const std::string& name, std::size_t max_line = max_text_line);
    ~LineReader();
    LineReader(LineReader&&) noexcept;
    LineReader& operator=(LineReader&&) noexcept;

    /// The next line without its line ending (LF or CRLF); false at the end of the input.
    bool next(std::string_view& line);
    /// The next line with its line ending exactly as in the input (the last line may have none).
    bool next_raw(std::string_view& line);

    /// The unread whole lines in the buffer, each with its line ending (the last line of the input
    /// gets a '\n' if it has none), followed by `padding` readable bytes; empty at the end.
    std::string_view whole_lines();
    /// Marks the first `length` bytes of whole_lines(), which are `lines` whole lines, as read.
    void consume(std::size_t length, long lines);

    /// 1-based number of the line last delivered (0 before the first).
    long line_number() const { return line_; }
    /// Bytes taken from the input so far (ahead of the lines delivered by at most a chunk).
    std::uintmax_t bytes_read() const { return bytes_read_; }
    /// Where the next line to be delivered starts in the input, in bytes from its first (a byte order
    /// mark counted): so that callers can say where in the file the things they read lie.
    std::uintmax_t offset() const {
        // bytes_read_ counts a skipped byte order mark and not the '\n' added to a last line.
        const std::uintmax_t at = bytes_read_ - end_ + begin_ + (added_newline_ ? 1 : 0);
        return at < bytes_read_ ? at : bytes_read_;
    }
    const std::string& name() const { return name_; }

private:
    void refill();
    std::size_t read_some(char* into, std::size_t size);

    std::string name_;
    std::string what_;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
    std::istream* stream_ = nullptr;
    std::size_t max_line_;
    std::size_t capacity_;      // bytes of line data the buffer holds (it has 1 + padding more)
    // Not value-initialised: a small file touches only the pages it fills, however large the buffer.
    std::unique_ptr<char[]> buffer_;
    std::size_t begin_ = 0;     // start of the unread part of buffer_
    std::size_t complete_ = 0;  // end of the last whole line in buffer_
    std::size_t end_ = 0;       // end of the valid data in buffer_
    bool started_ = false;      // the first chunk is read (and a byte order mark skipped)
    bool at_end_ = false;
    bool added_newline_ = false;  // the input's last line had no line ending; buffer_[end_ - 1] is ours
    long line_ = 0;
    std::uintmax_t bytes_read_ = 0;
};

}  // namespace mocapseg::base
