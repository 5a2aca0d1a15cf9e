// SPDX-License-Identifier: MIT
// Segments a synthetic motion of two behaviours through the installed library, with the default
// (kernel) method and with the paper's.
#include <mocapseg/mocapseg.hpp>

#include <cmath>
#include <cstdio>

int main() {
    const int frames = 1200;
    Eigen::MatrixXd features(frames, 8);
    for (int f = 0; f < frames; ++f)
        for (int c = 0; c < 8; ++c) {
            const bool second_half = f >= frames / 2;
            // The halves move different dimensions about a pose of their own.
            const int active = second_half ? (c + 4) % 8 : c;
            features(f, c) = active < 4 ? 0.5 + std::sin(0.2 * f + c) + 0.01 * std::cos(1.7 * f * (c + 1)) : 0.01 * std::sin(1.3 * f + c);
        }
    mocapseg::Options paper;
    paper.method = mocapseg::Method::paper;
    paper.kmeans.clusters = 2;
    paper.filters.min_segment = 5;
    bool ok = true;
    for (const mocapseg::Options& options : {mocapseg::Options{}, paper}) {
        const mocapseg::Segmentation result = mocapseg::segment(features, 120.0, options);
        std::printf("consumer (%s method): %zu cut(s)", mocapseg::method_name(options.method), result.cuts.size());
        for (const mocapseg::Cut& cut : result.cuts) std::printf(" at frame %ld", cut.frame);
        std::printf("\n");
        ok = ok && result.cuts.size() == 1 && std::abs(result.cuts[0].frame - 601) <= 30;
    }
    return ok ? 0 : 1;
}
