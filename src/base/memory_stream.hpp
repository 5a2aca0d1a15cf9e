// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: bytes in memory read as a std::istream without copying them (std::istringstream
// would copy the whole buffer first), and the size of a stream, for readers that bound what they
// reserve by the input's size.
//
//   base::MemoryStream in(bytes);              // `bytes` must outlive `in`
//   base::LineReader lines(in, "s3://bucket/86_01.amc");
#include <cstdint>
#include <istream>
#include <optional>
#include <streambuf>
#include <string_view>

namespace mocapseg::base {

class MemoryStream : public std::istream {
public:
    explicit MemoryStream(std::string_view bytes) : std::istream(nullptr), buffer_(bytes) { rdbuf(&buffer_); }

private:
    // The get area is the caller's bytes; seeking works so that stream_bytes() sees the size.
    class Buffer : public std::streambuf {
    public:
        explicit Buffer(std::string_view bytes) {
            char* begin = const_cast<char*>(bytes.data());   // only ever read: there is no put area
            setg(begin, begin, begin + bytes.size());
        }

    protected:
        pos_type seekoff(off_type offset, std::ios_base::seekdir dir, std::ios_base::openmode) override {
            const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
            const off_type to = base + offset;
            if (to < 0 || to > egptr() - eback()) return pos_type(off_type(-1));
            setg(eback(), eback() + to, egptr());
            return pos_type(to);
        }
        pos_type seekpos(pos_type position, std::ios_base::openmode mode) override {
            return seekoff(off_type(position), std::ios_base::beg, mode);
        }
    };
    Buffer buffer_;
};

/// Bytes left in `in` from where it is, if it can seek (files, MemoryStream); nullopt for pipes and
/// other streams that cannot. Leaves the position where it was.
inline std::optional<std::uintmax_t> stream_bytes(std::istream& in) {
    std::streambuf* buffer = in.rdbuf();
    if (buffer == nullptr) return std::nullopt;
    const auto here = buffer->pubseekoff(0, std::ios_base::cur, std::ios_base::in);
    if (here == std::streampos(-1)) return std::nullopt;
    const auto end = buffer->pubseekoff(0, std::ios_base::end, std::ios_base::in);
    buffer->pubseekpos(here, std::ios_base::in);
    if (end == std::streampos(-1) || end < here) return std::nullopt;
    return static_cast<std::uintmax_t>(end - here);
}

}  // namespace mocapseg::base
