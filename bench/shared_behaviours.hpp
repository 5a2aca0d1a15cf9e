// SPDX-License-Identifier: MIT
#pragma once
// How --shared-behaviours scales with the number of recordings: group_behaviours over N copies of one
// segmented recording, timed for each N. Archives of thousands of takes are grouped at once.
//
//   const json rows = bench::shared_behaviours_scaling(result, {100, 200, 400, 800});
//   // rows[i]["recordings"], rows[i]["ms"], rows[i]["groups"]
#include "mocapseg/result.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace bench {

nlohmann::json shared_behaviours_scaling(const mocapseg::Segmentation& recording, const std::vector<int>& counts);

}  // namespace bench
