// SPDX-License-Identifier: MIT
#pragma once
// Reader for the files animators exchange -- FBX, glTF/GLB, Collada (.dae, .zae) and the other formats
// with node animation the Open Asset Import Library imports (.x, .md5anim, .smd, .b3d, .ms3d, .iqm,
// .ogex, .lws; see mocapseg/io/motion_format.hpp) -- as BVH-like motion: one joint per animated
// node, each joint's rotation sampled at the animation's frame rate, handed on to the same joint maps
// and features as a BVH file.
//
//   for (const mocapseg::SceneAnimation& a : mocapseg::read_scene("walk.fbx"))
//       std::cout << a.index << " " << a.name << " " << a.duration << " s\n";
//   mocapseg::BvhMotion motion = mocapseg::read_scene_motion("walk.fbx", {"Take 001", 0.0});
//   // motion.hierarchy: joints named as the file's nodes ("mixamorig:LeftArm"), 3 rotation channels
//   // each (Zrotation Xrotation Yrotation, degrees); motion.values: frames x channels
//
// What is read. Of the chosen animation (option 'animation': its name or index; by default the only
// one), the rotation keys of each node: the keys at their times, slerp between them (Assimp's rotation
// keys are quaternions, interpolated spherically), before the first key and after the last as the
// channel's pre/post state says (the node's own rotation by default). Position and scaling keys, meshes,
// cameras and morph targets are not read. The frame rate is the keys' own (the animation's uniform key
// interval); option 'fps' samples at another rate instead, which also reads animations whose keys are
// not uniform. The skeleton is every node an animation channel rotates, with the nodes between them.
//
// The rest pose. Each joint's feature is its rotation relative to its rest pose, rest^-1 * local(t),
// expressed in the skeleton's frame: conjugated by the joint's rest orientation G relative to the node
// above the skeleton, q = G (rest^-1 local) G^-1. Where a mesh is skinned to the joint, its rest pose
// is the skin's bind pose (Assimp's aiBone offset matrices: FBX clusters, glTF inverse bind
// matrices, Collada skins), whatever pose the file stores as the node's own transform; else that
// transform, which is all such a file says of its rest.
//
// Why units and axes cannot change a cut.
// - Units are lengths: a scale (FBX's centimetres, glTF's metres) changes translations and scale
//   factors, and only the rotation part of each transform is read.
// - An axis convention (Y-up, Z-up, a left-handed source) is a fixed rotation C of the whole scene.
//   Exporters put it above the skeleton (in the armature or root node), and there it cancels: G is
//   taken from the node above the skeleton down, so C is in neither G nor the joints' local
//   rotations. (A tool that bakes C into the skeleton's root joint instead gives q' = C q C^-1: each
//   rotation's angle, the feature w, is unchanged and its axis turned by C, so distances between
//   poses are kept, but the cut placement's per-component scaling may then move a cut by a frame.)
// So the same motion exported in cm/Y-up and m/Z-up gives the same features to rounding, hence the
// same cuts. Without a skin, what "rest" is depends on the exporter: a glTF node's transform is its
// rest pose, so a glTF made from a BVH reads as that BVH's rotations (q = R for a BVH joint R, whose
// rest pose is aligned with its parent; to 5e-5, glTF's float precision); Blender writes an FBX
// bone's transform as the pose of the frame it exported at (its first, unless the scene was at
// another), so an FBX of an armature alone reads as rotations from that pose, P^-1 local instead of
// rest^-1 local. That multiplies each joint's rotations by one constant rotation A = P^-1 rest, which
// keeps every distance between two frames' quaternions but not the sign that makes w >= 0 nor the
// cut placement's per-feature scaling: such files' cuts fell within a frame of the BVH's on all four
// development recordings. With a skinned mesh the same FBX reads as the BVH's rotations (in Blender's
// Z-up armature axes, Q R Q^-1 for its quarter turn Q) to 3e-5 degrees, exported at the first frame
// or the last (tools/blender/test_scene_files.py checks these).
//
// Bounds. Assimp loads a whole scene before anything can be sampled. Measured (Assimp 5.2, Blender 5.0
// exports of the 31-joint CMU skeleton, peak resident memory of mocapseg-cli segmenting the file,
// 0.64 and 2.54 minute takes): FBX 13 MiB of file and 62 MB of memory per minute of 120 fps motion
// (plus 15 MB), GLB 9 MiB and 30 MB per minute: memory is about 5 times the file's size. A file
// larger than max_scene_file_bytes (512 MiB: some 39 minutes of such FBX, 2.7 GB of memory) is
// refused before loading. Assimp imports on a thread of its own: one still running after
// max_scene_import_seconds fails the file (Assimp cannot be interrupted, so the import is asked to
// stop at its next progress report and otherwise runs on, detached, until it ends or the program
// does). An animation longer than max_scene_frames (or SceneOptions::max_frames) at the sampling
// rate is refused, and so are keys more than 1e6 a second apart (option 'fps''s bound). Each is one
// mocapseg::Error naming the file, so a batch fails that file alone and goes on.
#include "mocapseg/io/bvh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace mocapseg {

