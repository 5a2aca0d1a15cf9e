# SPDX-License-Identifier: MIT
"""Blender add-on: mocapseg segments as timeline markers.

Install: Edit > Preferences > Add-ons > Install... and pick this file, then enable
"mocapseg markers". Two ways in:

- With the Python package ``mocapseg`` importable in Blender's Python (``pip install`` it into
  Blender's interpreter), Object > Animation > Segment action (mocapseg) segments the active
  armature's action directly: each pose bone's local rotation (a unit quaternion per frame, over the
  action's frame range) is a feature, and the segment starts become markers.
- Without it, File > Import > mocapseg markers (.json) reads the file written by
  ``mocapseg-cli -o take.json take.amc``.

Each segment start becomes a marker named after the segment's behaviour ("B0", or the name
``--behaviour-names`` gave it, as in the result's "behaviours" list) on the active scene's timeline; a
JSON array (several inputs) gives markers named "trial: B0". Results without behaviours give
"cluster N" (the paper method's k-means cluster), "segment N" (the kernel method's N-th segment) or,
from mocapseg before 0.2, "label N".

Motion frame f (1-based, recorded at the result's fps) lands on scene frame
``round_half_up((f - 1) * scene_fps / result_fps) + scene.frame_start``, where scene_fps is
``render.fps / render.fps_base``; halves round up (Python's round() would round them to even).

Parsing and the frame mapping are plain Python without bpy, so they can be tested outside Blender
(see test_mocapseg_markers.py); bpy is imported only when Blender registers the add-on.
"""

import json
import math
import os
import re
from dataclasses import dataclass

bl_info = {
    "name": "mocapseg markers",
    "author": "mocapseg",
    "version": (0, 1, 0),
    "blender": (2, 80, 0),
    "location": "File > Import > mocapseg markers (.json)",
    "description": "Import mocapseg-cli segmentation results as timeline markers",
    "category": "Import-Export",
}

# Names of the markers this add-on makes unless a result names its behaviours, so that a re-import
# can replace them and nothing else; named ones are remembered in the scene (see import_markers).
MARKER_NAME = re.compile(r"^(?:.+: )?(?:label \d+|cluster \d+|segment \d+|B\d+)$")


@dataclass(frozen=True)
class Segment:
    start_frame: int  # 1-based, inclusive
    end_frame: int
    cluster: int  # the paper method's k-means cluster, -1 for the kernel method
    name: str  # the behaviour's name ("B0", or from the result's "behaviours"), else "cluster N" or "segment N"


@dataclass(frozen=True)
class Result:
    input: str
    fps: float
    segments: tuple


@dataclass(frozen=True)
class Marker:
    name: str
    frame: int


def _whole(value):
    return isinstance(value, int) and not isinstance(value, bool)


def _segment(raw, where, names, index):
    try:
        start, end = raw["start_frame"], raw["end_frame"]
    except (KeyError, TypeError) as e:
        raise ValueError(f"{where}: expected start_frame and end_frame, missing {e}") from None
    # The paper method's k-means cluster; results before mocapseg 0.2 call it "label", the kernel method has none.
    cluster = raw.get("cluster", raw.get("label", -1))
    if not all(_whole(v) for v in (start, end, cluster)) or start < 1 or end < start or cluster < -1:
        raise ValueError(f"{where}: expected whole frames 1 <= start_frame <= end_frame and a whole cluster")
    behaviour = raw.get("behaviour", -1)
    if not _whole(behaviour) or behaviour < -1:
        raise ValueError(f"{where}: expected a whole behaviour id >= 0, found {behaviour!r}")
    if behaviour >= 0:
        name = names.get(behaviour, f"B{behaviour}")
    elif "label" in raw:
        name = f"label {cluster}"
    else:
        name = f"cluster {cluster}" if cluster >= 0 else f"segment {index}"
    return Segment(start, end, cluster, name)


def _behaviour_names(raw, where):
    behaviours = raw.get("behaviours", [])
    if not isinstance(behaviours, list):
        raise ValueError(f"{where}: expected a list of behaviours")
    names = {}
    for i, b in enumerate(behaviours):
        if not isinstance(b, dict) or not _whole(b.get("id")) or not isinstance(b.get("name", ""), str):
            raise ValueError(f"{where} behaviour {i + 1}: expected a whole id and a name")
        names[b["id"]] = b.get("name") or f"B{b['id']}"
    return names


