# SPDX-License-Identifier: MIT
"""FBX and glTF files made by Blender from the four development recordings give the cuts of the BVH
they were made from.

Each recording goes AMC -> BVH (mocapseg-cli convert) -> Blender (bpy from PyPI: import the BVH,
export FBX and glTF, with the BVH's names and renamed to a Mixamo rig, in cm/Y-up and m/Z-up, and a
30 fps bake; see make_scene_files.py). mocapseg-cli must then cut each file where it cuts the BVH,
within one frame (at 30 fps: where it cuts the BVH's every 4th frame, which is what Blender bakes).

    MOCAPSEG_CLI=build/apps/mocapseg-cli MOCAPSEG_SCENE_DIR=build/scene-files \\
        python3 -m pytest -q -rs tools/blender/test_scene_files.py

The files are made in MOCAPSEG_SCENE_DIR (ctest: <build>/scene-files), never in the source tree, and
kept there while the BVH and the script that made them are unchanged. Blender comes from
scripts/blender-venv.sh (MOCAPSEG_BLENDER_PYTHON names another Python with bpy); where it cannot be
installed, or the recordings (../shared/data) are absent, the tests skip and say why.
"""

import json
import math
import os
import pathlib
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from rig_names import FEATURE_JOINTS, MIXAMO  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
DATA = pathlib.Path(os.environ.get("MOCAPSEG_SHARED_DATA", ROOT.parent / "shared" / "data"))
RECORDINGS = {"86_01": "cmu86", "86_09": "cmu86", "13_29": "cmu-exercise", "14_14": "cmu-exercise"}
# Variant -> how its frames relate to the BVH's: 1 = every frame, 4 = every 4th (the 30 fps bake).
VARIANTS = {"cmu.fbx": 1, "cmu.glb": 1, "zup.fbx": 1, "mixamo.fbx": 1, "mixamo.gltf": 1, "30fps.fbx": 4}
# A Mixamo rig has one neck bone, which the built-in Mixamo map reads for both neck joints; the BVH
# is read with the same choice (this joint map) for the cuts the Mixamo files must give.
ONE_NECK = {joint: "lowerneck" if joint == "upperneck" else joint for joint in FEATURE_JOINTS}
# The renamed rig keeps the second neck bone as "mixamorig:upperneck": this map reads all 14 joints.
MIXAMO_FULL = {joint: "mixamorig:" + MIXAMO.get(joint, joint) for joint in FEATURE_JOINTS}


def joint_map(path, pairs):
    path.write_text("".join(f"{feature} {joint}\n" for feature, joint in pairs.items()))
    return str(path)


def cli():
    path = os.environ.get("MOCAPSEG_CLI")
    if not path:
        pytest.skip("MOCAPSEG_CLI is not set (ctest sets it to the built mocapseg-cli)")
    return path


def scene_dir():
    return pathlib.Path(os.environ.get("MOCAPSEG_SCENE_DIR", ROOT / "build" / "scene-files"))


def blender_python():
    """A Python that imports bpy, or a skip saying why there is none."""
    if os.environ.get("MOCAPSEG_BLENDER_PYTHON"):
        return os.environ["MOCAPSEG_BLENDER_PYTHON"]
    venv = scene_dir().parent / "blender-venv"
    made = subprocess.run(["bash", str(ROOT / "scripts" / "blender-venv.sh"), str(venv)], capture_output=True, text=True)
    if made.returncode != 0:
        reason = (made.stderr.strip().splitlines() or ["no reason given"])[-1]
        pytest.skip(f"Blender (bpy from PyPI) is not installable here, so no FBX/glTF files can be made: {reason}")
    return str(venv / "bin" / "python")


def up_to_date(made, sources):
    return made.exists() and all(made.stat().st_mtime >= s.stat().st_mtime for s in sources)


def every_fourth_frame(bvh, out):
    """The BVH with every 4th frame from the first, at 4 times the frame time: Blender's step-4 bake."""
    lines = bvh.read_text().splitlines()
    motion = lines.index("MOTION")
    frames = [line for line in lines[motion + 3:] if line.strip()][::4]
    frame_time = float(lines[motion + 2].split()[2]) * 4
    out.write_text("\n".join(lines[:motion] + ["MOTION", f"Frames: {len(frames)}", f"Frame Time: {frame_time!r}"] + frames) + "\n")


