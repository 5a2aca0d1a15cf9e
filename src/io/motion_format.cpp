// SPDX-License-Identifier: MIT
#include "mocapseg/io/motion_format.hpp"

#include "detail/paths.hpp"

namespace mocapseg {

std::optional<MotionFormat> motion_format(const std::string& path) {
    const std::string ext = detail::lowercase_extension(path);
    if (ext == ".amc") return MotionFormat::amc;
    if (ext == ".bvh") return MotionFormat::bvh;
    return std::nullopt;
}

}  // namespace mocapseg
