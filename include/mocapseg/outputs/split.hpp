// SPDX-License-Identifier: MIT
#pragma once
// Per-segment motion files: each segment of a result written as its own file in the input's format,
// so a behaviour can be opened on its own in any tool that reads AMC or BVH.
//
//   mocapseg::Segmentation s = mocapseg::segment_file("86_01.amc", options);
//   auto written = mocapseg::split_motion_file("86_01.amc", s, "pieces");
//   // pieces/86_01_seg01_B0_000001-000585.amc, pieces/86_01_seg02_B1_000586-001185.amc, ...
//   // (with s.behaviour_names = {"walk", "jump"}: 86_01_seg01_walk_..., 86_01_seg02_jump_...)
//
// An AMC piece is the input's header (every line before the first frame number) followed by the
// segment's frame blocks, renumbered from 1; a BVH piece is the input's HIERARCHY and MOTION header
// with `Frames:` set to the segment's length, followed by its motion lines. Everything but the frame
// number (AMC) and the `Frames:` count (BVH) is copied byte for byte, line endings included, so the
// pieces put back together are the input's frames exactly. Where each frame starts is what the
// readers say (AmcReader::frame_offset, BvhReader::frame_offset), reading the input again beside
// the copy, so a piece holds exactly the frames the segmentation read. The input is streamed: memory
// stays bounded whatever the length of the recording or of a segment.
#include "mocapseg/base/atomic_file.hpp"
#include "mocapseg/outputs/output_plan.hpp"
#include "mocapseg/result.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace mocapseg {

/// The file name of segment `index` (0-based) of `segmentation` of `input`:
/// "<trial>_seg<NN>_<behaviour>_<first>-<last><ext>", e.g. "86_01_seg03_walk_001186-001950.amc".
/// NN counts from 01 with as many digits as the last number needs (at least 2), so that the names
/// sort in segment order; first and last frame are zero-padded to 6 digits; ext is the input's. The
/// behaviour is the segment's name (segment_name: "B2", the name behaviour_names gives, or "label 2"
/// for segments not grouped) made safe for any file system: ASCII letters and digits and non-ASCII
/// UTF-8 characters are kept, every other run of characters (spaces, '_', '/', '.', controls,
/// bytes that are not UTF-8) becomes one '-', none at either end, at most 64 bytes and fewer when the
/// whole name would pass 255 bytes; a name with nothing left is "B<id>". Throws mocapseg::Error if
/// the name is longer than 255 bytes even so (a very long trial name).
std::string segment_file_name(const std::string& input, const Segmentation& segmentation, std::size_t index);

/// Throws mocapseg::Error naming `input` if it cannot be split whatever its segments: not a .amc or
/// .bvh file, or a trial name too long for its pieces' names to stay within 255 bytes. For a check
/// before the work; segment_file_name throws for the rest (so many segments or frames that a name
/// would be longer).
void check_splittable(const std::string& input);

/// For AMC inputs split into one `directory`: the skeleton (`skeletons[i]`, empty for BVH) each input's
/// split copies as split_skeleton_path, empty where an earlier input copies the same skeleton to the
/// same place. Throws mocapseg::Error naming that place if two inputs would need different skeletons
/// there (a/86_01.amc with a/86.asf and b/86_09.amc with another b/86.asf).
std::vector<std::string> split_skeletons(const std::vector<std::string>& inputs, const std::vector<std::string>& skeletons,
                                         const std::string& directory);

/// The paths split_motion_file writes for the segments of `input`, in segment order.
std::vector<std::string> split_paths(const std::string& input, const Segmentation& segmentation,
                                     const std::string& directory);

/// Throws mocapseg::Error naming the first of `paths` that already exists.
void require_absent(const std::vector<std::string>& paths);

struct SplitOptions {
    bool overwrite = false;  // replace existing files instead of refusing
    /// For an AMC input: its ASF skeleton, with which its frames are read again (the reader says
    /// where each frame starts), and which is copied into the directory as <subject>.asf (the
    /// trial name up to its first '_', "86" for 86_01), where the readers look for the skeleton of
    /// 86_01_seg01_....amc, so every piece reads as it is. Empty: the frames are read with
    /// find_skeleton(input) and no skeleton is copied.
    std::string skeleton;
    /// false: `skeleton` is read with but not copied (another input's split copies it).
    bool copy_skeleton = true;
    /// The input as it was when the segments were found (stamp_of before reading it): if it is not
    /// the same file, unchanged, before and after it is read again for the pieces, the split is
    /// refused, so that no piece holds data the segmentation did not validate.
    std::optional<FileStamp> expected;
};

/// Where split_motion_file copies `input`'s skeleton in `directory`: "<subject>.asf".
std::string split_skeleton_path(const std::string& input, const std::string& directory);

/// split_motion_file without the renames: the pieces (and the skeleton copy, if one is to be
/// written), complete and synced, as uncommitted files in segment order, for the caller to commit
/// together with its other outputs (OutputSet). Refuses inputs that are not regular files: a pipe
/// cannot be read a second time.
std::vector<AtomicFile> stage_split(const std::string& input, const Segmentation& segmentation,
                                    const std::string& directory, const SplitOptions& options = {});

/// Writes each segment of `segmentation` of `input` (.amc or .bvh) to `directory` (created if
/// missing), named by segment_file_name, and returns the paths written (the pieces, then the
/// skeleton copied, if any). The segments must be contiguous from frame 1 and cover the file's
/// frames exactly. Unless `options.overwrite`, nothing is written when any target exists (a
/// skeleton already there with the same bytes is no conflict). Every file goes to a temporary file
/// first and all are renamed into place only when the whole input has been read, so a failure
/// (malformed input, disk full) leaves nothing behind. Throws mocapseg::Error naming the file (and
/// line) at fault.
std::vector<std::string> split_motion_file(const std::string& input, const Segmentation& segmentation,
                                           const std::string& directory, const SplitOptions& options = {});

}  // namespace mocapseg
