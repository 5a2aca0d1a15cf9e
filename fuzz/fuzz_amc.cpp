// SPDX-License-Identifier: MIT
// AMC reader against a fixed valid skeleton (data/sample.asf, read once): any bytes either stream
// into well-formed frames, the same ones read_amc loads, or fail with mocapseg::Error.
#include "fuzz_support.hpp"

#include <mocapseg/io/amc.hpp>
#include <mocapseg/io/asf.hpp>

#include <cmath>
#include <vector>

namespace {

const mocapseg::Skeleton& skeleton() {
    static const mocapseg::Skeleton sample = mocapseg::read_asf(MOCAPSEG_SAMPLE_ASF);
    return sample;
}

// Frames as the streaming reader delivers them, checked one by one.
std::vector<mocapseg::AmcFrame> stream(const std::string& path) {
    using fuzz::check;
    mocapseg::AmcReader reader(path, skeleton());
    std::vector<mocapseg::AmcFrame> frames;
    mocapseg::AmcFrame frame;
    while (reader.next(frame)) {
        check(frame.offsets.size() == skeleton().bones.size() + 1 &&
                  frame.offsets.back() == static_cast<int>(frame.values.size()),
              "frame offsets do not match the skeleton");
        for (const double value : frame.values) check(std::isfinite(value), "a non-finite value in a frame");
        check(frames.empty() || frame.number == frames.back().number + 1, "frame numbers that do not step by one");
        check(!reader.bones_present().empty(), "a frame without bones");
        frames.push_back(frame);
    }
    return frames;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    skeleton();
    const fuzz::MemoryFile file(data, size);
    fuzz::expect_only_mocapseg_errors([&] {
        const std::vector<mocapseg::AmcFrame> frames = stream(file.path());
        // The whole-file reader must load exactly what streaming delivered.
        const mocapseg::AmcMotion motion = mocapseg::read_amc(file.path(), skeleton());
        fuzz::check(motion.values.rows() == static_cast<Eigen::Index>(frames.size()), "read_amc and AmcReader disagree on frames");
        for (std::size_t f = 0; f < frames.size(); ++f) {
            fuzz::check(motion.frame_numbers[f] == frames[f].number, "read_amc and AmcReader disagree on a frame number");
            for (std::size_t v = 0; v < frames[f].values.size(); ++v)
                fuzz::check(motion.values(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(v)) == frames[f].values[v],
                            "read_amc and AmcReader disagree on a value");
        }
    });
    return 0;
}
