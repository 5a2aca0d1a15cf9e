// SPDX-License-Identifier: MIT
#include "shared_behaviours.hpp"

#include "mocapseg/stages/behaviours.hpp"

#include <chrono>
#include <iostream>
#include <set>

namespace bench {

nlohmann::json shared_behaviours_scaling(const mocapseg::Segmentation& recording, const std::vector<int>& counts) {
    nlohmann::json rows = nlohmann::json::array();
    for (const int count : counts) {
        std::cerr << "shared behaviours: " << count << " recordings ...\n";
        std::vector<mocapseg::Segmentation> batch(static_cast<std::size_t>(count), recording);
        std::vector<mocapseg::Segmentation*> pointers;
        for (mocapseg::Segmentation& s : batch) pointers.push_back(&s);
        const auto start = std::chrono::steady_clock::now();
        mocapseg::group_behaviours(pointers);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        std::set<int> behaviours;
        for (const mocapseg::Segmentation& s : batch)
            for (const mocapseg::Segment& g : s.segments) behaviours.insert(g.behaviour);
        rows.push_back({{"recordings", count}, {"segments", count * static_cast<int>(recording.segments.size())},
                        {"ms", ms}, {"behaviours", behaviours.size()}});
    }
    return rows;
}

}  // namespace bench
