// SPDX-License-Identifier: MIT
// The whole pipeline as the CLI runs it (segment_file: read, features, clips, graph, embedding,
// k-means, filters). The first two bytes choose the format and small options so that short inputs
// reach every stage, the input's size the method and the placement's separation; the rest is the
// motion file (AMC against data/sample.asf, or BVH). The outcome
// is a result that satisfies every invariant of fuzz/invariants.hpp, or a mocapseg::Error.
#include "fuzz_support.hpp"
#include "invariants.hpp"

#include <mocapseg/pipeline/segmenter.hpp>

#include <array>

namespace {

struct Choice {
    bool bvh = false;
    mocapseg::Options options;
};

Choice choose(std::uint8_t format_byte, std::uint8_t options_byte, bool paper, std::size_t gate) {
    Choice c;
    c.bvh = (format_byte & 1) != 0;
    mocapseg::Options& o = c.options;
    const int clip_length = 2 + ((format_byte >> 1) & 3);                 // 2..5 frames
    const double sigma = 0.5 * (1 << ((format_byte >> 6) & 3));           // 0.5, 1, 2, 4 clips
    const int min_segment = 1 + ((options_byte >> 2) & 3);                // 1..4
    const int mode_window = 1 + 2 * ((options_byte >> 4) & 3);            // 1, 3, 5, 7
    // Only the chosen method's options are set: validate() refuses those the method would ignore.
    o.method = paper ? mocapseg::Method::paper : mocapseg::Method::kernel;
    if (paper) {
        o.clips.length = clip_length;
        o.graph.neighbours = 1 + ((format_byte >> 3) & 7);                // 1..8
        o.graph.sigma = sigma;
        o.kmeans.clusters = 1 + (options_byte & 3);                        // 1..4
        o.filters.min_segment = min_segment;
        o.filters.mode_window = mode_window;
        o.filters.median_window = 3 + 2 * ((options_byte >> 6) & 1);      // 3, 5
        o.kmeans.restarts = 1 + ((options_byte >> 7) & 1);                 // 1, 2
        return c;
    }
    // The kernel method with the same lengths in seconds at 120 fps (short, so that small inputs cut).
    o.kernel.clip_duration = clip_length / 120.0;
    o.change_points.min_segment = min_segment * o.kernel.clip_duration;
    o.change_points.max_segment = 4 * mode_window * o.kernel.clip_duration;
    o.change_points.penalty = 0.05 * sigma;
    o.score.window = min_segment * o.kernel.clip_duration;
    o.placement.separation = std::array<double, 4>{0.0, 3.0, 9.0, 1e6}[gate & 3];   // every cut moves ... none
    return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    const Choice choice = choose(data[0], data[1], (size & 1) != 0, size >> 1);   // odd sizes: the paper's method
    const std::string path = fuzz::named_file(choice.bvh ? ".bvh" : ".amc", data + 2, size - 2);
    mocapseg::InputOptions input;
    input.asf = MOCAPSEG_SAMPLE_ASF;
    fuzz::expect_only_mocapseg_errors([&] {
        const invariants::Traced result = invariants::traced_segment_file(path, choice.options, input);
        const std::string problem = invariants::result_violation(result, choice.options);
        fuzz::check(problem.empty(), "result invariant broken: " + problem);
    });
    return 0;
}
