// SPDX-License-Identifier: MIT
// What the CLI decides before it reads anything: which outputs may be written (mocapseg::
// check_outputs against the files read, in a folder with a file, a symlink and a hard link to it, a
// folder and a pipe) and whether option values can work (validate, then a short run of the
// segmenter, whose memory and time must stay bounded whatever the values: libFuzzer's -rss_limit_mb
// and -timeout check that).
//
// Input: byte 0 says how many of the paths are inputs (low 2 bits + 1) and whether option values
// follow (bit 7); then up to 12 paths separated by '\n' and ended by an empty line; then, with bit
// 7, 8 bytes per option field, one byte for the number of frames, one for the run's shape (frame
// rate, a long recording, how many recordings share behaviours) and the rest as feature joints.
// The shapes are those that found unbounded costs before: durations of an hour (a band longer than
// the recording), many tiny segments (a rate of 0.001 fps, a minimum of 1e-9 s), many recordings
// sharing behaviours, a joint listed many times.
#include "fuzz_support.hpp"

#include <mocapseg/features/motion_source.hpp>
#include <mocapseg/outputs/output_plan.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <sys/stat.h>

namespace {

namespace fs = std::filesystem;

// The folder the relative paths of the input are taken in.
const fs::path& plan_folder() {
    static const fs::path folder = [] {
        const fs::path dir = fuzz::scratch_folder() / ("plan-" + std::to_string(::getpid()));
        std::error_code ignored;
        fs::remove_all(dir, ignored);
        fs::create_directories(dir / "dir");
        std::FILE* file = std::fopen((dir / "in.amc").c_str(), "wb");
        if (!file) fuzz::bug("cannot create the plan folder's files");
        std::fclose(file);
        fs::create_symlink(dir / "in.amc", dir / "link.json");
        fs::create_hard_link(dir / "in.amc", dir / "hard.json");
        ::mkfifo((dir / "pipe").c_str(), 0600);
        return dir;
    }();
    return folder;
}

bool regular_or_absent(const std::string& path) {
    struct stat info {};
    return ::stat(path.c_str(), &info) != 0 || S_ISREG(info.st_mode);
}

void check_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
    fuzz::expect_only_mocapseg_errors([&] {
        mocapseg::check_outputs(inputs, outputs);
        // Accepted: no output is an input, and no two files that will be replaced are one.
        for (std::size_t o = 0; o < outputs.size(); ++o) {
            for (const std::string& input : inputs)
                fuzz::check(!mocapseg::same_file(outputs[o], input), "an accepted output that is an input: " + outputs[o]);
            if (!regular_or_absent(outputs[o])) continue;
            for (std::size_t p = 0; p < o; ++p)
                fuzz::check(!regular_or_absent(outputs[p]) || !mocapseg::same_file(outputs[o], outputs[p]),
                            "two accepted outputs that are one file: " + outputs[o]);
        }
    });
}

template <class T>
T from_bytes(const std::uint8_t* bytes) {
    if constexpr (std::is_floating_point_v<T>) {
        double value = 0;
        std::memcpy(&value, bytes, sizeof value);
        return static_cast<T>(value);
    } else {
        std::int64_t value = 0;
        std::memcpy(&value, bytes, sizeof value);
        return static_cast<T>(value);
    }
}

void check_joints(const std::uint8_t* data, std::size_t size);

