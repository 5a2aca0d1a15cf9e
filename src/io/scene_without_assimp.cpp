// SPDX-License-Identifier: MIT
// The scene reader of a build without Assimp: it says how to get one.
#include "mocapseg/io/scene.hpp"

#include "mocapseg/error.hpp"

namespace mocapseg {
namespace {

[[noreturn]] void unavailable(const std::string& path) {
    throw Error(path, "this mocapseg was built without Assimp, which reads FBX, glTF and Collada: install libassimp-dev "
                      "and build with -DMOCAPSEG_WITH_ASSIMP=ON, or convert the file to BVH");
}

}  // namespace

bool scene_reader_available() { return false; }

std::vector<SceneAnimation> read_scene(const std::string& path) { unavailable(path); }

BvhMotion read_scene_motion(const std::string& path, const SceneOptions&) { unavailable(path); }

BvhMotion read_scene_motion_bytes(const std::string&, const std::string&, const std::string& name, const SceneOptions&) {
    unavailable(name);
}

}  // namespace mocapseg
