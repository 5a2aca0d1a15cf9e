// Segments a synthetic motion of two alternating patterns through the installed library.
#include <mocapseg/mocapseg.hpp>

#include <cmath>
#include <cstdio>

int main() {
    const int frames = 1200;
    Eigen::MatrixXd features(frames, 8);
    for (int f = 0; f < frames; ++f)
        for (int c = 0; c < 8; ++c) {
            const bool second_half = f >= frames / 2;
            const int active = second_half ? (c + 4) % 8 : c;  // the halves move different dimensions
            features(f, c) = active < 4 ? std::sin(0.2 * f + c) + 0.01 * std::cos(1.7 * f * (c + 1)) : 0.01 * std::sin(1.3 * f + c);
        }
    mocapseg::Options options;
    options.kmeans.clusters = 2;
    options.filters.min_segment = 5;
    const mocapseg::Segmentation result = mocapseg::segment(features, 120.0, options);
    std::printf("consumer: %zu cut(s)", result.cuts.size());
    for (const mocapseg::Cut& cut : result.cuts) std::printf(" at frame %ld", cut.frame);
    std::printf("\n");
    return result.cuts.size() == 1 && std::abs(result.cuts[0].frame - 601) <= 30 ? 0 : 1;
}
