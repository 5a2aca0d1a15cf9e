// SPDX-License-Identifier: MIT
#pragma once
// Shared helpers of the Catch2 tests: data locations and skipping when the CMU data is absent.
#include <mocapseg/stages/clip_kernel.hpp>
#include <mocapseg/stages/graph.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace test_support {

/// How much slower and larger code runs under the sanitizers (`make sanitize`): the time and memory
/// bounds of the robustness tests are multiplied by it, so that they still catch what is unbounded.
#if defined(__SANITIZE_ADDRESS__)
constexpr double sanitizer_slowdown = 4.0;
#else
constexpr double sanitizer_slowdown = 1.0;
#endif

inline std::string test_data(const std::string& name) { return std::string(MOCAPSEG_TEST_DATA) + "/" + name; }
inline std::string sample_data(const std::string& name) { return std::string(MOCAPSEG_SAMPLE_DATA) + "/" + name; }
inline std::string cmu_data(const std::string& name) { return std::string(MOCAPSEG_CMU_DATA) + "/" + name; }
inline std::string exercise_data(const std::string& name) { return std::string(MOCAPSEG_EXERCISE_DATA) + "/" + name; }
/// The bytes of the file at `path`.
inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// `text` with every LF turned into CRLF.
inline std::string to_crlf(const std::string& text) {
    std::string result;
    for (const char c : text) {
        if (c == '\n') result += '\r';
        result += c;
    }
    return result;
}

/// `lines` joined with LF, its 1-based line `number` replaced by `replacement`.
inline std::string with_line(const std::vector<std::string>& lines, std::size_t number, const std::string& replacement) {
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i) text += (i + 1 == number ? replacement : lines[i]) + "\n";
    return text;
}

/// The first `count` of `lines`, joined with LF.
inline std::string first_lines(const std::vector<std::string>& lines, std::size_t count) {
    std::string text;
    for (std::size_t i = 0; i < count && i < lines.size(); ++i) text += lines[i] + "\n";
    return text;
}

/// A band of `clips` clips and the given width with entries `similarity(i, d)`; 0 past the last
/// clip, as BandBuilder leaves it.
template <typename Similarity>
mocapseg::SimilarityBand make_band(Eigen::Index clips, int width, Similarity similarity) {
    mocapseg::SimilarityBand band;
    band.width = width;
    band.clips = clips;
    band.values.assign(static_cast<std::size_t>(clips * width), 0.0);
    for (Eigen::Index i = 0; i < clips; ++i)
        for (int d = 1; d <= width && i + d < clips; ++d)
            band.values[static_cast<std::size_t>(i * width + d - 1)] = similarity(i, d);
    return band;
}

/// A kernel band equal to `similarity` (pose weight 0), built through mocapseg::clip_kernel.
template <class Similarity>
mocapseg::KernelBand make_kernel(Eigen::Index clips, int width, Similarity similarity) {
    mocapseg::ClipMeans means(1);
    for (Eigen::Index i = 0; i < clips; ++i) means.push(Eigen::MatrixXd::Zero(2, 1));
    mocapseg::KernelOptions options;
    options.pose_weight = 0.0;
    return mocapseg::clip_kernel(make_band(clips, width, similarity), means, 1, options);
}

/// A kernel of pieces of the given lengths, labelled in turn by `names`: 1 inside a label,
/// `between(a, b)` across labels a and b; the band `width` wide (0: the whole recording).
template <class Between>
mocapseg::KernelBand pieces(const std::vector<Eigen::Index>& lengths, const std::vector<int>& names, Between between, int width = 0) {
    std::vector<int> label;
    for (std::size_t p = 0; p < lengths.size(); ++p) label.insert(label.end(), static_cast<std::size_t>(lengths[p]), names[p]);
    const auto clips = static_cast<Eigen::Index>(label.size());
    return make_kernel(clips, width > 0 ? width : static_cast<int>(clips - 1), [&](Eigen::Index i, int d) {
        const int a = label[static_cast<std::size_t>(i)], b = label[static_cast<std::size_t>(i + d)];
        return a == b ? 1.0 : between(a, b);
    });
}
/// The same with one kernel value across every two labels.
inline mocapseg::KernelBand pieces(const std::vector<Eigen::Index>& lengths, const std::vector<int>& names, double between, int width = 0) {
    return pieces(lengths, names, [between](int, int) { return between; }, width);
}

/// `count` pieces of `length` clips alternating between two labels (a periodic behaviour).
inline mocapseg::KernelBand alternating(int count, Eigen::Index length, double between) {
    std::vector<int> names;
    for (int p = 0; p < count; ++p) names.push_back(p % 2);
    return pieces(std::vector<Eigen::Index>(static_cast<std::size_t>(count), length), names, between);
}

inline bool cmu_available() { return std::filesystem::exists(cmu_data("86.asf")); }
inline bool exercise_available() { return std::filesystem::exists(exercise_data("13.asf")); }

}  // namespace test_support

// Ends the current test case with a visible message unless both development data sets are there.
#define MOCAPSEG_REQUIRE_DEVELOPMENT_DATA()                                                                  \
    do {                                                                                                     \
        if (!test_support::cmu_available() || !test_support::exercise_available()) {                         \
            WARN("skipped: development data not found at " << test_support::cmu_data("") << " and "         \
                                                           << test_support::exercise_data(""));               \
            return;                                                                                          \
        }                                                                                                    \
    } while (false)

// Ends the current test case with a visible message when ../shared/data/cmu86 is not there.
#define MOCAPSEG_REQUIRE_CMU_DATA()                                                              \
    do {                                                                                         \
        if (!test_support::cmu_available()) {                                                    \
            WARN("skipped: CMU subject-86 data not found at " << test_support::cmu_data(""));   \
            return;                                                                              \
        }                                                                                        \
    } while (false)
