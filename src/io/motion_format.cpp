// SPDX-License-Identifier: MIT
#include "mocapseg/io/motion_format.hpp"

#include "mocapseg/io/scene.hpp"
#include "detail/paths.hpp"

namespace mocapseg {

std::optional<MotionFormat> motion_format(const std::string& path) {
    const std::string ext = detail::lowercase_extension(path);
    if (ext == ".amc") return MotionFormat::amc;
    if (ext == ".bvh") return MotionFormat::bvh;
    if (is_scene_extension(ext)) return MotionFormat::scene;
    return std::nullopt;
}

}  // namespace mocapseg
