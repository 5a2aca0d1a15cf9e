# SPDX-License-Identifier: MIT
"""Tests of the Blender add-on's pure part (no Blender needed): parsing mocapseg-cli results,
mapping motion frames to scene frames, and adding/replacing markers.

    python3 -m pytest -q tools/blender/test_mocapseg_markers.py

With MOCAPSEG_CLI set to a built mocapseg-cli, the result of the bundled sample is made by the CLI
itself; without it that test is skipped.
"""

import json
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import mocapseg_markers as mm  # noqa: E402

REPO = os.path.dirname(os.path.dirname(HERE))

HAND_WRITTEN = json.dumps(
    {
        "input": "data/86_01.amc",
        "frames": 4579,
        "fps": 120.0,
        "cuts": [{"frame": 551, "time_s": 4.583333}, {"frame": 1156, "time_s": 9.625}],
        "segments": [
            {"start_frame": 1, "end_frame": 550, "start_s": 0.0, "end_s": 4.583333, "label": 0},
            {"start_frame": 551, "end_frame": 1155, "start_s": 4.583333, "end_s": 9.625, "label": 2},
            {"start_frame": 1156, "end_frame": 4579, "start_s": 9.625, "end_s": 38.158333, "label": 1},
        ],
    }
)


class FakeMarker:
    def __init__(self, name, frame):
        self.name = name
        self.frame = frame


class FakeTimelineMarkers(list):
    """What the add-on uses of bpy's scene.timeline_markers: new(name, frame=), remove(), iteration."""

    def new(self, name, frame=0):
        marker = FakeMarker(name, frame)
        self.append(marker)
        return marker


def test_module_does_not_need_blender():
    assert "bpy" not in sys.modules
    assert mm.bl_info["category"] == "Import-Export"
    assert mm.bl_info["blender"] >= (2, 80, 0)


def test_hand_written_result_parses():
    (result,) = mm.parse_results(HAND_WRITTEN)
    assert result.input == "data/86_01.amc"
    assert result.fps == 120.0
    assert [(s.start_frame, s.end_frame, s.cluster) for s in result.segments] == [(1, 550, 0), (551, 1155, 2), (1156, 4579, 1)]


def test_segments_without_behaviours_are_named_by_cluster_or_place():
    # The paper method gives each segment its k-means cluster, the kernel method none: its segments
    # are numbered by their place; results before mocapseg 0.2 said "label" for either.
    text = json.dumps({"fps": 120, "segments": [{"start_frame": 1, "end_frame": 9, "cluster": 3},
                                                 {"start_frame": 10, "end_frame": 20}]})
    (result,) = mm.parse_results(text)
    assert [(s.cluster, s.name) for s in result.segments] == [(3, "cluster 3"), (-1, "segment 1")]


def test_markers_at_the_same_rate_keep_the_frames():
    results = mm.parse_results(HAND_WRITTEN)
    assert mm.markers_for(results, 120.0, 1) == [mm.Marker("label 0", 1), mm.Marker("label 2", 551), mm.Marker("label 1", 1156)]
    # A scene starting at frame 0 shifts everything by one.
    assert [m.frame for m in mm.markers_for(results, 120.0, 0)] == [0, 550, 1155]


def test_markers_map_to_the_scene_rate():
    results = mm.parse_results(HAND_WRITTEN)
    # 30 fps: 550 * 30 / 120 = 137.5 rounds up to 138; 1155 / 4 = 288.75 to 289; then + frame_start 1.
    assert [m.frame for m in mm.markers_for(results, 30.0, 1)] == [1, 139, 290]
    # NTSC 29.97 (render.fps 30, fps_base 1.001): 550 * 29.97 / 120 = 137.36 -> 137; 1155 -> 288.47 -> 288.
    assert [m.frame for m in mm.markers_for(results, 30 / 1.001, 101)] == [101, 238, 389]


