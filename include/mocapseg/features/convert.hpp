// SPDX-License-Identifier: MIT
#pragma once
// Motion files as BVH text: an AMC with its ASF skeleton, or an FBX/glTF/Collada scene's animation,
// for `mocapseg-cli convert --to bvh` and mocapseg.convert() (see mocapseg/io/bvh_export.hpp for
// how the rotations carry over).
//
//   std::string bvh = mocapseg::convert_to_bvh("86_01.amc");     // skeleton 86.asf found beside it
//   mocapseg::write_file_atomically("86_01.bvh", bvh);
#include "mocapseg/features/motion_source.hpp"

#include <string>

namespace mocapseg {

/// The BVH text of the motion at `path`: uses input.asf (else find_skeleton()) for an AMC, and
/// input.animation and input.fps for a scene; an AMC's rate is input.fps, else 120. Throws
/// mocapseg::Error naming the file for anything it cannot read, and for a BVH input (nothing to do).
std::string convert_to_bvh(const std::string& path, const InputOptions& input = {});

}  // namespace mocapseg
