# SPDX-License-Identifier: MIT
"""Makes the FBX and GLB seeds of fuzz-scene with Blender (bpy from PyPI, scripts/blender-venv.sh):
a two-bone armature turning over three frames at 30 fps, exported as an animator would. Each seed is
the file behind the harness's format byte (0 FBX, 2 GLB). The glTF and Collada seeds are written by
hand (corpus/scene/gltf-*.seed, dae-*.seed).

    build/blender-venv/bin/python fuzz/make_scene_seeds.py fuzz/corpus/scene
"""

import os
import sys
import tempfile

import bpy


def tiny_armature():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    armature = bpy.data.armatures.new("Rig")
    rig = bpy.data.objects.new("Rig", armature)
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    hips = armature.edit_bones.new("Hips")
    hips.head, hips.tail = (0, 0, 0), (0, 0, 1)
    spine = armature.edit_bones.new("Spine")
    spine.head, spine.tail, spine.parent = (0, 0, 1), (0, 0, 2), hips
    bpy.ops.object.mode_set(mode="POSE")
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end, scene.render.fps = 1, 3, 30
    for frame, angle in ((1, 0.0), (2, 0.3), (3, 0.6)):
        for name, axis in (("Hips", 2), ("Spine", 0)):
            bone = rig.pose.bones[name]
            bone.rotation_mode = "XYZ"
            euler = [0.0, 0.0, 0.0]
            euler[axis] = angle
            bone.rotation_euler = euler
            bone.keyframe_insert("rotation_euler", frame=frame)
    bpy.ops.object.mode_set(mode="OBJECT")


def seed(out_dir, name, format_byte, path):
    with open(path, "rb") as made, open(os.path.join(out_dir, name), "wb") as out:
        out.write(bytes([format_byte]) + made.read())


def main(out_dir):
    tiny_armature()
    with tempfile.TemporaryDirectory() as scratch:
        fbx, glb = os.path.join(scratch, "tiny.fbx"), os.path.join(scratch, "tiny.glb")
        bpy.ops.export_scene.fbx(filepath=fbx, object_types={"ARMATURE"}, add_leaf_bones=False, bake_anim=True,
                                 bake_anim_use_all_bones=True, bake_anim_use_nla_strips=False,
                                 bake_anim_use_all_actions=False, bake_anim_force_startend_keying=True,
                                 bake_anim_step=1.0, bake_anim_simplify_factor=0.0)
        bpy.ops.export_scene.gltf(filepath=glb, export_format="GLB", export_animations=True, export_force_sampling=True)
        seed(out_dir, "fbx-blender.seed", 0, fbx)
        seed(out_dir, "glb-blender.seed", 2, glb)
        seed(out_dir, "glb-blender-30fps.seed", 2 | 4, glb)


if __name__ == "__main__":
    main(sys.argv[1])
