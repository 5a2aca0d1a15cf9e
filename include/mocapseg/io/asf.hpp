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
#include <vector>

namespace mocapseg {

/// Reads the ASF file at `path`.
Skeleton read_asf(const std::string& path);

/// Reads ASF text from `in`; `source_name` is the name used in error messages.
Skeleton parse_asf(std::istream& in, const std::string& source_name);

/// Reads ASF text held in memory (read in place, not copied); `source_name` as above.
Skeleton parse_asf(std::string_view text, const std::string& source_name);

/// The skeleton for `amc_path`: `SS.asf` beside `SS_TT.amc`, else the only .asf in that folder.
/// Throws mocapseg::Error saying how to name one (option 'asf') when neither exists.
std::string find_skeleton(const std::string& amc_path);

/// The rule of find_skeleton() on a listing of the AMC's folder, for storage that is not the local
/// file system: `folder_files` are the names (or paths) of the files in `amc_path`'s folder; returns
/// the skeleton's path, `amc_path`'s folder joined with its name. Throws as find_skeleton() does.
std::string choose_skeleton(const std::string& amc_path, const std::vector<std::string>& folder_files);

}  // namespace mocapseg
