// SPDX-License-Identifier: MIT
// The scene reader (FBX, glTF, GLB, Collada through Assimp) on bytes in memory: the first byte's
// low two bits choose the format Assimp is told the rest is in, and its next bit whether the motion
// is sampled at the keys' rate or resampled at 30 fps (which also takes uneven keys), at most 7,200
// frames of it (the reader's own limit, 24 hours, is no fuzzer's 10 s). The outcome is
// a motion with a consistent hierarchy, at least one frame and finite values, or a mocapseg::Error.
// Assimp itself is the system's, uninstrumented: see README.md for what this harness can find.
#include "fuzz_support.hpp"

#include <mocapseg/io/scene.hpp>

#include <cmath>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    static const char* const formats[] = {"fbx", "gltf", "glb", "dae"};
    const std::string format = formats[data[0] & 3];
    mocapseg::SceneOptions options;
    if (data[0] & 4) options.fps = 30.0;
    // Up to 24 hours of frames are read, minutes under the sanitizers: a minute at 120 fps here.
    options.max_frames = 7200;
    const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
    fuzz::expect_only_mocapseg_errors([&] {
        const mocapseg::BvhMotion motion = mocapseg::read_scene_motion_bytes(bytes, format, "fuzz." + format, options);
        const mocapseg::BvhHierarchy& h = motion.hierarchy;
        fuzz::check(h.joints.size() >= 2 && h.joints[0].parent == -1, "a skeleton of fewer than two joints, or no root");
        for (std::size_t j = 1; j < h.joints.size(); ++j)
            fuzz::check(h.joints[j].parent >= 0 && static_cast<std::size_t>(h.joints[j].parent) < j, "a parent after its child");
        fuzz::check(h.channel_count == 3 * static_cast<int>(h.joints.size()), "not three rotation channels per joint");
        fuzz::check(motion.values.rows() >= 1 && motion.values.cols() == h.channel_count, "no frames, or rows of the wrong length");
        fuzz::check(motion.frame_time > 0.0 && std::isfinite(motion.frame_time), "a frame time that is not positive");
        fuzz::check(motion.values.allFinite(), "a non-finite rotation angle");
    });
    return 0;
}
