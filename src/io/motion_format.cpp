// SPDX-License-Identifier: MIT
#include "mocapseg/io/motion_format.hpp"

#include "mocapseg/error.hpp"
#include "detail/paths.hpp"

#include <array>
#include <string_view>

namespace mocapseg {
namespace {

// The formats read through Assimp: those with node (skeletal) animation. Not every extension Assimp
// claims (it claims .xml and .raw), and never .bvh, whose reader is mocapseg's own.
bool is_scene_extension(std::string_view ext) {
    static constexpr std::array<std::string_view, 13> scenes{".fbx", ".gltf", ".glb", ".dae", ".zae", ".x", ".md5anim",
                                                             ".smd", ".b3d", ".ms3d", ".iqm", ".ogex", ".lws"};
    for (const std::string_view scene : scenes)
        if (ext == scene) return true;
    return false;
}

}  // namespace

std::optional<MotionFormat> motion_format(const std::string& path) {
    const std::string ext = detail::lowercase_extension(path);
    if (ext == ".amc") return MotionFormat::amc;
    if (ext == ".bvh") return MotionFormat::bvh;
    if (is_scene_extension(ext)) return MotionFormat::scene;
    return std::nullopt;
}

MotionFormat require_motion_format(const std::string& path) {
    if (const std::optional<MotionFormat> format = motion_format(path)) return *format;
    throw Error(path, "unknown motion file type '" + detail::lowercase_extension(path) + "': expected .amc, .bvh, .fbx, .gltf, .glb or .dae");
}

}  // namespace mocapseg