@pytest.fixture(scope="session")
def scene_files():
    """name -> folder with name.bvh, name.30fps.bvh and the Blender exports of every variant."""
    tool = cli()
    missing = [n for n, d in RECORDINGS.items() if not (DATA / d / f"{n}.amc").exists()]
    if missing:
        pytest.skip(f"development recordings {missing} not found in {DATA} (set MOCAPSEG_SHARED_DATA)")
    out = scene_dir()
    out.mkdir(parents=True, exist_ok=True)
    stale = []
    for name, folder in RECORDINGS.items():
        amc, bvh = DATA / folder / f"{name}.amc", out / f"{name}.bvh"
        if not up_to_date(bvh, [amc, pathlib.Path(tool)]):
            # A rebuilt CLI that writes the same BVH leaves it, and so the Blender files, as they are.
            fresh = out / f"{name}.new.bvh"
            subprocess.run([tool, "convert", "--to", "bvh", str(amc), "-o", str(fresh)], check=True)
            if bvh.exists() and bvh.read_bytes() == fresh.read_bytes():
                fresh.unlink()
            else:
                fresh.replace(bvh)
        if not up_to_date(out / f"{name}.30fps.bvh", [bvh]):
            every_fourth_frame(bvh, out / f"{name}.30fps.bvh")
        sources = [bvh, HERE / "make_scene_files.py"]
        if not all(up_to_date(out / f"{name}.{variant}", sources) for variant in VARIANTS):
            stale.append(str(bvh))
    if stale:
        python = blender_python()
        # Two Blender processes, one per core, each making the files of half the recordings.
        halves = [stale[0::2], stale[1::2]]
        runs = [subprocess.Popen([python, str(HERE / "make_scene_files.py"), str(out), *half],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) for half in halves if half]
        for run in runs:
            log = run.communicate()[0]
            assert run.returncode == 0, f"Blender failed making the scene files:\n{log[-3000:]}"
    return out


def cuts(path, *args):
    run = subprocess.run([cli(), *args, str(path)], capture_output=True, text=True)
    assert run.returncode == 0, f"mocapseg-cli {path}: {run.stderr.strip()}"
    return [cut["frame"] for cut in json.loads(run.stdout)["cuts"]]


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("name", RECORDINGS)
def test_blender_export_gives_the_bvh_cuts(scene_files, name, variant):
    reference = scene_files / (f"{name}.30fps.bvh" if VARIANTS[variant] == 4 else f"{name}.bvh")
    one_neck = joint_map(scene_files / "one-neck.map", ONE_NECK)
    expected = cuts(reference, "--joint-map", one_neck) if variant.startswith("mixamo") else cuts(reference)
    got = cuts(scene_files / f"{name}.{variant}")
    assert len(got) == len(expected), f"{name}.{variant}: cuts {got}, the BVH's {expected}"
    assert max((abs(a - b) for a, b in zip(got, expected)), default=0) <= 1, f"{name}.{variant}: cuts {got}, the BVH's {expected}"


@pytest.mark.parametrize("name", RECORDINGS)
def test_a_joint_map_file_reads_a_mixamo_rig_as_the_full_skeleton(scene_files, name):
    rig = joint_map(scene_files / "mixamo-full.map", MIXAMO_FULL)
    expected = cuts(scene_files / f"{name}.bvh")
    got = cuts(scene_files / f"{name}.mixamo.gltf", "--joint-map", rig)
    assert len(got) == len(expected) and max((abs(a - b) for a, b in zip(got, expected)), default=0) <= 1, (got, expected)


@pytest.mark.parametrize("name", RECORDINGS)
def test_units_and_axes_do_not_change_a_cut(scene_files, name):
    # The same motion as FBX in centimetres with Y up and in metres with Z up.
    assert cuts(scene_files / f"{name}.cmu.fbx") == cuts(scene_files / f"{name}.zup.fbx")


