// SPDX-License-Identifier: MIT
#include "base/line_reader.hpp"

#include "mocapseg/error.hpp"
#include "detail/paths.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace mocapseg::base {
namespace {

// Large enough that a CMU trial takes a handful of reads.
constexpr std::size_t chunk_size = std::size_t{1} << 20;

std::string size_text(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

LineReader::LineReader(const std::string& path, const std::string& what, std::size_t max_line)
    : name_(path), what_(what), file_(std::fopen(path.c_str(), "rb"), &std::fclose), max_line_(max_line),
      capacity_(std::min(chunk_size, max_line)), buffer_(new char[capacity_ + 1 + padding]) {
    if (!file_) throw Error(path, "cannot open " + what + ": " + std::strerror(errno));
    detail::require_not_directory(path, what);
}

LineReader::LineReader(std::istream& in, const std::string& name, std::size_t max_line)
    : name_(name), what_("input"), stream_(&in), max_line_(max_line), capacity_(std::min(chunk_size, max_line)),
      buffer_(new char[capacity_ + 1 + padding]) {}

LineReader::~LineReader() = default;
LineReader::LineReader(LineReader&&) noexcept = default;
LineReader& LineReader::operator=(LineReader&&) noexcept = default;

bool LineReader::next(std::string_view& line) {
    if (!next_raw(line)) return false;
    if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
}

bool LineReader::next_raw(std::string_view& line) {
    const std::string_view block = whole_lines();
    if (block.empty()) return false;
    const auto length = static_cast<std::size_t>(static_cast<const char*>(std::memchr(block.data(), '\n', block.size())) -
                                                 block.data()) + 1;
    consume(length, 1);
    line = block.substr(0, length - (added_newline_ && begin_ == end_ ? 1 : 0));
    return true;
}

std::string_view LineReader::whole_lines() {
    while (begin_ == complete_) {
        if (at_end_) return {};
        refill();
    }
    return {buffer_.get() + begin_, complete_ - begin_};
}

void LineReader::consume(std::size_t length, long lines) {
    begin_ += length;
    line_ += lines;
}

std::size_t LineReader::read_some(char* into, std::size_t size) {
    if (stream_) {
        const std::streamsize got = stream_->rdbuf() ? stream_->rdbuf()->sgetn(into, static_cast<std::streamsize>(size)) : 0;
        return got > 0 ? static_cast<std::size_t>(got) : 0;
    }
    const std::size_t got = std::fread(into, 1, size, file_.get());
    if (got == 0 && std::ferror(file_.get()))
        throw Error(name_, line_ + 1, "cannot read " + what_ + ": " + std::strerror(errno));
    return got;
}

// Keeps the unfinished line, moved to the front, and appends the next chunk after it. Called only
// when no whole line is left, so the kept part holds no line ending.
void LineReader::refill() {
    std::memmove(buffer_.get(), buffer_.get() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
    complete_ = 0;
    if (end_ == capacity_) {
        if (capacity_ >= max_line_)
            throw Error(name_, line_ + 1, "expected lines shorter than " + size_text(max_line_) + ", found a longer one");
        capacity_ = std::min(2 * capacity_, max_line_);
        std::unique_ptr<char[]> larger(new char[capacity_ + 1 + padding]);
        std::memcpy(larger.get(), buffer_.get(), end_);
        buffer_ = std::move(larger);
    }
    std::size_t read = read_some(buffer_.get() + end_, std::min(chunk_size, capacity_ - end_));
    bytes_read_ += read;
    // A UTF-8 byte order mark (as Windows editors write) is not part of the first line.
    if (!started_ && read >= 3 && std::memcmp(buffer_.get(), "\xEF\xBB\xBF", 3) == 0) {
        std::memmove(buffer_.get(), buffer_.get() + 3, read - 3);
        read -= 3;
    }
    started_ = true;
    if (const void* nul = std::memchr(buffer_.get() + end_, '\0', read)) {
        const auto before = std::count(static_cast<const char*>(buffer_.get()), static_cast<const char*>(nul), '\n');
        throw Error(name_, line_ + 1 + static_cast<long>(before), "expected text, found a NUL byte (binary data?)");
    }
    if (read == 0) {
        at_end_ = true;
        if (end_ > 0) {
            buffer_[end_++] = '\n';   // the last line has no line ending
            added_newline_ = true;
        }
    }
    end_ += read;
    std::memset(buffer_.get() + end_, 0, 1 + padding);   // what scanners read past the last line is defined
    complete_ = end_;
    while (complete_ > 0 && buffer_[complete_ - 1] != '\n') --complete_;
}

}  // namespace mocapseg::base
