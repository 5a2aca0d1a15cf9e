// SPDX-License-Identifier: MIT
#include "mocapseg/stages/label_runs.hpp"

#include <cstddef>

namespace mocapseg {

std::vector<LabelRun> label_runs(const std::vector<int>& labels) {
    std::vector<LabelRun> runs;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (runs.empty() || runs.back().label != labels[i])
            runs.push_back({static_cast<Eigen::Index>(i), 0, labels[i]});
        ++runs.back().size;
    }
    return runs;
}

}  // namespace mocapseg