def test_gltf_joint_rotations_are_the_bvh_rotations(scene_files):
    """Rotations in the armature's frame are the BVH's own, to the float precision glTF stores."""
    sys.path.insert(0, os.environ.get("MOCAPSEG_PYTHON_PACKAGE", str(ROOT / "build" / "python")))
    mocapseg = pytest.importorskip("mocapseg", reason="the mocapseg package is not built (MOCAPSEG_BUILD_PYTHON)")
    import numpy as np

    bvh = mocapseg.read(scene_files / "86_01.bvh").features
    gltf = mocapseg.read(scene_files / "86_01.cmu.glb").features
    assert gltf.shape == bvh.shape
    # glTF keeps 32-bit floats (7 digits); the features' rows are unit quaternions.
    assert np.abs(gltf - bvh).max() < 1e-4


def test_scene_lists_its_animation(scene_files):
    sys.path.insert(0, os.environ.get("MOCAPSEG_PYTHON_PACKAGE", str(ROOT / "build" / "python")))
    mocapseg = pytest.importorskip("mocapseg", reason="the mocapseg package is not built (MOCAPSEG_BUILD_PYTHON)")
    [animation] = mocapseg.read_scene(scene_files / "86_01.cmu.glb")
    frames = next(int(line.split()[1]) for line in (scene_files / "86_01.bvh").read_text().splitlines()
                  if line.startswith("Frames:"))
    assert animation["index"] == 0
    assert animation["key_rate"] == 120.0
    assert animation["keys"] == frames
    assert abs(animation["duration"] - (frames - 1) / 120) < 1e-3


# A hand-made BVH whose first frame is far from its rest pose (channels 0): Blender's FBX export
# writes each bone's node transform as the pose of the frame it exports at, so only a skin's bind
# pose still says where the rest pose is.
POSE_JOINTS = ["Hips", "Spine", "Neck", "Head", "LeftLeg"]
POSE_FRAMES = [  # Hips (x y z, then z x y degrees), then z x y degrees for each other joint
    [0, 90, 0, 30, -20, 45, 50, -30, 20, -40, 25, 10, 15, 60, -35, 70, 10, -25],
    [1, 90, 0, 20, -10, 30, 35, -20, 10, -30, 15, 5, 5, 45, -20, 50, 5, -10],
    [2, 91, 0, 10, 0, 15, 20, -10, 0, -20, 5, 0, -5, 30, -5, 30, 0, 5],
    [3, 91, 0, 0, 10, 0, 5, 0, -10, -10, -5, -5, -15, 15, 10, 10, -5, 20],
    [4, 90, 0, -10, 20, -15, -10, 10, -20, 0, -15, -10, -25, 0, 25, -10, -10, 35],
]


def pose_bvh(path):
    joint = "  CHANNELS 3 Zrotation Xrotation Yrotation\n"
    text = ("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
            "  JOINT Spine\n  {\n    OFFSET 0 10 0\n  " + joint +
            "    JOINT Neck\n    {\n      OFFSET 0 10 2\n    " + joint +
            "      JOINT Head\n      {\n        OFFSET 0 5 0\n      " + joint +
            "        End Site\n        {\n          OFFSET 0 5 0\n        }\n      }\n    }\n  }\n"
            "  JOINT LeftLeg\n  {\n    OFFSET 5 -2 0\n  " + joint +
            "    End Site\n    {\n      OFFSET 0 -20 0\n    }\n  }\n}\n"
            f"MOTION\nFrames: {len(POSE_FRAMES)}\nFrame Time: 0.04\n" +
            "".join(" ".join(str(v) for v in frame) + "\n" for frame in POSE_FRAMES))
    path.write_text(text)


