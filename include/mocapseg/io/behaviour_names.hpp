// SPDX-License-Identifier: MIT
#pragma once
// Names for behaviour ids (mocapseg-cli --behaviour-names FILE), so that outputs say "walk" where
// they would say "B0". One name per line, `B<id> name` or `<id> name`; the name is the rest of the
// line, spaces inside kept; blank lines and lines starting with '#' are skipped. Ids without a line
// keep their B<id> name.
//
//   # names.txt
//   B0 walk
//   B1 jump on the spot
//
//   segmentation.behaviour_names = mocapseg::read_behaviour_names("names.txt");   // [0] = "walk"
#include <string>
#include <vector>

namespace mocapseg {

/// The names in `path`, indexed by id (ids without a line get an empty name). Throws
/// mocapseg::Error naming the file and line of a malformed line, an id given twice, or an id
/// above 1,000,000.
std::vector<std::string> read_behaviour_names(const std::string& path);

}  // namespace mocapseg
