// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: file names.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace mocapseg::detail {

/// The extension of `path` with its dot, in lower case: "take.BVH" -> ".bvh"; empty when it has none.
inline std::string lowercase_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace mocapseg::detail
