// SPDX-License-Identifier: MIT
#pragma once
// BVH motion from other sources, and BVH text from motion: what `mocapseg-cli convert --to bvh` and
// mocapseg.convert() write, so CMU data (and FBX/glTF scenes) open in Blender and MotionBuilder.
//
//   mocapseg::Skeleton skeleton = mocapseg::read_asf("86.asf");
//   std::string text = mocapseg::amc_as_bvh_text(skeleton, mocapseg::read_amc("86_01.amc", skeleton));
//   std::string scene = mocapseg::bvh_text(mocapseg::read_scene_motion("walk.fbx"));   // HIERARCHY ... MOTION ...
//
// An ASF skeleton becomes a BVH hierarchy of the same bones (the root "root", each bone a joint named
// as in the ASF, starting where its parent ends: OFFSET = the parent's direction x length, End Sites at
// the leaves). Rotations keep each bone's order: a bone with `dof rx ry rz` (x applied first) gets
// CHANNELS Zrotation Yrotation Xrotation, which BVH applies last-listed first, i.e. the same
// R = Rz Ry Rx; a bone with fewer dofs gets the missing axes applied last. The root keeps its
// translation channels in `:root order`.
//
// A BVH joint rotates about axes aligned with its parent's at rest, an ASF bone about its own `axis`
// frame C, so a bone's BVH rotation is C M C^-1 for its AMC rotation M (the world pose of every frame
// is the AMC's exactly). It cannot be M: a BVH has no rest orientation per joint, so with the ASF's
// rest pose and the AMC's world pose every joint's rotation is forced to W_parent^-1 W_bone = C M C^-1.
// Its feature block is then (w, C v) for the AMC's (w, v): the same angle, the vector part turned by
// C, so the rows differ from the AMC's where C is not the identity (by up to 1.4 on CMU 86_01), but
// every distance between two frames' rows is the AMC's (to 1e-15), and the cuts of the four
// development recordings are the AMC's, frame for frame (tests/test_bvh_export.cpp). Angles are
// written with 17 significant digits, each frame's the solution nearest the previous frame's, so
// curves stay continuous for tools that interpolate them.
#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/io/skeleton.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mocapseg {

/// The text of a BVH file of `motion`'s hierarchy and values (rotation channels in degrees). A joint
/// without children gets an End Site at `end_sites[j]` when `end_sites` is given, else at its own
/// offset (a bone as long as the one before it).
std::string bvh_text(const BvhMotion& motion, const std::vector<Eigen::Vector3d>& end_sites = {});

/// The AMC motion of `skeleton` as the text of a BVH file at `fps` frames per second (CMU: 120).
std::string amc_as_bvh_text(const Skeleton& skeleton, const AmcMotion& motion, double fps = 120.0);

}  // namespace mocapseg
