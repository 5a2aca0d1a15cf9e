# SPDX-License-Identifier: MIT
"""Scenes (FBX, glTF, Collada) and AMC -> BVH from Python: read_scene, read(animation=), convert."""
import base64
import json
import math
import struct

import numpy as np
import pytest

import mocapseg
from conftest import SAMPLE


def quarter_turns_gltf(path, animations):
    """A glTF file: Armature > Hips > Spine; each animation (name, seconds) turns Hips about z by 90
    degrees over its length, keyed at 0 and the end."""
    buffer, accessors, views, anims = b"", [], [], []

    def accessor(values, count, kind, extra=None):
        nonlocal buffer
        views.append({"buffer": 0, "byteOffset": len(buffer), "byteLength": 4 * len(values)})
        buffer += struct.pack(f"<{len(values)}f", *values)
        accessors.append({"bufferView": len(views) - 1, "componentType": 5126, "count": count, "type": kind, **(extra or {})})
        return len(accessors) - 1

    s = math.sin(math.pi / 4)
    for name, seconds in animations:
        times = accessor([0.0, seconds], 2, "SCALAR", {"min": [0.0], "max": [seconds]})
        hips = accessor([0, 0, 0, 1, 0, 0, s, s], 2, "VEC4")
        spine = accessor([0, 0, 0, 1, 0, 0, 0, 1], 2, "VEC4")
        anims.append({"name": name,
                      "samplers": [{"input": times, "output": hips}, {"input": times, "output": spine}],
                      "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}},
                                   {"sampler": 1, "target": {"node": 2, "path": "rotation"}}]})
    gltf = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"name": "Armature", "children": [1]}, {"name": "Hips", "children": [2]}, {"name": "Spine"}],
            "buffers": [{"byteLength": len(buffer),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()}],
            "bufferViews": views, "accessors": accessors, "animations": anims}
    path.write_text(json.dumps(gltf))
    return path


def test_read_scene_lists_the_animations(tmp_path):
    path = quarter_turns_gltf(tmp_path / "two.gltf", [("walk", 1.0), ("run", 2.0)])
    listed = mocapseg.read_scene(path)
    assert [(a["index"], a["name"], a["keys"], a["channels"]) for a in listed] == [(0, "walk", 2, 2), (1, "run", 2, 2)]
    assert [a["duration"] for a in listed] == pytest.approx([1.0, 2.0])


def test_read_needs_a_choice_among_animations_and_takes_a_name_or_index(tmp_path):
    path = quarter_turns_gltf(tmp_path / "two.gltf", [("walk", 1.0), ("run", 2.0)])
    with pytest.raises(mocapseg.Error) as error:
        mocapseg.read(path, joints=["lowerback"])
    assert "option 'animation'" in error.value.message and "1 'run'" in error.value.message
    assert error.value.file == str(path)
    # Which joints the rig has decides the map: these two are no rig of the built-in maps.
    with pytest.raises(mocapseg.Error, match="joint map"):
        mocapseg.read(path, animation="run")
    with pytest.raises(mocapseg.Error, match="no animation 'jump'"):
        mocapseg.read(path, animation="jump")


def test_an_animation_not_chosen_or_none_of_the_files_raises_what_a_bad_option_value_raises(tmp_path):
    path = quarter_turns_gltf(tmp_path / "two.gltf", [("walk", 1.0), ("run", 2.0)])
    raised = []
    for call in (lambda: mocapseg.read(path), lambda: mocapseg.read(path, animation=5),
                 lambda: mocapseg.segment(path, animation="jump"), lambda: mocapseg.segment(SAMPLE, method="spectral")):
        with pytest.raises(ValueError) as caught:
            call()
        raised.append(type(caught.value))
    assert raised == [mocapseg.Error] * 4


def test_a_scene_reads_through_a_joint_map(tmp_path):
    path = quarter_turns_gltf(tmp_path / "one.gltf", [("walk", 1.0)])
    joint_map = tmp_path / "rig.map"
    joint_map.write_text("lowerback Hips\nupperback Spine\n")
    motion = mocapseg.read(path, joint_map=joint_map, joints=["lowerback", "upperback"], fps=4)
    assert motion.fps == 4.0
    assert motion.features.shape == (5, 8)
    # Hips turns about z at a constant rate: a quarter turn at the end, an eighth halfway.
    half = math.pi / 8
    assert motion.features[2, :4] == pytest.approx([math.cos(half), 0, 0, math.sin(half)], abs=1e-6)
    assert motion.features[:, 4:] == pytest.approx(np.tile([1.0, 0, 0, 0], (5, 1)), abs=1e-6)


def test_convert_writes_a_bvh_that_reads_as_the_amc(tmp_path):
    out = tmp_path / "sample.bvh"
    mocapseg.convert(SAMPLE, out)
    amc, bvh = mocapseg.read(SAMPLE), mocapseg.read(out)
    assert bvh.features.shape == amc.features.shape
    assert np.abs(bvh.features - amc.features).max() < 1e-6
    with pytest.raises(mocapseg.Error, match="to='bvh'"):
        mocapseg.convert(SAMPLE, tmp_path / "x.fbx", to="fbx")
    with pytest.raises(mocapseg.Error, match="nothing to convert"):
        mocapseg.convert(out, tmp_path / "again.bvh")
    assert not (tmp_path / "again.bvh").exists()
