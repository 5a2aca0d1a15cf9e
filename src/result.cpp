#include "mocapseg/result.hpp"

#include <numeric>

namespace mocapseg {

const char* stage_key(Stage stage) {
    static constexpr const char* keys[stage_count] = {"read",  "features", "clip_pca", "graph",
                                                      "embedding", "kmeans", "filters"};
    return keys[static_cast<std::size_t>(stage)];
}

double StageTimes::total() const { return std::accumulate(ms.begin(), ms.end(), 0.0); }

}  // namespace mocapseg
