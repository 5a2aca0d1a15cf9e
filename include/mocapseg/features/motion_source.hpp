// SPDX-License-Identifier: MIT
#pragma once
// Motion files as a stream of feature rows: opens an AMC (with its ASF skeleton), a BVH file or a
// scene (FBX, glTF/GLB, Collada: mocapseg/io/scene.hpp), chosen by extension, and hands forward one
// feature row per frame; AMC and BVH without holding the motion, a scene once Assimp has sampled it.
//
//   mocapseg::MotionSource source("86_01.amc");        // finds 86.asf beside it
//   Eigen::VectorXd row(source.dimension());
//   while (source.next(row.data())) { ... }
//   double fps = source.fps();
//
// The same from bytes in memory or a std::istream (object storage, archives, a network), streamed as
// from a file, with the same bounds and one-line errors, naming the URL or name given:
//   mocapseg::InputOptions input;
//   input.skeleton = mocapseg::parse_asf(asf_text, "s3://lab/86/86.asf");   // or input.asf = a path
//   mocapseg::MotionSource source(amc_text, "s3://lab/86/86_01.amc", mocapseg::MotionFormat::amc, input);
#include "mocapseg/features/extractor.hpp"
#include "mocapseg/io/asf.hpp"   // find_skeleton, choose_skeleton
#include "mocapseg/io/motion_format.hpp"

#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mocapseg {

struct InputOptions {
    std::string asf;                                   // skeleton file for an AMC; empty: `skeleton`, else find_skeleton()
    std::optional<Skeleton> skeleton;                  // an AMC's skeleton already read (parse_asf); not with `asf`
    std::string joint_map;                             // BVH joint map file; empty: the built-in maps
    double fps = 0.0;                                  // 0: the file's rate (AMC: 120, BVH: 1 / Frame Time); else it
                                                       // overrides it, and a scene is sampled at this rate instead of its keys'
    std::string animation;                             // a scene's animation, NAME or INDEX; empty: the only one
    std::vector<std::string> joints = default_joints();   // distinct names
};

/// The rates option 'fps' may override a file's with (0 keeps the file's).
constexpr double min_fps_override = 1e-6;
constexpr double max_fps_override = 1e6;

/// Throws mocapseg::OptionError naming option 'fps' unless it is 0 or from 1e-6 to 1e6 (NaN is neither),
/// or option 'joints' if it is empty or names a joint twice (a repeat would weigh that joint twice).
void validate(const InputOptions& input);

/// Throws mocapseg::OptionError naming `input_name` if `input` sets what a motion file of `format` cannot
/// use: option 'asf' (a skeleton) for BVH, option 'joint_map' for AMC. Nothing for an unknown format.
void check_applies(const InputOptions& input, std::optional<MotionFormat> format, const std::string& input_name);

class MotionSource {
public:
    /// Throws mocapseg::OptionError as validate() and check_applies() do, mocapseg::Error for a file
    /// that cannot be read.
    explicit MotionSource(const std::string& path, const InputOptions& options = {});
    /// Reads `format` from `in`, which must outlive the source; `name` (a URL, "<stdin>") is what
    /// errors and path() name. An AMC's skeleton is options.skeleton or options.asf: nothing is
    /// searched beside a stream.
    MotionSource(std::istream& in, const std::string& name, MotionFormat format, const InputOptions& options = {});
    /// The same over bytes in memory, read in place (they must outlive the source).
    MotionSource(std::string_view bytes, const std::string& name, MotionFormat format, const InputOptions& options = {});
    ~MotionSource();
    MotionSource(MotionSource&&) noexcept;
    MotionSource& operator=(MotionSource&&) noexcept;

    double fps() const;
    int dimension() const;            // 4 x number of joints
    const std::string& path() const;   // the path, or the name of a stream
    /// At most how many frames next() will deliver, from the input's size (and for BVH its declared
    /// frame count): an upper bound to reserve memory by (0 for an AMC stream of unknown size).
    long max_frames() const;
    /// The input's size in bytes, if known (not for a pipe), and how much of it is read so far:
    /// together, how far along the reading is.
    std::optional<std::uintmax_t> input_bytes() const;
    std::uintmax_t bytes_read() const;
    /// Writes the next frame's features to `out` (dimension() values); false at the end.
    bool next(double* out);
    /// Seconds spent so far reading and parsing text, and turning values into features.
    double read_seconds() const;
    double feature_seconds() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mocapseg
