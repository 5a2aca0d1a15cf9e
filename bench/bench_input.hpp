// SPDX-License-Identifier: MIT
#pragma once
// Inputs of mocapseg-bench: AMC files of a chosen length written to a temporary directory, made of
// real CMU frames (86_01 then 86_09, cycled and renumbered) when the data is there, else of the
// project's synthetic motion.
#include "mocapseg/base/atomic_file.hpp"
#include "mocapseg/features/motion_source.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace bench {

struct MotionFile {
    std::string amc;
    std::string asf;
    long frames = 0;
    std::uintmax_t bytes = 0;
};

/// Writes AMC files of any length, frame by frame, from a fixed source of frames.
class MotionWriter {
public:
    /// Real frames when `cmu_dir` holds 86.asf, 86_01.amc and 86_09.amc; synthetic ones otherwise
    /// (then `cmu_dir` may be empty). The skeleton is written to `dir` once.
    MotionWriter(const std::string& cmu_dir, const mocapseg::TemporaryFolder& dir);

    bool real() const { return !bodies_.empty(); }
    std::string description() const;
    /// Estimated size of an AMC of `frames` frames, to check the disk before writing it.
    std::uintmax_t estimated_bytes(long frames) const;
    /// Writes DIR/NAME.amc with `frames` frames.
    MotionFile write(const std::string& name, long frames) const;

private:
    const mocapseg::TemporaryFolder& dir_;
    std::string asf_;
    std::string header_;                // the first trial's header lines (comments and keywords)
    std::vector<std::string> bodies_;   // each real frame's bone lines, in playing order
    std::uintmax_t body_bytes_ = 0;
};

/// The input options that read `file` (its skeleton).
mocapseg::InputOptions input_for(const MotionFile& file);

}  // namespace bench