def _result(raw, where):
    if not isinstance(raw, dict):
        raise ValueError(f"{where}: expected a mocapseg result object, found {type(raw).__name__}")
    fps = raw.get("fps")
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not fps > 0 or not math.isfinite(fps):
        raise ValueError(f"{where}: expected fps > 0, found {fps!r}")
    segments = raw.get("segments")
    if not isinstance(segments, list) or not segments:
        raise ValueError(f"{where}: expected a non-empty list of segments")
    names = _behaviour_names(raw, where)
    return Result(
        input=str(raw.get("input", "")),
        fps=float(fps),
        segments=tuple(_segment(s, f"{where} segment {i + 1}", names, i) for i, s in enumerate(segments)),
    )


def parse_results(text, source="<json>"):
    """The results in a mocapseg-cli JSON document (one object, or an array of them).

    Raises ValueError naming `source` when the document is not a mocapseg result."""
    try:
        document = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{source}:{e.lineno}: not JSON: {e.msg}") from None
    if isinstance(document, list):
        if not document:
            raise ValueError(f"{source}: expected at least one result, found an empty array")
        return [_result(r, f"{source} result {i + 1}") for i, r in enumerate(document)]
    return [_result(document, source)]


def read_results(path):
    with open(path, encoding="utf-8") as f:
        return parse_results(f.read(), os.path.basename(path))


def round_half_up(value):
    return int(math.floor(value + 0.5))


def scene_frame(start_frame, result_fps, scene_fps, frame_start):
    """The scene frame where motion frame `start_frame` (1-based at `result_fps`) is shown."""
    return round_half_up((start_frame - 1) * scene_fps / result_fps) + frame_start


def trial_name(path):
    """The file name without folders and extension, as mocapseg names trials ("86_01")."""
    return os.path.splitext(os.path.basename(path.replace("\\", "/")))[0]


def markers_for(results, scene_fps, frame_start):
    """One marker per segment start; prefixed by the trial name when there are several results."""
    if not scene_fps > 0:
        raise ValueError(f"expected a scene frame rate > 0, found {scene_fps!r}")
    prefix = len(results) > 1
    markers = []
    for result in results:
        for s in result.segments:
            name = s.name
            if prefix:
                name = f"{trial_name(result.input)}: {name}"
            markers.append(Marker(name, scene_frame(s.start_frame, result.fps, scene_fps, frame_start)))
    return markers


def package():
    """The mocapseg package when Blender's Python can import it, else None (use the CLI's JSON)."""
    try:
        import mocapseg
    except ImportError:
        return None
    return mocapseg


def rotation_features(rotations):
    """Frames x bones unit quaternions (w, x, y, z) -> frames x 4·bones features, normalised with
    w >= 0 as the library's features are (q and -q are the same rotation)."""
    import numpy as np

    q = np.asarray(rotations, dtype=np.float64)
    if q.ndim != 3 or q.shape[2] != 4:
        raise ValueError(f"expected frames x bones x 4 quaternions, found shape {q.shape}")
    q = q / np.linalg.norm(q, axis=2, keepdims=True)
    q = np.where(q[:, :, :1] < 0, -q, q)
    return np.ascontiguousarray(q.reshape(q.shape[0], -1))


def segment_rotations(rotations, fps, name="action", mocapseg=None, **options):
    """Segments frames x bones quaternions with the package; a Result as read_results() gives."""
    mocapseg = mocapseg or package()
    if mocapseg is None:
        raise ImportError("the mocapseg package is not importable in this Python")
    r = mocapseg.segment(rotation_features(rotations), fps, **options)
    names = r.behaviours or [f"cluster {int(s['cluster'])}" if s["cluster"] >= 0 else f"segment {i}"
                             for i, s in enumerate(r.segments)]
    segments = tuple(Segment(int(s["start_frame"]), int(s["end_frame"]), int(s["cluster"]), name)
                     for s, name in zip(r.segments, names))
    return Result(input=name, fps=float(fps), segments=segments)


def import_markers(timeline_markers, results, scene_fps, frame_start, replace=True, earlier=()):
    """Adds the markers of `results` to `timeline_markers` (a scene's, or anything with new(),
    remove() and iteration); with `replace`, markers an earlier import made are removed first: those
    named like MARKER_NAME, and those in `earlier` (the Markers an earlier call returned, for
    behaviours a result names: same name and frame). Returns the markers added."""
    if replace:
        earlier = {(m.name, m.frame) for m in earlier}
        for old in [m for m in timeline_markers if MARKER_NAME.match(m.name) or (m.name, m.frame) in earlier]:
            timeline_markers.remove(old)
    markers = markers_for(results, scene_fps, frame_start)
    for m in markers:
        timeline_markers.new(m.name, frame=m.frame)
    return markers


