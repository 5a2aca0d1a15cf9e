// SPDX-License-Identifier: MIT
#pragma once
// Which reader a motion file needs, from its extension (in any case): the one place that decides.
//
//   if (mocapseg::motion_format("take.BVH") == mocapseg::MotionFormat::bvh) { ... }
#include <optional>
#include <string>

namespace mocapseg {

/// scene: an FBX, glTF/GLB or Collada file (or another Assimp reads), see mocapseg/io/scene.hpp.
enum class MotionFormat { amc, bvh, scene };

/// MotionFormat::amc for ".amc", MotionFormat::bvh for ".bvh", MotionFormat::scene for ".fbx", ".gltf",
/// ".glb", ".dae", ".zae", ".x", ".md5anim", ".smd", ".b3d", ".ms3d", ".iqm", ".ogex" and ".lws" (any case);
/// nullopt for anything else.
std::optional<MotionFormat> motion_format(const std::string& path);

/// The same, throwing mocapseg::Error naming `path` for anything but .amc or .bvh.
MotionFormat require_motion_format(const std::string& path);

}  // namespace mocapseg
