// SPDX-License-Identifier: MIT
#pragma once
// Private to src/ (and the tests): group_summaries() with the sizes at which the behaviours stage
// stops being exact, so that tests can reach the bounded methods with small batches.
//
//   mocapseg::detail::GroupingLimits small;
//   small.exact_groups = small.chunk_groups = 4;   // step 2 in rounds over chunks of 4, as an archive of thousands
//                                                 // would be grouped
//   const auto ids = mocapseg::detail::group_summaries({&a, &b, &c}, options, small);
#include "mocapseg/stages/behaviours.hpp"

#include <cstddef>
#include <vector>

namespace mocapseg::detail {

/// Where grouping is exact (behaviours.hpp, "Scale"). Each bounds one pair table: 2,048 segments take
/// 8 MB (floats), 2,048 groups 19 MB (a double and a flag per pair) plus 2,048 x k doubles of sums.
struct GroupingLimits {
    std::size_t exact_segments = 2048;   // step 1 exact up to this many segments of one recording
    std::size_t exact_groups = 2048;     // groups agglomerated at once, exactly, when there are no more
    std::size_t chunk_groups = 512;      // beyond, the chunks of each round: a round costs groups x this
};

/// group_summaries() over recordings held elsewhere (not copied), within `limits`.
std::vector<std::vector<int>> group_summaries(const std::vector<const std::vector<SegmentSummary>*>& recordings,
                                               const BehaviourOptions& options, const GroupingLimits& limits);

}  // namespace mocapseg::detail
