# SPDX-License-Identifier: MIT
"""Makes FBX and glTF files from BVH files with Blender (the `bpy` module from PyPI), as an animator
would: import the BVH, export the armature's animation. The test files of the scene reader
(test_scene_files.py) are made this way, in the build tree; nothing made here is committed.

    python make_scene_files.py OUT_DIR take.bvh [take2.bvh ...]

For each take.bvh it writes, into OUT_DIR:
    take.cmu.fbx       the BVH's joint names, FBX in centimetres, Y up (Blender's FBX defaults)
    take.cmu.glb       the same as binary glTF (metres, Y up)
    take.zup.fbx       the same motion as FBX in metres, Z up
    take.mixamo.fbx    the joints renamed to a Mixamo rig ("mixamorig:Hips", "mixamorig:LeftArm", ...)
    take.mixamo.gltf   the same as glTF with its .bin beside it
    take.30fps.fbx     every 4th frame of the 120 fps take (Blender's bake step 4): a 30 fps FBX
Every frame is baked as a key (no key reduction), so the files have the BVH's own frames.

    python make_scene_files.py --skinned OUT_DIR pose.bvh

writes the files of the rest-pose test instead: the armature alone as pose.bare.fbx, and with a mesh
skinned to every bone (which records the rest pose as each bone's bind pose) as pose.skin.fbx,
pose.skin-last.fbx (exported with the scene at its last frame instead of its first) and pose.skin.glb.
"""

import os
import sys

import bpy
from mathutils import Vector

from rig_names import MIXAMO

def import_bvh(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, frame_start=1, use_fps_scale=False,
                            update_scene_fps=True, update_scene_duration=True, rotate_mode="NATIVE",
                            axis_forward="-Z", axis_up="Y")
    armature = next(o for o in bpy.context.scene.objects if o.type == "ARMATURE")
    bpy.context.view_layer.objects.active = armature
    armature.select_set(True)
    return armature


def export_fbx(path, step=1.0, axis_up="Y", axis_forward="-Z", unit_scale=True, object_types=frozenset({"ARMATURE"})):
    bpy.ops.export_scene.fbx(filepath=path, object_types=set(object_types), add_leaf_bones=False, bake_anim=True,
                             bake_anim_use_all_bones=True, bake_anim_use_nla_strips=False,
                             bake_anim_use_all_actions=False, bake_anim_force_startend_keying=True,
                             bake_anim_step=step, bake_anim_simplify_factor=0.0, apply_unit_scale=unit_scale,
                             axis_up=axis_up, axis_forward=axis_forward)


def export_gltf(path, fmt):
    bpy.ops.export_scene.gltf(filepath=path, export_format=fmt, export_animations=True, export_force_sampling=True,
                              export_optimize_animation_size=False, export_frame_step=1, export_yup=True)


def rename_to_mixamo(armature):
    for bone in armature.data.bones:
        bone.name = "mixamorig:" + MIXAMO.get(bone.name, bone.name)


def add_skinned_mesh(armature):
    """A mesh with one small triangle at each bone's head, weighted wholly to that bone."""
    bones = list(armature.data.bones)
    vertices, faces = [], []
    for bone in bones:
        head = armature.matrix_world @ bone.head_local
        faces.append((len(vertices), len(vertices) + 1, len(vertices) + 2))
        vertices += [head, head + Vector((0.01, 0, 0)), head + Vector((0, 0, 0.01))]
    mesh = bpy.data.meshes.new("Body")
    mesh.from_pydata(vertices, [], faces)
    body = bpy.data.objects.new("Body", mesh)
    bpy.context.scene.collection.objects.link(body)
    for i, bone in enumerate(bones):
        body.vertex_groups.new(name=bone.name).add([3 * i, 3 * i + 1, 3 * i + 2], 1.0, "REPLACE")
    body.parent = armature
    body.modifiers.new("Armature", "ARMATURE").object = armature


def make_skinned(out_dir, bvh):
    stem = os.path.join(out_dir, os.path.splitext(os.path.basename(bvh))[0])
    armature = import_bvh(bvh)
    scene = bpy.context.scene
    # The import lengthens the scene to a take longer than its 250 frames, and never shortens it.
    start, end = armature.animation_data.action.frame_range
    scene.frame_start, scene.frame_end = int(start), int(end)
    scene.frame_set(scene.frame_start)
    export_fbx(stem + ".bare.fbx")
    add_skinned_mesh(armature)
    export_fbx(stem + ".skin.fbx", object_types={"ARMATURE", "MESH"})
    export_gltf(stem + ".skin.glb", "GLB")
    scene.frame_set(scene.frame_end)
    export_fbx(stem + ".skin-last.fbx", object_types={"ARMATURE", "MESH"})


def make(out_dir, bvh):
    stem = os.path.join(out_dir, os.path.splitext(os.path.basename(bvh))[0])
    armature = import_bvh(bvh)
    export_fbx(stem + ".cmu.fbx")
    export_gltf(stem + ".cmu.glb", "GLB")
    export_fbx(stem + ".zup.fbx", axis_up="Z", axis_forward="Y", unit_scale=False)
    export_fbx(stem + ".30fps.fbx", step=4.0)
    rename_to_mixamo(armature)
    export_fbx(stem + ".mixamo.fbx")
    export_gltf(stem + ".mixamo.gltf", "GLTF_SEPARATE")


def main(argv):
    if len(argv) == 4 and argv[1] == "--skinned":
        os.makedirs(argv[2], exist_ok=True)
        make_skinned(argv[2], argv[3])
        return
    if len(argv) < 3:
        sys.exit("usage: make_scene_files.py OUT_DIR take.bvh [take2.bvh ...] | --skinned OUT_DIR pose.bvh")
    os.makedirs(argv[1], exist_ok=True)
    for bvh in argv[2:]:
        make(argv[1], bvh)


if __name__ == "__main__":
    main(sys.argv)