void check_options(const std::uint8_t* data, std::size_t size) {
    mocapseg::Options options;
    // Odd sizes: the paper's method. Only the fields the method uses are filled, as validate()
    // refuses the other method's (its own test covers that).
    if (size & 1) options.method = mocapseg::Method::paper;
    std::size_t used = 0;
    mocapseg::Options::fields(options, [&](auto& value, const mocapseg::OptionField& field) {
        const std::optional<mocapseg::Method> method = mocapseg::method_of(field);
        if (used + 8 > size || (method && *method != options.method)) return;
        value = from_bytes<std::decay_t<decltype(value)>>(data + used);
        used += 8;
    });
    // Work grows in proportion to these by design (ask for 10,000 restarts, get 10,000 times the
    // k-means): kept small here, so that a timeout means a cost no option value asked for.
    if (options.method == mocapseg::Method::paper) {
        options.kmeans.restarts = std::min(options.kmeans.restarts, 4);
        options.kmeans.clusters = std::min(options.kmeans.clusters, 8);
        options.kmeans.max_iterations = std::min(options.kmeans.max_iterations, 300);
    }
    const std::uint8_t shape = used + 1 < size ? data[used + 1] : 0;
    constexpr double rates[] = {120.0, 30.0, 1.0, 1e-3, 1e-6, 1e6, 240.0, 7.5};
    const double fps = rates[shape & 7];
    // A long recording (up to 1,020 frames) alone, or up to 4 of up to 510 frames: the behaviours
    // stage is exact, so quadratic, in up to 2,048 segments of a recording and groups of a batch
    // (half the frames at 0.001 fps), and the fuzzer's instrumentation makes it some 50 times slower
    // than a release build: 5 recordings of 1,637 segments took 26 s (0.63 s in release), one of 820
    // took 4.7 s (0.08 s), against libFuzzer's 10 s timeout.
    const bool long_recording = (shape & 8) != 0;
    const int frames = used < size ? data[used] * (long_recording ? 4 : 2) : 0;
    const std::size_t recordings = long_recording ? 1 : 1 + ((shape >> 4) & 3);
    if (used + 2 < size) check_joints(data + used + 2, size - used - 2);
    fuzz::expect_only_mocapseg_errors([&] {
        constexpr int dimension = 4;
        mocapseg::Segmenter segmenter(options, dimension, fps);   // validates the options
        segmenter.reserve(frames);
        double frame[dimension];
        for (int f = 0; f < frames; ++f) {
            for (int d = 0; d < dimension; ++d) frame[d] = std::sin(0.01 * f * (d + 1)) + (f / 150 % 3 == d ? 1.0 : 0.0);
            segmenter.push(frame);
        }
        const mocapseg::Segmentation s = segmenter.finish();
        fuzz::check(!s.segments.empty() && s.segments.back().end_frame == frames, "segments that do not cover the frames");
        std::vector<mocapseg::Segmentation> batch(recordings, s);
        std::vector<mocapseg::Segmentation*> shared;
        for (mocapseg::Segmentation& r : batch) shared.push_back(&r);
        mocapseg::group_behaviours(shared, options.behaviours);
        for (const mocapseg::Segmentation& r : batch)
            for (std::size_t g = 0; g < r.segments.size(); ++g)
                fuzz::check(r.segments[g].behaviour >= 0, "a segment without a behaviour after grouping");
    });
}

// Feature joints, one byte each (an index into the default joints): a list that names one twice is
// refused as an option error, any other is accepted.
void check_joints(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::string>& known = mocapseg::default_joints();
    mocapseg::InputOptions input;
    input.joints.clear();
    for (std::size_t i = 0; i < std::min<std::size_t>(size, 5000); ++i) input.joints.push_back(known[data[i] % known.size()]);
    std::vector<std::string> sorted = input.joints;
    std::sort(sorted.begin(), sorted.end());
    const bool repeated = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
    bool refused = false;
    fuzz::expect_only_mocapseg_errors([&] {
        try {
            mocapseg::validate(input);
        } catch (const mocapseg::OptionError&) {
            refused = true;
            throw;
        }
    });
    fuzz::check(refused == (repeated || input.joints.empty()), "a joint list with repeats accepted, or one without refused");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::size_t input_count = 1 + (data[0] & 3);
    std::vector<std::string> paths;
    std::size_t at = 1;
    while (at < size && paths.size() < 12) {
        const auto* end = static_cast<const std::uint8_t*>(std::memchr(data + at, '\n', size - at));
        const std::size_t length = end ? static_cast<std::size_t>(end - (data + at)) : size - at;
        if (length == 0) {
            ++at;
            break;
        }
        std::string path(reinterpret_cast<const char*>(data + at), std::min<std::size_t>(length, 4096));
        if (path.find('\0') != std::string::npos) path.resize(path.find('\0'));   // a C path ends there
        paths.push_back(!path.empty() && path[0] == '/' ? path : (plan_folder() / path).string());
        at += length + (end ? 1 : 0);
    }
    const std::size_t split = std::min(input_count, paths.size());
    check_paths(std::vector<std::string>(paths.begin(), paths.begin() + static_cast<std::ptrdiff_t>(split)),
                std::vector<std::string>(paths.begin() + static_cast<std::ptrdiff_t>(split), paths.end()));
    if ((data[0] & 0x80) != 0 && at < size) check_options(data + at, size - at);
    return 0;
}
