// SPDX-License-Identifier: MIT
#include "mocapseg/stages/transition_merge.hpp"

namespace mocapseg {

std::vector<Eigen::Index> merge_transitions(std::vector<Eigen::Index> cuts, const TransitionClips& settings) {
    while (cuts.size() >= 2) {
        std::size_t shortest = 0;   // the piece [cuts[shortest], cuts[shortest + 1])
        for (std::size_t c = 1; c + 1 < cuts.size(); ++c)
            if (cuts[c + 1] - cuts[c] < cuts[shortest + 1] - cuts[shortest]) shortest = c;
        if (cuts[shortest + 1] - cuts[shortest] >= settings.longest) break;
        cuts[shortest] = (cuts[shortest] + cuts[shortest + 1]) / 2;
        cuts.erase(cuts.begin() + static_cast<std::ptrdiff_t>(shortest) + 1);
    }
    return cuts;
}

}  // namespace mocapseg
