// SPDX-License-Identifier: MIT
#pragma once
// Reader for Biovision hierarchy files (BVH): HIERARCHY (joints, offsets, CHANNELS in any order)
// and MOTION (Frames, Frame Time), streaming like the AMC reader.
//
//   mocapseg::BvhReader reader("take.bvh");
//   const mocapseg::BvhHierarchy& h = reader.hierarchy();
//   std::vector<double> values;                 // h.channel_count values per frame
//   while (reader.next(values)) { ... }
//   double fps = 1.0 / reader.frame_time();
//
// Malformed input (bad nesting, unknown channel, a motion line whose value count differs from the
// channel count, non-finite numbers, fewer or more frames than `Frames:` declares) throws
// mocapseg::Error naming the file and line.
#include "mocapseg/io/skeleton.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mocapseg {

class BvhReader {
public:
    explicit BvhReader(const std::string& path);   // reads HIERARCHY and the MOTION header
    /// The same from `in` (which must outlive the reader); `name` (a URL, "<stdin>") is the source
    /// errors name.
    BvhReader(std::istream& in, const std::string& name);
    ~BvhReader();
    BvhReader(BvhReader&&) noexcept;
    BvhReader& operator=(BvhReader&&) noexcept;

    const BvhHierarchy& hierarchy() const;
    long frame_count() const;          // as declared by `Frames:`
    double frame_time() const;         // seconds, from `Frame Time:`
    const std::string& path() const;
    /// Bytes of the input read so far, for progress.
    std::uintmax_t bytes_read() const;
    /// Where the frame next() delivered last starts in the input: the byte offset of its motion line.
    /// A frame runs to the next frame's offset (the last, to the end of the input), blank lines after
    /// it included; the header is every byte before the first frame. For tools that copy frames as
    /// they are (split_motion_file).
    std::uintmax_t frame_offset() const;
    /// Where the header's `Frames:` count lies in the input: its byte offset and length.
    std::pair<std::uintmax_t, std::size_t> frame_count_span() const;

    /// Reads the next motion line into `values` (resized to channel_count); false after the last.
    bool next(std::vector<double>& values);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct BvhMotion {
    BvhHierarchy hierarchy;
    double frame_time = 1.0 / 120.0;
    Eigen::MatrixXd values;            // frames x channel_count
};

/// Frames per second of a `Frame Time:`: files write 1/120 s as 0.00833333, whose inverse 120.0000048
/// would put frame 511 at 4.249998 s; a frame time within 1e-6 s of 1/N for a whole N gives N.
double bvh_frame_rate(double frame_time);

/// Convenience: reads the whole file at `path`.
BvhMotion read_bvh(const std::string& path);

}  // namespace mocapseg
