// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: file names.
#include "mocapseg/error.hpp"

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

/// Throws mocapseg::Error naming `path` if it is a directory, which opens like a file but fails at its
/// first read with a message that names nothing ("basic_filebuf::xsgetn error ...").
inline void require_not_directory(const std::string& path, const std::string& what) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "cannot read " + what + ": it is a directory");
}

}  // namespace mocapseg::detail
