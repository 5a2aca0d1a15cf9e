// SPDX-License-Identifier: MIT
#include "mocapseg/features/convert.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/io/bvh_export.hpp"
#include "mocapseg/io/motion_format.hpp"
#include "mocapseg/io/scene.hpp"
#include "detail/paths.hpp"

namespace mocapseg {

std::string convert_to_bvh(const std::string& path, const InputOptions& input) {
    const std::optional<MotionFormat> format = motion_format(path);
    if (format != MotionFormat::scene && !input.animation.empty())
        throw OptionError(path, "option 'animation' chooses a scene's animation (FBX, glTF, Collada), and this file has one motion");
    if (format == MotionFormat::amc) {
        const Skeleton skeleton = read_asf(input.asf.empty() ? find_skeleton(path) : input.asf);
        return amc_as_bvh_text(skeleton, read_amc(path, skeleton), input.fps > 0.0 ? input.fps : 120.0);
    }
    if (format == MotionFormat::scene) return bvh_text(read_scene_motion(path, {input.animation, input.fps}));
    if (format == MotionFormat::bvh) throw Error(path, "is a BVH file already: nothing to convert");
    throw Error(path, "unknown motion file type '" + detail::lowercase_extension(path) +
                          "': expected .amc, .fbx, .gltf, .glb or .dae to convert to BVH");
}

}  // namespace mocapseg
