// SPDX-License-Identifier: MIT
#include "mocapseg/io/motion_format.hpp"

#include "mocapseg/error.hpp"
#include "detail/paths.hpp"

namespace mocapseg {

std::optional<MotionFormat> motion_format(const std::string& path) {
    const std::string ext = detail::lowercase_extension(path);
    if (ext == ".amc") return MotionFormat::amc;
    if (ext == ".bvh") return MotionFormat::bvh;
    return std::nullopt;
}

MotionFormat require_motion_format(const std::string& path) {
    if (const std::optional<MotionFormat> format = motion_format(path)) return *format;
    throw Error(path, "unknown motion file type '" + detail::lowercase_extension(path) + "': expected .amc or .bvh");
}

}  // namespace mocapseg