# Blender's side: only built when Blender loads the add-on.

_registered = []


def _blender_classes():
    import bpy
    from bpy.props import BoolProperty, StringProperty
    from bpy_extras.io_utils import ImportHelper

    class IMPORT_OT_mocapseg_markers(bpy.types.Operator, ImportHelper):
        """Import a mocapseg-cli JSON result as timeline markers"""

        bl_idname = "import_scene.mocapseg_markers"
        bl_label = "Import mocapseg markers"
        bl_options = {"REGISTER", "UNDO"}

        filename_ext = ".json"
        filter_glob: StringProperty(default="*.json", options={"HIDDEN"})
        replace: BoolProperty(
            name="Replace earlier markers",
            description="Remove the markers an earlier import made first",
            default=True,
        )

        def execute(self, context):
            scene = context.scene
            try:
                results = read_results(self.filepath)
                scene_fps = scene.render.fps / scene.render.fps_base
                # Named markers of earlier imports, kept in the scene as lines "frame name".
                lines = [line.split(" ", 1) for line in scene.get("mocapseg_markers", "").splitlines()]
                earlier = [Marker(name, int(frame)) for frame, name in lines]
                added = import_markers(scene.timeline_markers, results, scene_fps, scene.frame_start, self.replace, earlier)
            except (OSError, ValueError) as e:
                self.report({"ERROR"}, str(e))
                return {"CANCELLED"}
            kept = [] if self.replace else earlier
            scene["mocapseg_markers"] = "\n".join(f"{m.frame} {m.name}" for m in kept + added)
            self.report({"INFO"}, f"Imported {len(added)} mocapseg markers")
            return {"FINISHED"}

    class OBJECT_OT_mocapseg_segment_action(bpy.types.Operator):
        """Segment the active armature's action with the mocapseg package and mark the segments"""

        bl_idname = "object.mocapseg_segment_action"
        bl_label = "Segment action (mocapseg)"
        bl_options = {"REGISTER", "UNDO"}

        replace: BoolProperty(name="Replace earlier markers", default=True)

        @classmethod
        def poll(cls, context):
            obj = context.active_object
            return (package() is not None and obj is not None and obj.type == "ARMATURE"
                    and obj.animation_data is not None and obj.animation_data.action is not None)

        def execute(self, context):
            scene, obj = context.scene, context.active_object
            first, last = (int(f) for f in obj.animation_data.action.frame_range)
            bones = list(obj.pose.bones)
            rotations = []
            current = scene.frame_current
            try:
                for frame in range(first, last + 1):   # evaluated pose: constraints and drivers included
                    scene.frame_set(frame)
                    rotations.append([tuple(b.matrix_basis.to_quaternion()) for b in bones])
            finally:
                scene.frame_set(current)
            scene_fps = scene.render.fps / scene.render.fps_base
            try:
                result = segment_rotations(rotations, scene_fps, obj.animation_data.action.name)
                count = import_markers(scene.timeline_markers, [result], scene_fps, first, self.replace)
            except ValueError as e:   # mocapseg.Error is a ValueError: too short an action, say
                self.report({"ERROR"}, str(e))
                return {"CANCELLED"}
            self.report({"INFO"}, f"Marked {count} mocapseg segments")
            return {"FINISHED"}

    def menu_entry(self, context):
        self.layout.operator(IMPORT_OT_mocapseg_markers.bl_idname, text="mocapseg markers (.json)")

    def animation_menu_entry(self, context):
        self.layout.operator(OBJECT_OT_mocapseg_segment_action.bl_idname)

    return bpy, (IMPORT_OT_mocapseg_markers, OBJECT_OT_mocapseg_segment_action), menu_entry, animation_menu_entry


def register():
    bpy, operators, menu_entry, animation_menu_entry = _blender_classes()
    for operator in operators:
        bpy.utils.register_class(operator)
    bpy.types.TOPBAR_MT_file_import.append(menu_entry)
    bpy.types.VIEW3D_MT_object_animation.append(animation_menu_entry)
    _registered[:] = [operators, menu_entry, animation_menu_entry]


def unregister():
    import bpy

    if not _registered:
        return
    operators, menu_entry, animation_menu_entry = _registered
    bpy.types.TOPBAR_MT_file_import.remove(menu_entry)
    bpy.types.VIEW3D_MT_object_animation.remove(animation_menu_entry)
    for operator in reversed(operators):
        bpy.utils.unregister_class(operator)
    _registered.clear()


if __name__ == "__main__":
    register()
