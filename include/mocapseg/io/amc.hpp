// SPDX-License-Identifier: MIT
#pragma once
// Reader for Acclaim motion files (AMC), streaming: frames are delivered one at a time, so a file of
// any length is read in bounded memory.
//
//   mocapseg::Skeleton skeleton = mocapseg::read_asf("86.asf");
//   mocapseg::AmcReader reader("86_01.amc", skeleton);
//   mocapseg::AmcFrame frame;
//   while (reader.next(frame)) {
//       const double* rhumerus = frame.bone(skeleton.find("rhumerus"));  // 3 values: rx ry rz
//   }
//
// Accepts `:FULLY-SPECIFIED`, `:DEGREES` / `:RADIANS`, `#` comments, LF and CRLF line endings and
// blank lines. Every bone line is checked against the skeleton (known bone, as many values as the bone
// has dofs, finite numbers), frame numbers must increase by one, and every frame must carry the same
// bones as the first. Anything else throws mocapseg::Error naming the file and line.
#include "mocapseg/io/skeleton.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <vector>

namespace mocapseg {

/// One frame of motion. `values` holds every bone's dof values back to back in skeleton bone order
/// (bone b's values start at `offsets[b]` and there are `skeleton.bones[b].dofs.size()` of them).
/// Angles are as written in the file: in the unit its `:DEGREES` / `:RADIANS` keyword says, or without
/// one in the ASF's `:units angle`.
struct AmcFrame {
    long number = 0;                 // the frame number written in the file (1-based in CMU data)
    std::vector<double> values;
    std::vector<int> offsets;        // size bones + 1; offsets.back() == values.size()

    const double* bone(int index) const { return values.data() + offsets[static_cast<std::size_t>(index)]; }
};

class AmcReader {
public:
    /// Opens `path`; throws mocapseg::Error if it cannot be opened or its header is malformed.
    AmcReader(const std::string& path, const Skeleton& skeleton);
    /// Reads AMC text from `in` (which must outlive the reader), as streaming as from a file; `name`
    /// (a URL, "<stdin>") is the source errors name.
    AmcReader(std::istream& in, const std::string& name, const Skeleton& skeleton);
    ~AmcReader();
    AmcReader(AmcReader&&) noexcept;
    AmcReader& operator=(AmcReader&&) noexcept;

    /// Reads the next frame into `frame` (reusing its storage); false at the end of the file.
    bool next(AmcFrame& frame);

    /// Converts only the values of `bones` (indices into the skeleton) from then on, for readers that
    /// use a few bones: the other bones' values are checked as strictly as ever (as many as the bone
    /// has dofs, each a finite number) but their entries in AmcFrame::values may be left at 0.
    void convert_only(const std::vector<int>& bones);

    /// The most frames the whole file can hold, from its size and the bones of the first frame (0 until
    /// that is read, or if the size is unknown): an upper bound to reserve memory by.
    std::size_t max_frames() const;

    /// The file's angle unit: its `:DEGREES` / `:RADIANS` keyword, or without one the ASF's `:units angle`.
    bool degrees() const;
    /// Bones present in every frame (indices into the skeleton), known once the first frame is read.
    const std::vector<int>& bones_present() const;
    const std::string& path() const;
    /// Bytes of the input read so far, for progress.
    std::uintmax_t bytes_read() const;
    /// Where the frame next() delivered last starts in the input: the byte offset of its frame-number
    /// line. A frame runs to the next frame's offset (the last, to the end of the input), comments and
    /// blank lines after it included; the header is every byte before the first frame. For tools that
    /// copy frames as they are (split_motion_file).
    std::uintmax_t frame_offset() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// A whole AMC file in memory: one row of `values` per frame, laid out like AmcFrame::values.
struct AmcMotion {
    std::vector<long> frame_numbers;
    Eigen::MatrixXd values;          // frames x total dof count
    std::vector<int> offsets;        // as AmcFrame::offsets
    std::vector<int> bones_present;
    bool degrees = true;
};

/// Convenience: reads the whole file at `path`.
AmcMotion read_amc(const std::string& path, const Skeleton& skeleton);

}  // namespace mocapseg
