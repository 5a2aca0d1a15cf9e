# SPDX-License-Identifier: MIT
"""Cut motion-capture recordings into their distinct behaviours.

mocapseg reads CMU ASF/AMC and BVH files, FBX, glTF/GLB and Collada animation (through Assimp:
:func:`read_scene` lists a file's animations), or takes your own frames x features array, cuts it
where the motion changes, names the behaviours, and reports where one ends and the next begins. The
default method searches kernel change points on the clip similarity of Hu, Sun, Zhu and Wei ("Motion
capture data segmentation based on spectral clustering"); ``method="paper"`` (or any option of its
own, such as ``m=10``) runs their spectral clustering as published::

    import mocapseg
    result = mocapseg.segment("86_01.amc")            # skeleton 86.asf found beside it
    result.cuts                                       # array([ 586, 1186, 1951, 2521, 3286, 4051])
    result.segments["behaviour"]                      # one behaviour id per segment (alike motion, same id)
    mocapseg.evaluate(result, "truth/barbic2004.tsv")["accuracy"]

    motion = mocapseg.read("86_01.amc")               # motion.features: frames x 56 float64
    mocapseg.Segmenter().fit(motion.features, motion.fps).predict(n_cuts=6)   # as ruptures

Options are keywords named as in the C++ ``Options`` fields and the CLI's flags (``median_window``
here, ``--median-window`` there): see :data:`OPTIONS` and ``help(mocapseg.segment)``. Errors raise
:class:`mocapseg.Error`, a ``ValueError`` with ``.file``, ``.line`` and ``.message``. The work runs
in C++ with the GIL released, so threads segment in parallel. Motion may also be given as bytes or a
binary file object (``mocapseg.read(data, format="amc", asf=..., name=url)``); archives of many files
on any storage go through :mod:`mocapseg.dask` (``pip install mocapseg[dask]``).
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _core
from ._core import Error, Motion

__all__ = [
    "Error", "Motion", "Result", "Segmenter", "Skeleton", "Channels", "OPTIONS", "OPTION_METHOD", "read", "read_asf",
    "read_amc", "read_bvh", "read_scene", "convert", "segment", "group_behaviours", "evaluate",
]
__version__ = "0.1.0"

#: Every pipeline option: name -> (default, meaning, allowed values), in the order the stages run.
OPTIONS: Dict[str, tuple] = {name: (default, meaning, rule) for name, default, meaning, rule, _ in _core.option_fields()}

#: The method that alone uses an option ("kernel" or "paper"), or None for those both use. Without
#: ``method=``, an option of one method selects it; with the other method it is a TypeError.
OPTION_METHOD: Dict[str, Optional[str]] = {name: method for name, _, _, _, method in _core.option_fields()}

_OPTION_GROUPS = (
    (None, "Both methods:"),
    ("kernel", "The kernel method (the default; ``method=\"kernel\"``):"),
    ("paper", "The paper's method (``method=\"paper\"``; any of these keywords selects it):"),
)

_OPTIONS_DOC = "\n\n".join(
    f"{title}\n\n" + "\n".join(
        f"    {name} = {default!r}: {meaning}" + (f" ({rule})" if rule else "")
        for name, (default, meaning, rule) in OPTIONS.items() if OPTION_METHOD[name] == method)
    for method, title in _OPTION_GROUPS
)

#: The options given in seconds: the frame rate turns them into clips.
_SECONDS_OPTIONS = ", ".join(name for name in OPTIONS if name.endswith("_s"))

PathLike = Union[str, "os.PathLike[str]"]


def _joints(joints: Union[None, str, Sequence[str]]) -> Optional[List[str]]:
    if joints is None:
        return None
    if isinstance(joints, str):
        joints = joints.replace(",", " ").split()
    return list(joints)


def read(path: Union[PathLike, bytes], asf: Union[None, PathLike, bytes] = None, *, format: Optional[str] = None,
         name: Optional[str] = None, joint_map: Optional[PathLike] = None,
         joints: Union[None, str, Sequence[str]] = None, fps: Optional[float] = None,
         animation: Union[None, str, int] = None) -> Motion:
    """Reads a motion file (.amc, .bvh, or an FBX/glTF/GLB/Collada scene), or motion text held in bytes,
    into per-frame features.

    Returns a :class:`Motion`: ``.features`` (frames x 4·joints float64, unit quaternions w, x, y, z
    per joint, a view of the C++ buffer, no copy), ``.fps``, ``.frames``, ``.joints``.

    asf: the skeleton of an AMC, a path or its bytes (default for a file: ``SS.asf`` beside
    ``SS_TT.amc``, else the only .asf in its folder). joint_map: a BVH joint map file (lines
    ``feature_joint bvh_joint``). joints: the feature joints (default: the paper's 14,
    :func:`mocapseg._core.default_joints`). fps: overrides the file's rate (AMC: 120, BVH: 1 / Frame
    Time); a scene is sampled at it instead of its keys' rate. animation: a scene's animation, its name
    or index in :func:`read_scene` (default: the only one). A scene's joints go through the same joint
    maps as a BVH file's. Raises :class:`Error` naming file and line.

    Bytes (``bytes``, ``bytearray``, ``memoryview``: from object storage, an archive, a network) or
    a binary file object (``open(..., "rb")``, ``fsspec.open(url).open()``: read in chunks) are
    streamed like a file, in place for ``bytes``, with no temporary file. ``format`` is ``"amc"`` or
    ``"bvh"`` (default: by the extension of ``name``), an AMC needs ``asf``, and ``name`` (a URL;
    default a file object's ``.path`` or ``.name``, else ``"<bytes>"``) is what errors and
    ``Motion.path`` name; scenes are read from files only::

        >>> mocapseg.read(fs.cat("s3://lab/86_01.amc"), format="amc", asf=fs.cat("s3://lab/86.asf"),
        ...               name="s3://lab/86_01.amc")
    """
    if _is_bytes(path):
        if animation is not None:
            raise TypeError("animation applies to scene files only, not to bytes")
        return _core.read_bytes(*_bytes_source(path, format, name, asf), _path(joint_map), _joints(joints), fps)
    _no_format(format, name)
    return _core.read(os.fspath(path), _path(asf), _path(joint_map), _joints(joints), fps, _animation(animation))


def read_scene(path: PathLike) -> List[Dict[str, Any]]:
    """The animations of an FBX, glTF/GLB or Collada file: one dict each, with ``index``, ``name``,
    ``duration`` (seconds), ``channels`` (nodes moved), ``keys`` (rotation keys of the busiest node)
    and ``key_rate`` (keys per second when uniform, else 0)."""
    return _core.read_scene(os.fspath(path))


def convert(path: PathLike, output: PathLike, *, to: str = "bvh", asf: Optional[PathLike] = None,
            animation: Union[None, str, int] = None, fps: Optional[float] = None) -> None:
    """Writes the motion at ``path`` -- an AMC (skeleton ``asf``, else found beside it) or a scene's
    ``animation`` -- as the BVH file ``output``, atomically (as ``mocapseg-cli convert --to bvh``).
    fps: an AMC's frame rate (default 120), or the rate to sample a scene at."""
    if to != "bvh":
        raise Error(f"convert: expected to='bvh', found {to!r}")
    _core.convert_to_bvh(os.fspath(path), os.fspath(output), _path(asf), _animation(animation), fps)


def _animation(animation: Union[None, str, int]) -> Optional[str]:
    return None if animation is None else str(animation)


def _is_bytes(data: Any) -> bool:
    """Motion given as data rather than a path: bytes-like, or a binary file object."""
    return isinstance(data, (bytes, bytearray, memoryview)) or hasattr(data, "read")


def _bytes_source(data: Any, format: Optional[str], name: Optional[str], asf: Any) -> tuple:
    """(data, name, format, asf, asf name) for _core's *_bytes functions."""
    if name is None and hasattr(data, "read"):
        name = getattr(data, "path", None) or getattr(data, "name", None)
    if format is None and name is None:
        raise TypeError('motion given as bytes or a file object needs format="amc" or "bvh", or a name= ending in .amc or .bvh')
    if isinstance(asf, (bytes, bytearray, memoryview)):
        asf, asf_name = bytes(asf), "<asf bytes>"
    else:
        asf, asf_name = _path(asf), None
    if not hasattr(data, "read"):
        data = bytes(data)   # no copy for bytes
    return data, "<bytes>" if name is None else str(name), None if format is None else str(format).lower(), asf, asf_name


def _no_format(format: Optional[str], name: Optional[str]) -> None:
    if format is not None or name is not None:
        raise TypeError("format= and name= are for motion given as bytes; a file's format comes from its extension")


@dataclass(frozen=True)
class Skeleton:
    """An ASF skeleton: ``bones`` is a list of dicts (name, parent, dofs, length, direction), root first."""
    name: str
    degrees: bool
    bones: List[Dict[str, Any]]


@dataclass(frozen=True)
class Channels:
    """Raw channel values of a motion file: ``values`` frames x channels, ``columns`` their names
    ("lfemur.rx", "Hips.Xrotation"), ``fps``; angles as written (``degrees`` unless the file says
    otherwise). ``skeleton`` (AMC) or ``joints`` (BVH) describe the hierarchy."""
    values: np.ndarray
    columns: List[str]
    fps: float
    degrees: bool = True
    frame_numbers: Optional[np.ndarray] = None
    skeleton: Optional[Skeleton] = None
    joints: Optional[List[Dict[str, Any]]] = None


def read_asf(path: PathLike) -> Skeleton:
    """Reads an ASF skeleton. Raises :class:`Error` naming file and line."""
    return Skeleton(**_core.read_asf(os.fspath(path)))


def read_amc(path: PathLike, asf: Optional[PathLike] = None, *, fps: float = 120.0) -> Channels:
    """Reads an AMC file's raw dof values (frames x dofs, in skeleton bone order), with its skeleton
    (``asf``, found beside it by default). AMC files do not store a rate: ``fps`` (default 120)."""
    d = _core.read_amc(os.fspath(path), _path(asf))
    return Channels(values=d["values"], columns=d["columns"], fps=fps, degrees=d["degrees"],
                    frame_numbers=d["frame_numbers"], skeleton=Skeleton(**d["skeleton"]))


def read_bvh(path: PathLike) -> Channels:
    """Reads a BVH file's raw channels (frames x channels, in file order) and its joints."""
    d = _core.read_bvh(os.fspath(path))
    return Channels(values=d["values"], columns=d["columns"], fps=d["fps"], joints=d["joints"])


def _path(p: Optional[PathLike]) -> Optional[str]:
    return None if p is None else os.fspath(p)


SEGMENT_DTYPE = np.dtype([("start_frame", np.int64), ("end_frame", np.int64), ("start_s", np.float64),
                          ("end_s", np.float64), ("cluster", np.int32), ("behaviour", np.int32)])


class Result:
    """One segmented recording.

    - ``cuts``: int64 array, the 1-based first frame of each new segment (as the CLI's JSON
      ``cuts[].frame``); ``X[cut - 1]`` is the first row of the new segment. ``cut_times``: seconds,
      ``(frame - 1) / fps``.
    - ``segments``: structured array (start_frame, end_frame: 1-based inclusive; start_s, end_s;
      cluster: the paper method's k-means cluster, -1 for the kernel method; behaviour id, -1 if
      none), covering every frame once.
    - ``frame_segments``: int32 array, each frame's segment number (0, 1, ...; 0-based frame index).
    - ``behaviours``: each segment's behaviour name ("B0", ...), else None.
    - ``frames``, ``fps``, ``clips``, ``options`` (the options used), ``input`` (path or None).
    - ``to_json()`` (the CLI's JSON), ``to_csv()``, ``to_dataframe()`` (pandas), ``breakpoints()``
      (ruptures' convention).
    """

    def __init__(self, segmentation: "_core.Segmentation", options: Dict[str, Any], input: Optional[str]):
        self._s = segmentation
        self.options = dict(options)
        self.input = input
        self.frames: int = segmentation.frames
        self.fps: float = segmentation.fps
        self.clips: int = segmentation.clips
        self.cuts: np.ndarray = segmentation.cuts
        self.cut_times: np.ndarray = (self.cuts - 1) / self.fps
        self._read_segments()

    def _read_segments(self) -> None:
        bounds, times, clusters, behaviours, names = self._s.segment_table
        segments = np.empty(len(clusters), dtype=SEGMENT_DTYPE)
        segments["start_frame"], segments["end_frame"] = bounds[:, 0], bounds[:, 1]
        segments["start_s"], segments["end_s"] = times[:, 0], times[:, 1]
        segments["cluster"] = clusters
        segments["behaviour"] = behaviours
        self.segments: np.ndarray = segments
        #: Each segment's behaviour name ("B0", ...: equal names, alike motion), None if not grouped.
        self.behaviours: Optional[List[str]] = names if (behaviours >= 0).any() else None

    @property
    def frame_segments(self) -> np.ndarray:
        """Each frame's segment number (int32)."""
        lengths = self.segments["end_frame"] - self.segments["start_frame"] + 1
        return np.repeat(np.arange(len(self.segments), dtype=np.int32), lengths)

    def breakpoints(self) -> List[int]:
        """ruptures' convention: the 0-based end (exclusive) of every segment, the last being ``frames``."""
        return [int(c) - 1 for c in self.cuts] + [int(self.frames)]

    def to_json(self) -> str:
        """The JSON object ``mocapseg-cli`` prints for this recording."""
        return self._s.to_json(self.options, self.input if self.input is not None else "<array>")

    def to_dict(self) -> Dict[str, Any]:
        return json.loads(self.to_json())

    def to_csv(self) -> str:
        """``start_frame,end_frame,start_s,end_s,cluster,behaviour``, one row per segment (cluster -1: kernel method; behaviour -1: not grouped)."""
        return self._s.to_csv()

    def to_dataframe(self):
        """The segments as a pandas DataFrame (needs pandas)."""
        try:
            import pandas
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Result.to_dataframe() needs pandas: pip install pandas") from e
        return pandas.DataFrame(self.segments)

    def __repr__(self) -> str:
        name = f"'{self.input}', " if self.input else ""
        return f"Result({name}frames={self.frames}, fps={self.fps:g}, cuts={self.cuts.tolist()})"


def _rows(X: Any) -> np.ndarray:
    """X as C-contiguous float64 frames x dimensions, the same array (no copy) when it already is."""
    rows = np.ascontiguousarray(X, dtype=np.float64)
    if rows.ndim != 2:
        raise Error(f"expected a 2-D array of frames x features, found {rows.ndim} dimension(s)")
    return rows


def _fit(X_or_path: Any, fps: Optional[float], options: Dict[str, Any], asf, joint_map, joints, animation=None,
         format: Optional[str] = None, name: Optional[str] = None):
    """(fit, input name) for a path, bytes, a Motion or an array."""
    if _is_bytes(X_or_path):
        if animation is not None:
            raise TypeError("animation applies to scene files only, not to bytes")
        source = _bytes_source(X_or_path, format, name, asf)
        return _core.fit_bytes(*source[:3], options, *source[3:], _path(joint_map), _joints(joints), fps), source[1]
    _no_format(format, name)
    if isinstance(X_or_path, (str, os.PathLike)):
        path = os.fspath(X_or_path)
        return (_core.fit_file(path, options, _path(asf), _path(joint_map), _joints(joints), fps, _animation(animation)),
                path)
    given = [k for k, v in (("asf", asf), ("joint_map", joint_map), ("joints", joints), ("animation", animation))
             if v is not None]
    if given:   # features already made: these would be ignored
        what = "a Motion (read() took them)" if isinstance(X_or_path, Motion) else "an array of features"
        raise TypeError(f"{', '.join(given)} apply to motion files only, not to {what}")
    if isinstance(X_or_path, Motion):
        X_or_path, fps, name = X_or_path.features, X_or_path.fps if fps is None else fps, X_or_path.path
    else:
        name = None
    return _core.fit_rows(_rows(X_or_path), 120.0 if fps is None else float(fps), options), name


def segment(X_or_path: Any, fps: Optional[float] = None, *, asf: Union[None, PathLike, bytes] = None,
            joint_map: Optional[PathLike] = None, joints: Union[None, str, Sequence[str]] = None,
            animation: Union[None, str, int] = None, format: Optional[str] = None, name: Optional[str] = None,
            **options: Any) -> Result:
    fit, input_name = _fit(X_or_path, fps, options, asf, joint_map, joints, animation, format, name)
    return Result(fit.segment(), options, input_name)


segment.__doc__ = f"""Segments a motion file (.amc, .bvh, .fbx, .gltf, .glb, .dae), motion text held in bytes, a
:class:`Motion`, or an array of frames x features (any float array; C-contiguous float64 is read in
place, without a copy).

fps: the frame rate (files: from the file, AMC 120; arrays: 120 unless given). With the default
kernel method the options in seconds ({_SECONDS_OPTIONS}) become clips at this rate, so fps changes the
cuts; with method="paper" the options count clips of k frames and fps only sets the times in seconds.
asf, joint_map, joints, animation, and for bytes format and name: as for :func:`read` (asf, joint_map,
joints and animation apply to motion files only: a TypeError with an array or a Motion).
Options (keywords, the same names as the C++ Options fields and the CLI flags):
``method`` is "kernel" (the default) or "paper" (Hu et al. as published); without it, a keyword
that only one method uses selects that method (``m=6`` runs the paper's), and with the other method
it is a TypeError, as are keywords of both methods together.

{_OPTIONS_DOC}

Returns a :class:`Result`. Raises :class:`Error` (a ValueError with .file, .line, .message) for bad
input or options that cannot work, TypeError for an unknown option or one of the method not chosen.

    >>> r = mocapseg.segment("data/sample.amc", m=6)
    >>> r.cuts, r.segments["cluster"]
"""


class Segmenter:
    """A ruptures-shaped estimator: ``Segmenter(**options).fit(X, fps).predict(n_cuts=None)``.

    ``fit`` runs the costly part once (the kernel method: features through its change points, cut
    placement and scores; the paper's: through the spectral embedding); ``predict()`` returns the
    method's own cuts and ``predict(n_cuts=6)`` exactly six, both from the same fit (placed on the
    clips' mean features, or the paper method's embedding), in ruptures' convention: the sorted 0-based ends of the segments, the last one being
    the number of frames (so ``predict(n_cuts=n)`` has n + 1 entries, like ruptures'
    ``predict(n_bkps=n)``). ``n_bkps`` is accepted as another name for ``n_cuts``. The
    :class:`Result` behind the last prediction is ``result_``.

        >>> import mocapseg
        >>> algo = mocapseg.Segmenter().fit(motion.features, motion.fps)   # cf. rpt.KernelCPD().fit(X)
        >>> algo.predict(n_cuts=6)                                            # cf. .predict(n_bkps=6)

    Options are those of :func:`segment`; ``X`` may also be a file path or a :class:`Motion`.
    """

    def __init__(self, *, asf: Optional[PathLike] = None, joint_map: Optional[PathLike] = None,
                 joints: Union[None, str, Sequence[str]] = None, **options: Any):
        _core.validate_options(options)
        self.options = dict(options)
        self._input = dict(asf=asf, joint_map=joint_map, joints=joints)
        self._fit = None
        self._name: Optional[str] = None
        self.result_: Optional[Result] = None

    def fit(self, X: Any, fps: Optional[float] = None) -> "Segmenter":
        """Fits X (frames x features, a Motion or a path) recorded at fps; returns self."""
        self._fit, self._name = _fit(X, fps, self.options, **self._input)
        return self

    def predict(self, n_cuts: Optional[int] = None, *, n_bkps: Optional[int] = None) -> List[int]:
        """Breakpoints (0-based segment ends, the last = frames): the method's own, or exactly n_cuts."""
        if self._fit is None:
            raise RuntimeError("Segmenter.predict() before fit()")
        if n_cuts is not None and n_bkps is not None and n_cuts != n_bkps:
            raise TypeError("give n_cuts or n_bkps, not both")
        count = n_cuts if n_cuts is not None else n_bkps
        self.result_ = Result(self._fit.segment(None if count is None else int(count)), self.options, self._name)
        return self.result_.breakpoints()

    def fit_predict(self, X: Any, fps: Optional[float] = None, n_cuts: Optional[int] = None) -> List[int]:
        return self.fit(X, fps).predict(n_cuts)

    @property
    def embedding_(self) -> np.ndarray:
        """The paper method's fitted clips x m spectral embedding (a read-only view); Error for the kernel method."""
        if self._fit is None:
            raise RuntimeError("Segmenter.embedding_ before fit()")
        return self._fit.embedding

    @property
    def clip_means_(self) -> np.ndarray:
        """The kernel method's fitted clip means, clips x features (a read-only view); Error for the paper's."""
        if self._fit is None:
            raise RuntimeError("Segmenter.clip_means_ before fit()")
        return self._fit.clip_means


def group_behaviours(results: Sequence[Result], **options: Any) -> None:
    """Gives several recordings one set of behaviour names, as ``mocapseg-cli --shared-behaviours``.

    Each result is grouped on its own when it is made; this regroups them together, in place, so
    that equal names mean alike motion across the whole batch (a session's takes, two subjects doing
    the same exercises). Options are the ``behaviour_*`` keywords of :func:`segment` (default: those
    of the first result); they are stored in every result's ``options``, so ``to_json()`` reports what
    was used. With the options each result was made with, segments of one recording that were told
    apart stay apart::

        >>> a, b = mocapseg.segment("13_29.amc"), mocapseg.segment("14_14.amc")
        >>> mocapseg.group_behaviours([a, b])
        >>> a.behaviours, b.behaviours        # "B0" in both is the same exercise

    Raises ``TypeError`` for an option that is not a behaviour setting, ``ValueError`` if a result
    is given twice, and :class:`Error` for a bad value.
    """
    results = list(results)
    others = sorted(k for k in options if not k.startswith("behaviour_"))
    if others:
        raise TypeError(f"group_behaviours: only behaviour_* options regroup, not {', '.join(others)}")
    if len({id(r) for r in results}) != len(results):
        raise ValueError("group_behaviours: a result is given twice")
    if not results:
        return
    used = {k: v for k, v in results[0].options.items() if k.startswith("behaviour_")}
    used.update(options)
    _core.group_behaviours([r._s for r in results], used)
    for r in results:
        r.options.update(used)
        r._read_segments()


def evaluate(result: Result, truth_path: PathLike, *, trial: Optional[str] = None,
             tolerance_s: float = 0.5) -> Dict[str, Any]:
    """Scores a :class:`Result` against human truth, with the metrics of ``mocapseg-cli eval``.

    truth_path: a truth table (``barbic2004.tsv`` style cuts, ``aca_labels.tsv`` style labels, or
    ACA's mocap.txt). trial: which trial of the file (default: the result's input name, e.g. "86_01",
    or the file's only trial). Returns a dict: accuracy (A = 1 - a - e), false_alarm (a), missed (e),
    frames, predicted_cuts, truth_cuts, frame_accuracy (NaN without labels), and ``strict`` and
    ``tolerant`` (tolerance_s, default 0.5 s) dicts of hits, precision, recall, f1,
    mean_offset_frames, mean_offset_s.
    """
    if trial is None and result.input is not None:
        trial = _core.trial_name(result.input)
    return _core.evaluate(result._s, os.fspath(truth_path), trial, tolerance_s)