def test_halves_round_up():
    assert mm.scene_frame(2, 120.0, 60.0, 1) == 2  # 0.5 -> 1, where round() would give 0
    assert mm.scene_frame(6, 120.0, 60.0, 1) == 4  # 2.5 -> 3, where round() would give 2
    assert mm.round_half_up(-0.5) == 0


def test_several_results_name_their_trials():
    two = json.dumps([json.loads(HAND_WRITTEN), dict(json.loads(HAND_WRITTEN), input="C:\\mocap\\86_09.amc")])
    names = [m.name for m in mm.markers_for(mm.parse_results(two), 120.0, 1)]
    assert names[:2] == ["86_01: label 0", "86_01: label 2"]
    assert names[3:] == ["86_09: label 0", "86_09: label 2", "86_09: label 1"]


def test_import_replaces_only_earlier_mocapseg_markers():
    markers = FakeTimelineMarkers()
    markers.new("keyframe note", frame=7)
    markers.new("label 5", frame=3)
    markers.new("86_02: label 1", frame=9)
    results = mm.parse_results(HAND_WRITTEN)
    assert len(mm.import_markers(markers, results, 120.0, 1)) == 3
    assert [(m.name, m.frame) for m in markers] == [("keyframe note", 7), ("label 0", 1), ("label 2", 551), ("label 1", 1156)]
    assert len(mm.import_markers(markers, results, 120.0, 1, replace=False)) == 3
    assert len(markers) == 7


NAMED = json.dumps(
    {
        "input": "86_01.amc",
        "fps": 120.0,
        "segments": [
            {"start_frame": 1, "end_frame": 550, "label": 0, "behaviour": 0},
            {"start_frame": 551, "end_frame": 1155, "label": 2, "behaviour": 1},
            {"start_frame": 1156, "end_frame": 4579, "label": 1, "behaviour": 0},
        ],
        "behaviours": [{"id": 0, "name": "walk", "segments": 2}, {"id": 1, "name": "B1", "segments": 1}],
    }
)


def test_markers_are_named_after_behaviours():
    (result,) = mm.parse_results(NAMED)
    assert [m.name for m in mm.markers_for([result], 120.0, 1)] == ["walk", "B1", "walk"]
    # A behaviour the list does not name is B<id>.
    unnamed = json.loads(NAMED)
    del unnamed["behaviours"]
    (result,) = mm.parse_results(json.dumps(unnamed))
    assert [m.name for m in mm.markers_for([result], 120.0, 1)] == ["B0", "B1", "B0"]


def test_reimport_replaces_named_behaviour_markers_it_made():
    markers = FakeTimelineMarkers()
    markers.new("walk", frame=2)  # the user's own marker of that name, before any import
    results = mm.parse_results(NAMED)
    added = mm.import_markers(markers, results, 120.0, 1)
    assert [m.name for m in markers] == ["walk", "walk", "B1", "walk"]
    mm.import_markers(markers, results, 120.0, 1, earlier=added)
    # The earlier import's markers are replaced; the user's "walk" at frame 2 stays.
    assert [(m.name, m.frame) for m in markers] == [("walk", 2), ("walk", 1), ("B1", 551), ("walk", 1156)]


@pytest.mark.parametrize(
    "text, message",
    [
        ("{not json", "take.json:1: not JSON"),
        ("[]", "take.json: expected at least one result"),
        ('"text"', "take.json: expected a mocapseg result object, found str"),
        ('{"fps": 0, "segments": [{"start_frame": 1, "end_frame": 2, "label": 0}]}', "take.json: expected fps > 0, found 0"),
        ('{"fps": 120, "segments": []}', "take.json: expected a non-empty list of segments"),
        ('{"fps": 120, "segments": [{"start_frame": 1, "label": 0}]}', "take.json segment 1: expected start_frame and end_frame, missing 'end_frame'"),
        ('{"fps": 120, "segments": [{"start_frame": 0, "end_frame": 2, "label": 0}]}', "take.json segment 1: expected whole frames"),
        ('[{"fps": 120, "segments": [{"start_frame": 1, "end_frame": 2.5, "label": 0}]}]', "take.json result 1 segment 1: expected whole frames"),
        ('{"fps": 120, "segments": [{"start_frame": 1, "end_frame": 2, "label": 0, "behaviour": "B0"}]}', "take.json segment 1: expected a whole behaviour id"),
        ('{"fps": 120, "segments": [{"start_frame": 1, "end_frame": 2, "label": 0}], "behaviours": [{"name": "walk"}]}', "take.json behaviour 1: expected a whole id"),
    ],
)
def test_bad_results_are_refused_with_the_reason(text, message):
    with pytest.raises(ValueError) as e:
        mm.parse_results(text, "take.json")
    assert message in str(e.value)


