// SPDX-License-Identifier: MIT
#include "mocapseg/stages/clips.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <string>

namespace mocapseg {
namespace {

void require_valid_clip_arguments(Eigen::Index frames, Eigen::Index k) {
    if (k < 1) throw Error("clips: expected a clip length of at least 1 frame, found " + std::to_string(k));
    if (frames < 0) throw Error("clips: expected a frame count >= 0, found " + std::to_string(frames));
}

}  // namespace

Eigen::Index clip_count(Eigen::Index frames, Eigen::Index k) {
    require_valid_clip_arguments(frames, k);
    return (frames + k - 1) / k;
}

std::vector<Clip> clip_ranges(Eigen::Index frames, Eigen::Index k) {
    std::vector<Clip> clips;
    clips.reserve(static_cast<std::size_t>(clip_count(frames, k)));
    for (Eigen::Index first = 0; first < frames; first += k) clips.push_back({first, std::min(k, frames - first)});
    return clips;
}

}  // namespace mocapseg
