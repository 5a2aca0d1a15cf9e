// SPDX-License-Identifier: MIT
#pragma once
// Reader for Acclaim skeleton files (ASF), as used by the CMU motion capture database.
//
//   mocapseg::Skeleton skeleton = mocapseg::read_asf("86.asf");
//   int femur = skeleton.find("rfemur");   // skeleton.bones[femur].dofs == {rx, ry, rz}
//
// Accepts LF and CRLF line endings, `#` comments and blank lines. Malformed input throws
// mocapseg::Error naming the file and line and saying what was expected.
#include "mocapseg/io/skeleton.hpp"

#include <istream>
#include <string>
#include <string_view>

namespace mocapseg {

/// Reads the ASF file at `path`.
Skeleton read_asf(const std::string& path);

/// Reads ASF text from `in`; `source_name` is the name used in error messages.
Skeleton parse_asf(std::istream& in, const std::string& source_name);

/// Reads ASF text held in memory (read in place, not copied); `source_name` as above.
Skeleton parse_asf(std::string_view text, const std::string& source_name);

}  // namespace mocapseg