def test_read_results_names_the_file(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{"fps": 120}')
    with pytest.raises(ValueError, match="broken.json: expected a non-empty list of segments"):
        mm.read_results(str(path))


def test_result_made_by_the_cli(tmp_path):
    cli = os.environ.get("MOCAPSEG_CLI")
    if not cli:
        pytest.skip("MOCAPSEG_CLI is not set (path of a built mocapseg-cli)")
    out = tmp_path / "sample.json"
    subprocess.run([cli, "-o", str(out), os.path.join(REPO, "data", "sample.amc")], check=True)
    raw = json.loads(out.read_text())
    (result,) = mm.read_results(str(out))
    assert len(result.segments) == len(raw["segments"]) == len(raw["cuts"]) + 1
    markers = FakeTimelineMarkers()
    assert len(mm.import_markers(markers, [result], raw["fps"], 1)) == len(raw["segments"])
    # At the recording's own rate from frame 1, a marker sits on its segment's first frame.
    assert [m.frame for m in markers] == [s["start_frame"] for s in raw["segments"]]
    assert [m.name for m in markers] == [f"B{s['behaviour']}" for s in raw["segments"]]
    assert raw["segments"][0]["behaviour"] == 0  # numbered by first appearance
    assert markers[0].frame == 1
    # At half the rate a cut at frame c lands on (c - 1) / 2 rounded half up, which is c // 2, + 1.
    half = mm.markers_for([result], raw["fps"] / 2, 1)
    assert [m.frame for m in half[1:]] == [c["frame"] // 2 + 1 for c in raw["cuts"]]


def test_rotation_features_are_unit_quaternions_with_w_non_negative():
    np = pytest.importorskip("numpy")
    q = np.array([[[2.0, 0.0, 0.0, 0.0], [-0.5, 0.5, -0.5, 0.5]]])   # one frame, two bones
    f = mm.rotation_features(q)
    assert f.shape == (1, 8) and f.flags.c_contiguous
    assert f.tolist() == [[1.0, 0.0, 0.0, 0.0, 0.5, -0.5, 0.5, -0.5]]
    with pytest.raises(ValueError, match="frames x bones x 4"):
        mm.rotation_features(np.zeros((3, 4)))


def test_an_action_segmented_with_the_package_marks_its_segments():
    mocapseg = mm.package()
    if mocapseg is None:
        pytest.skip("the mocapseg package is not importable (ctest puts the built one on PYTHONPATH)")
    import numpy as np

    motion = mocapseg.read(os.path.join(REPO, "data", "sample.amc"))
    q = motion.features.reshape(motion.frames, -1, 4).copy()
    q[::2] *= -1.0                           # Blender may hand either sign: the same rotations
    result = mm.segment_rotations(q, motion.fps, "sample")
    expected = mocapseg.segment(motion.features, motion.fps)
    assert [s.start_frame for s in result.segments] == expected.segments["start_frame"].tolist()
    markers = FakeTimelineMarkers()
    mm.import_markers(markers, [result], motion.fps, 1)
    assert [m.frame for m in markers][1:] == expected.cuts.tolist()
    assert [m.name for m in markers] == expected.behaviours   # markers named after the behaviours
    assert np.all(expected.cuts > 1)