/// Files larger than this are refused before Assimp loads them (see Bounds above).
constexpr std::uintmax_t max_scene_file_bytes = std::uintmax_t{512} << 20;
/// Imports running longer than this (seconds) fail; the import, asked to stop, runs on detached.
constexpr double max_scene_import_seconds = 120.0;
/// Keys closer than 1 / this (seconds) give no frame rate: the bound of option 'fps' (1e6 frames per second).
constexpr double max_scene_key_rate = 1e6;
/// Animations longer than this many frames at the sampling rate are refused (24 hours at 120 fps).
constexpr long max_scene_frames = 24L * 3600 * 120;

/// One animation of a scene, as read_scene() lists them.
struct SceneAnimation {
    int index = 0;
    std::string name;
    double duration = 0.0;       // seconds, from the first key to the last
    int channels = 0;            // nodes the animation moves
    long keys = 0;               // rotation keys of the channel with the most
    double key_rate = 0.0;       // keys per second when the keys are uniform, else 0
};

/// What to read of a scene: option 'animation' (a name, or an index into read_scene(); empty: the
/// only one) and option 'fps' (> 0: sample at this rate instead of the keys' own).
struct SceneOptions {
    std::string animation;
    double fps = 0.0;
    double import_seconds = max_scene_import_seconds;   // how long Assimp may take to import the file
    long max_frames = max_scene_frames;                 // longer animations are refused (1 .. max_scene_frames)
};

/// True when this build reads scenes (MOCAPSEG_WITH_ASSIMP); otherwise the functions below throw
/// mocapseg::Error saying how to build with Assimp.
bool scene_reader_available();

/// The scene's animations. Throws mocapseg::Error naming the file for a file Assimp cannot read.
std::vector<SceneAnimation> read_scene(const std::string& path);

/// The chosen animation sampled as BVH motion. Throws mocapseg::OptionError listing the animations
/// when option 'animation' is needed or names none; mocapseg::Error for a scene without animation,
/// without a skeleton, with non-uniform keys (and no 'fps'), with joints animated only by
/// translation, or a file that is corrupt, truncated or too large.
BvhMotion read_scene_motion(const std::string& path, const SceneOptions& options = {});

/// As read_scene_motion(), for a scene held in memory: `bytes` in `format` ("fbx", "gltf", "glb" or
/// "dae"; anything else is an OptionError), `name` naming it in errors. A glTF read from memory has
/// only the buffers it embeds (data: URIs, or GLB's own).
BvhMotion read_scene_motion_bytes(const std::string& bytes, const std::string& format, const std::string& name,
                                  const SceneOptions& options = {});

}  // namespace mocapseg
