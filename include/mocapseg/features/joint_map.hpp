// SPDX-License-Identifier: MIT
#pragma once
// Which BVH joint plays which feature joint: BVH rigs name their joints freely ("RightArm",
// "rShldr"), the features use the ASF bone names of the paper's 14 joints.
//
//   mocapseg::BvhReader reader("take.bvh");
//   mocapseg::BvhJointMap map = mocapseg::builtin_bvh_joint_map(reader.hierarchy(), "take.bvh");
//   // map["rhumerus"] == "RightArm" for the CMU BVH conversions
#include "mocapseg/io/skeleton.hpp"

#include <map>
#include <string>

namespace mocapseg {

/// Feature joint name (e.g. "rhumerus") -> BVH joint name (e.g. "RightArm").
using BvhJointMap = std::map<std::string, std::string>;

/// The built-in map of the first rig whose joints all occur in `hierarchy`: the CMU BVH conversion
/// (cgspeed: Hips / LowerBack / Spine / Spine1 / Neck / Neck1 / Head / RightArm / RightForeArm /
/// RightUpLeg / RightLeg ...), the ASF bone names, MotionBuilder / HumanIK (Spine / Spine1 / Spine2 /
/// Neck / Neck1 / Head ...) and Mixamo (as HumanIK with one Neck). Names match exactly, else in any
/// case after a prefix ending in ':', '_', '|', '.' or ' ' ("mixamorig:LeftArm", "Character1_LeftArm").
/// Throws mocapseg::Error (naming `source`) when none fits, listing the closest rig's missing
/// joints and the hierarchy's own, and saying to pass a joint map.
BvhJointMap builtin_bvh_joint_map(const BvhHierarchy& hierarchy, const std::string& source);

/// Reads a user joint map: one `feature_joint bvh_joint` pair per line, `#` comments allowed.
BvhJointMap read_bvh_joint_map(const std::string& path);

}  // namespace mocapseg