def quaternion_product(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def bvh_rotations(path):
    """{joint: [quaternion (w, x, y, z) of each frame]} of a BVH file, from its rotation channels
    (listed outermost first, as BVH applies them)."""
    lines = path.read_text().split("\n")
    joints, order = [], []
    for line in lines[:lines.index("MOTION")]:
        words = line.split()
        if words and words[0] in ("ROOT", "JOINT"):
            joints.append(words[1])
        elif words and words[0] == "CHANNELS":
            order += [(joints[-1], channel) for channel in words[2:]]
    frames = [[float(v) for v in line.split()] for line in lines[lines.index("MOTION") + 3:] if line.strip()]
    rotations = {name: [] for name in joints}
    for values in frames:
        q = {name: (1.0, 0.0, 0.0, 0.0) for name in joints}
        for (name, channel), value in zip(order, values):
            if channel.endswith("rotation"):
                half = math.radians(value) / 2
                axis = [0.0, 0.0, 0.0]
                axis["XYZ".index(channel[0])] = math.sin(half)
                q[name] = quaternion_product(q[name], (math.cos(half), *axis))
        for name in joints:
            rotations[name].append(q[name])
    return rotations


def angle_between(a, b):
    return 2 * math.acos(min(1.0, abs(sum(x * y for x, y in zip(a, b)))))


@pytest.fixture(scope="session")
def pose_files():
    """Folder with pose.bvh and Blender's exports of it (make_scene_files.py --skinned)."""
    tool = cli()
    out = scene_dir() / "rest-pose"
    out.mkdir(parents=True, exist_ok=True)
    bvh = out / "pose.bvh"
    pose_bvh(bvh)
    made = subprocess.run([blender_python(), str(HERE / "make_scene_files.py"), "--skinned", str(out), str(bvh)],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert made.returncode == 0, f"Blender failed making the rest-pose files:\n{made.stdout[-3000:]}"
    for variant in ("bare.fbx", "skin.fbx", "skin-last.fbx", "skin.glb"):
        run = subprocess.run([tool, "convert", "--to", "bvh", str(out / f"pose.{variant}"), "-o", str(out / f"pose.{variant}.bvh")],
                             capture_output=True, text=True)
        assert run.returncode == 0, f"mocapseg-cli convert pose.{variant}: {run.stderr.strip()}"
    return out


# Blender imports a BVH's Y-up motion into its Z-up armature space (a quarter turn about x); glTF
# export turns the armature back to Y up, FBX export puts the turn in the armature's node, above
# the skeleton, so an FBX's joints read as the BVH's rotations in Z-up axes: Q R Q^-1.
Z_UP = (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0)


def in_z_up(q):
    return quaternion_product(quaternion_product(Z_UP, q), (Z_UP[0], -Z_UP[1], 0.0, 0.0))


@pytest.mark.parametrize("variant", ["skin.fbx", "skin-last.fbx", "skin.glb"])
def test_a_skinned_scene_reads_rotations_from_the_rest_pose_not_the_stored_pose(pose_files, variant):
    truth = bvh_rotations(pose_files / "pose.bvh")
    if variant.endswith(".fbx"):
        truth = {joint: [in_z_up(q) for q in frames] for joint, frames in truth.items()}
    got = bvh_rotations(pose_files / f"pose.{variant}.bvh")
    assert len(got["Spine"]) == len(POSE_FRAMES)
    worst = max(angle_between(a, b) for joint in POSE_JOINTS for a, b in zip(truth[joint], got[joint]))
    # FBX and glTF keep 32-bit floats: rotations to some 1e-6 rad.
    assert worst < 1e-4, f"pose.{variant}: a joint rotation {math.degrees(worst):.4f} degrees from the BVH's"


def test_an_fbx_without_a_skin_reads_rotations_from_the_pose_blender_stored(pose_files):
    """Without a skin the node transform is all a file says of its rest: Blender stores the first
    frame's pose there, so the rotations read are relative to that pose (and, the BVH's first frame
    being far from its rest, not the BVH's)."""
    truth = bvh_rotations(pose_files / "pose.bvh")
    got = bvh_rotations(pose_files / "pose.bare.fbx.bvh")
    for joint in POSE_JOINTS[1:]:
        assert angle_between(got[joint][0], (1.0, 0.0, 0.0, 0.0)) < 1e-4, joint
        assert angle_between(truth[joint][0], (1.0, 0.0, 0.0, 0.0)) > 0.5, joint
