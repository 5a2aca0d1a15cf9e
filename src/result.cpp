// SPDX-License-Identifier: MIT
#include "mocapseg/result.hpp"

#include <algorithm>
#include <numeric>

namespace mocapseg {

const char* stage_key(Stage stage) {
    static constexpr const char* keys[stage_count] = {"read",        "features",      "clip_pca",      "graph",
                                                      "embedding",   "kmeans",        "filters",       "clip_kernel",
                                                      "change_points", "cut_placement", "cut_scores", "behaviours"};
    return keys[static_cast<std::size_t>(stage)];
}

double StageTimes::total() const { return std::accumulate(ms.begin(), ms.end(), 0.0); }

std::string behaviour_name(const Segmentation& segmentation, int id) {
    const auto& names = segmentation.behaviour_names;
    if (id >= 0 && static_cast<std::size_t>(id) < names.size() && !names[static_cast<std::size_t>(id)].empty())
        return names[static_cast<std::size_t>(id)];
    return "B" + std::to_string(id);
}

std::string segment_name(const Segmentation& segmentation, const Segment& segment) {
    if (segment.behaviour >= 0) return behaviour_name(segmentation, segment.behaviour);
    if (segment.cluster >= 0) return "cluster " + std::to_string(segment.cluster);
    const auto& all = segmentation.segments;
    const auto place = std::find_if(all.begin(), all.end(), [&](const Segment& s) { return s.start_frame == segment.start_frame; });
    return "segment " + std::to_string(place - all.begin());
}

std::vector<BehaviourTotal> behaviour_totals(const Segmentation& segmentation) {
    std::vector<BehaviourTotal> totals;
    for (const Segment& s : segmentation.segments) {
        if (s.behaviour < 0) continue;
        if (static_cast<std::size_t>(s.behaviour) >= totals.size()) totals.resize(static_cast<std::size_t>(s.behaviour) + 1);
        BehaviourTotal& t = totals[static_cast<std::size_t>(s.behaviour)];
        t.id = s.behaviour;
        t.segments += 1;
        t.frames += s.end_frame - s.start_frame + 1;
        t.seconds += s.end_s - s.start_s;
    }
    totals.erase(std::remove_if(totals.begin(), totals.end(), [](const BehaviourTotal& t) { return t.segments == 0; }),
                 totals.end());
    return totals;
}

}  // namespace mocapseg
