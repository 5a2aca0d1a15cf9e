# SPDX-License-Identifier: MIT
"""Archives of recordings on a Dask cluster, from any storage, into one table.

``pip install mocapseg[dask]`` adds what this module needs (dask, distributed, fsspec, pyarrow)::

    from dask.distributed import Client
    import mocapseg.dask

    client = Client()                                      # a laptop; or Client("tcp://scheduler:8786")
    table = mocapseg.dask.segments("s3://lab/cmu/**/*.amc", storage_options={"anon": True})
    table.to_parquet("segments.parquet")                   # or table.compute(), a pandas DataFrame
    mocapseg.dask.cuts(["file:///data/86_01.amc", "file:///data/take.bvh"]).compute()

- Inputs: one fsspec URL or path (``file://``, ``s3://``, ``gs://``, ``memory://`` ...), a glob, or a
  list of them on one file system; ``storage_options`` go to fsspec. Files are read by the workers,
  streamed in chunks (never whole into memory), so a worker holds one recording's pipeline at a time.
- An AMC's skeleton is found beside it by the rule of ``mocapseg-cli`` (``SS.asf`` beside
  ``SS_TT.amc``, else the only .asf in that folder), through the same file system, or given as
  ``asf=URL`` for every AMC.
- Files are grouped into partitions (Dask tasks) of about 32 MiB of motion each, at least four per
  worker thread when there are that many files; ``blocksize=`` sets the size, ``files_per_partition=``
  a count instead (as :func:`dask.bag.read_text`). A file that cannot be read or segmented gives one
  row whose ``error`` is its one-line error (as the CLI prints it, naming the URL) and never stops the job.
- ``shared_behaviours=True`` names the behaviours of the whole archive in one space, exactly as
  ``mocapseg-cli --shared-behaviours`` does for the files of one call: the workers segment and
  summarise, the summaries (6.6 kB per segment) are gathered in a tree of tasks, one task groups
  them all, and each file's rows get the shared ids. The grouping is exact up to 2,048 behaviour groups
  and beyond that works in rounds over chunks with bounded memory: 10,000 files take 10 to 13 s of one
  core and about 30 MB beside the gathered summaries (README "Archives" gives measurements).
- Options are those of :func:`mocapseg.segment` (``method``, ``penalty_s``, ...), checked before
  anything is read, plus ``asf``, ``joint_map`` (a path the workers can read), ``joints``, ``fps``.
- Progress: nothing of mocapseg's own; use Dask's, ``dask.distributed.progress(table.persist())``
  in a notebook or terminal, or the dashboard (``client.dashboard_link``), whose task stream shows
  one ``segment-files`` task per partition.
"""
from __future__ import annotations

import os
import posixpath
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

try:
    import dask
    import dask.dataframe as dd
    import fsspec
    import pandas as pd
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("mocapseg.dask needs the dask extra: pip install 'mocapseg[dask]'") from e

from . import _core
from ._core import Error

__all__ = ["SCHEMA", "CUTS_SCHEMA", "segments", "cuts"]

#: Columns of :func:`segments`, one row per segment, in this order and with these pandas dtypes
#: (nullable, so that Parquet and SQL engines see nulls): ``input`` the URL; ``start_frame``,
#: ``end_frame`` 1-based inclusive; ``start_s``, ``end_s`` seconds; ``behaviour`` the id (equal ids,
#: alike motion; shared by the whole archive with ``shared_behaviours=True``) and ``behaviour_name``
#: ("B0" ...); ``score`` of the cut that starts the segment (null for the first, and for the paper's
#: method); ``frames``, ``fps`` of the recording; ``method``; ``error`` null, or the one-line error
#: of a file that could not be read or segmented (then every other column but ``input`` and
#: ``method`` is null).
SCHEMA: Dict[str, str] = {
    "input": "string",
    "start_frame": "Int64",
    "end_frame": "Int64",
    "start_s": "Float64",
    "end_s": "Float64",
    "behaviour": "Int32",
    "behaviour_name": "string",
    "score": "Float64",
    "frames": "Int64",
    "fps": "Float64",
    "method": "string",
    "error": "string",
}

#: Columns of :func:`cuts`, one row per cut: ``frame`` the 1-based first frame of the new segment,
#: ``time_s`` = (frame - 1) / fps, ``score``, the behaviour ids on either side, and the recording's
#: columns as in :data:`SCHEMA`. A file without cuts gives no row; a file in error gives one.
CUTS_SCHEMA: Dict[str, str] = {
    "input": "string",
    "frame": "Int64",
    "time_s": "Float64",
    "score": "Float64",
    "behaviour_before": "Int32",
    "behaviour_after": "Int32",
    "frames": "Int64",
    "fps": "Float64",
    "method": "string",
    "error": "string",
}

_INPUT_KEYS = ("asf", "joint_map", "joints", "fps")

# Summaries are gathered this many at a time per task, so that no task waits on thousands of others.
_GATHER_FAN_IN = 32


def _empty(schema: Dict[str, str]) -> "pd.DataFrame":
    return pd.DataFrame({name: pd.Series([], dtype=dtype) for name, dtype in schema.items()})


# SCHEMA's nullable numeric types as the masked arrays that hold them.
_MASKED = {"Int64": (pd.arrays.IntegerArray, np.int64), "Int32": (pd.arrays.IntegerArray, np.int32),
           "Float64": (pd.arrays.FloatingArray, np.float64)}


class _Rows:
    """A partition's rows, gathered file by file as columns and made into one frame at the end: a
    pandas frame per file would cost more than a short file's segmentation."""

    def __init__(self) -> None:
        self.text: Dict[str, List[Optional[str]]] = {n: [] for n, d in SCHEMA.items() if d == "string"}
        self.values: Dict[str, List[np.ndarray]] = {n: [] for n, d in SCHEMA.items() if d != "string"}
        self.nulls: Dict[str, List[np.ndarray]] = {n: [] for n in self.values}
        self.counts: List[int] = []

    def add(self, count: int, text: Dict[str, List[Optional[str]]], values: Dict[str, Tuple[Any, Any]]) -> None:
        """One file's `count` rows: text columns as lists, numeric ones as (values, nulls); those not
        given are null."""
        for name, column in self.text.items():
            column.extend(text.get(name, [None] * count))
        for name in self.values:
            value, null = values.get(name, (np.zeros(count), np.ones(count, dtype=bool)))
            self.values[name].append(np.broadcast_to(np.asarray(value), (count,)))
            self.nulls[name].append(np.broadcast_to(np.asarray(null, dtype=bool), (count,)))
        self.counts.append(count)

    def frame(self) -> "pd.DataFrame":
        columns: Dict[str, Any] = {}
        for name, dtype in SCHEMA.items():
            if name in self.text:
                columns[name] = pd.array(self.text[name], dtype=dtype)
            else:
                array, element = _MASKED[dtype]
                values = np.concatenate(self.values[name]) if self.counts else np.zeros(0)
                nulls = np.concatenate(self.nulls[name]) if self.counts else np.zeros(0, dtype=bool)
                columns[name] = array(np.where(nulls, 0, values).astype(element), nulls)
        return pd.DataFrame(columns)


# What the workers are handed for one file: its URL (what rows and errors name), its path on the file
# system, the skeleton's path and URL for an AMC, or the error found while listing (no skeleton).
_Item = Tuple[str, str, Optional[str], Optional[str], Optional[str]]


def _segment_file(item: _Item, fs: Any, options: Dict[str, Any], input_options: Dict[str, Any], rows: _Rows):
    """Adds one file's rows to `rows`; returns its summaries, None for a file in error."""
    url, path, asf_path, asf_url, problem = item
    method = options.get("method", "kernel")
    if problem is None:
        try:
            asf = fs.cat_file(asf_path) if asf_path is not None else None
            with fs.open(path, "rb") as file:
                fit = _core.fit_bytes(file, url, None, options, asf, asf_url, input_options.get("joint_map"),
                                      input_options.get("joints"), input_options.get("fps"))
            segmentation = fit.segment()
        except Error as e:
            problem = str(e)
        except OSError as e:   # the storage's own failure: missing, denied, unreachable
            problem = f"{url}: cannot read: {e}"
    if problem is not None:
        rows.add(1, {"input": [url], "method": [method], "error": [problem]}, {})
        return None
    bounds, times, _, behaviours, names = segmentation.segment_table
    n = len(behaviours)
    scores = np.concatenate([[np.nan], _core.cut_scores(segmentation)])
    ungrouped = behaviours < 0
    rows.add(n, {"input": [url] * n, "behaviour_name": [None if u else name for name, u in zip(names, ungrouped)],
                 "method": [method] * n, "error": [None] * n},
             {"start_frame": (bounds[:, 0], False), "end_frame": (bounds[:, 1], False),
              "start_s": (times[:, 0], False), "end_s": (times[:, 1], False),
              "behaviour": (behaviours, ungrouped), "score": (scores, np.isnan(scores)),
              "frames": (segmentation.frames, False), "fps": (segmentation.fps, False)})
    return _core.segment_summaries(segmentation)


def _segment_batch(batch: List[_Item], fs: Any, options: Dict[str, Any], input_options: Dict[str, Any]):
    """One partition: (rows of its files, their summaries, their row counts)."""
    rows = _Rows()
    summaries = [_segment_file(item, fs, options, input_options, rows) for item in batch]
    return rows.frame(), summaries, rows.counts


def _segment_partition(batch: List[_Item], fs: Any, options: Dict[str, Any], input_options: Dict[str, Any]) -> "pd.DataFrame":
    return _segment_batch(batch, fs, options, input_options)[0]


def _summaries_of(result) -> List[Any]:
    return result[1]


def _gather(*parts: List[Any]) -> List[Any]:
    return [summary for part in parts for summary in part]


def _group(options: Dict[str, Any], *parts: List[Any]) -> List[Optional[np.ndarray]]:
    """Shared behaviour ids per file (None for a file in error), as --shared-behaviours gives them."""
    summaries = _gather(*parts)
    good = [s for s in summaries if s is not None]
    behaviour_options = {k: v for k, v in options.items() if k.startswith("behaviour_")}
    grouped = iter(_core.group_summaries(good, behaviour_options))
    return [None if s is None else next(grouped) for s in summaries]


def _with_ids(result, ids: List[Optional[np.ndarray]]) -> "pd.DataFrame":
    """A partition's rows with the shared ids of its files (`ids`, one entry per file, in order)."""
    rows, _, counts = result
    rows = rows.copy()
    behaviour = rows["behaviour"].to_numpy(dtype=object, na_value=None)
    first = 0
    for file_ids, count in zip(ids, counts):
        if file_ids is not None:
            behaviour[first:first + count] = [int(i) for i in file_ids]
        first += count
    rows["behaviour"] = pd.array(behaviour, dtype=SCHEMA["behaviour"])
    rows["behaviour_name"] = pd.array([None if b is None else _core.behaviour_label(b) for b in behaviour],
                                      dtype=SCHEMA["behaviour_name"])
    return rows


def _cuts_of(rows: "pd.DataFrame") -> "pd.DataFrame":
    """The cuts of segment rows: every segment but each file's first starts one."""
    failed = rows[rows["error"].notna()]
    good = rows[rows["error"].isna()]
    before = good.groupby("input", sort=False)["behaviour"].shift(1)
    starts = good[good.groupby("input", sort=False).cumcount() > 0]
    cut_rows = pd.DataFrame({
        "input": starts["input"], "frame": starts["start_frame"], "time_s": starts["start_s"],
        "score": starts["score"], "behaviour_before": before[starts.index], "behaviour_after": starts["behaviour"],
        "frames": starts["frames"], "fps": starts["fps"], "method": starts["method"], "error": starts["error"],
    })
    failed_rows = pd.DataFrame({name: failed[name] if name in failed else pd.Series([None] * len(failed), index=failed.index)
                                for name in CUTS_SCHEMA})
    both = pd.concat([cut_rows, failed_rows]).sort_index(kind="stable")
    return both.astype(CUTS_SCHEMA).reset_index(drop=True)


def _items(urlpath: Union[str, Sequence[str]], storage_options: Optional[Dict[str, Any]], asf: Optional[str]):
    """The file system and one _Item per file, globs expanded; skeletons found by listing each folder once."""
    from fsspec.core import get_fs_token_paths

    if isinstance(urlpath, os.PathLike):
        urlpath = os.fspath(urlpath)
    fs, _, paths = get_fs_token_paths(urlpath, mode="rb", storage_options=storage_options or {})
    if not paths:
        raise FileNotFoundError(f"no files match {urlpath!r}")
    local = "file" in (fs.protocol if isinstance(fs.protocol, (tuple, list)) else (fs.protocol,))
    given = [str(urlpath)] if isinstance(urlpath, (str, os.PathLike)) else [str(u) for u in urlpath]
    plain_paths = local and not any(u.startswith("file://") for u in given)
    # Files named one by one keep the names they were given, as the CLI's "input" does.
    as_given = dict(zip(paths, given)) if len(given) == len(paths) and not any(c in u for u in given for c in "*?[") else {}

    def url_of(path: str) -> str:
        return as_given.get(path) or (path if plain_paths else fs.unstrip_protocol(path))

    asf_path = None if asf is None else fs._strip_protocol(asf)
    listings: Dict[str, Dict[str, int]] = {}   # folder -> its files' sizes

    def listing(folder: str) -> Dict[str, int]:
        if folder not in listings:
            try:
                listings[folder] = {posixpath.basename(e["name"]): int(e.get("size") or 0)
                                    for e in fs.ls(folder, detail=True) if e.get("type") == "file"}
            except OSError:
                listings[folder] = {}
        return listings[folder]

    items: List[_Item] = []
    sizes: List[int] = []
    for path in paths:
        url = url_of(path)
        folder = posixpath.dirname(path)
        skeleton = skeleton_url = problem = None
        if _core.motion_format(path) == "amc":
            if asf_path is not None:
                skeleton, skeleton_url = asf_path, url_of(asf_path)
            else:
                try:
                    chosen = posixpath.basename(_core.choose_skeleton(url, list(listing(folder))))
                    skeleton = posixpath.join(folder, chosen)
                    skeleton_url = url_of(skeleton)
                except Error as e:
                    problem = str(e)
        items.append((url, path, skeleton, skeleton_url, problem))
        sizes.append(listing(folder).get(posixpath.basename(path), 0))
    return fs, items, sizes


# Without files_per_partition or blocksize: partitions of about this much motion (a 50-s take at
# 120 fps is 4 MB, about 30 ms of work, so a partition is about a quarter of a second: long beside
# Dask's own cost per task, short beside a job), and at least this many per worker thread, so that
# small archives still use every thread and the last tasks even out.
_DEFAULT_BLOCKSIZE = 32 * 2**20
_PARTITIONS_PER_THREAD = 4


def _threads() -> int:
    """Worker threads of the current Dask client, or this machine's cores without one."""
    try:
        from distributed import default_client
        client = default_client()
    except (ImportError, ValueError):
        return os.cpu_count() or 1
    # The scheduler's totals alone; an asynchronous client answers from its cache without waiting.
    return max(1, int(client.scheduler_info(n_workers=0).get("total_threads") or 1))


def _batches(items: List[_Item], sizes: List[int], files_per_partition: Optional[int],
             blocksize: Union[int, str, None]) -> List[List[_Item]]:
    """The files cut into partitions in their order: `files_per_partition` at a time, or by size."""
    if files_per_partition is not None:
        if blocksize is not None:
            raise ValueError("files_per_partition and blocksize: expected one of them, found both")
        if not (isinstance(files_per_partition, int) and not isinstance(files_per_partition, bool) and files_per_partition >= 1):
            raise ValueError(f"files_per_partition: expected a whole number of at least 1, found {files_per_partition!r}")
        return [items[i:i + files_per_partition] for i in range(0, len(items), files_per_partition)]
    total = sum(sizes)
    if blocksize is None:
        count = max(-(-total // _DEFAULT_BLOCKSIZE), min(len(items), _PARTITIONS_PER_THREAD * _threads()))
    else:
        try:
            target = dask.utils.parse_bytes(blocksize) if isinstance(blocksize, str) else blocksize
        except ValueError:
            target = None
        if not (isinstance(target, int) and not isinstance(target, bool) and target >= 1):
            raise ValueError(f"blocksize: expected a size in bytes of at least 1 (e.g. 32000000 or \"32MiB\"), found {blocksize!r}")
        count = -(-total // target)
    # A new partition starts once the files so far reach the next share of the total.
    share = total / max(1, count)
    batches: List[List[_Item]] = [[]]
    filled = 0
    for item, size in zip(items, sizes):
        if batches[-1] and filled >= share * len(batches):
            batches.append([])
        batches[-1].append(item)
        filled += size
    return batches if batches[0] else []


def _split(options: Dict[str, Any]) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    input_options = {k: options[k] for k in _INPUT_KEYS if k in options}
    pipeline = {k: v for k, v in options.items() if k not in _INPUT_KEYS}
    _core.validate_options(pipeline)   # a value that cannot work fails here, before any file is read
    if isinstance(input_options.get("joints"), str):
        input_options["joints"] = input_options["joints"].replace(",", " ").split()
    return input_options, pipeline


def segments(urlpath_or_list: Union[str, "os.PathLike[str]", Sequence[str]], *, storage_options: Optional[Dict[str, Any]] = None,
             shared_behaviours: bool = False, files_per_partition: Optional[int] = None,
             blocksize: Union[int, str, None] = None, **options: Any) -> "dd.DataFrame":
    """One row per segment of every file, as a lazy ``dask.dataframe.DataFrame`` of :data:`SCHEMA`.

    urlpath_or_list: an fsspec URL or path, a glob (``"s3://lab/**/*.amc"``), or a list of them;
    storage_options: for fsspec (credentials, ``anon=True`` ...); shared_behaviours: one behaviour
    space for the whole archive, as ``mocapseg-cli --shared-behaviours``; blocksize: bytes of motion
    files per partition, i.e. per Dask task (an int or a string such as ``"64MiB"``; by default
    32 MiB, but at least four partitions per worker thread of the current client, or per core without
    one, when there are that many files: a task costs Dask milliseconds, a 50-s take about 30 ms of
    work); files_per_partition: a count of files per partition instead (1: every file its own task);
    options: as :func:`mocapseg.segment`. Files keep their order across partitions. Raises
    TypeError or :class:`mocapseg.Error` for an option that cannot work, ValueError for both
    blocksize and files_per_partition or a value of either that cannot work, and FileNotFoundError
    when nothing matches, before anything runs; bad files give error rows.
    """
    input_options, pipeline = _split(options)
    fs, items, sizes = _items(urlpath_or_list, storage_options, input_options.pop("asf", None))
    batches = _batches(items, sizes, files_per_partition, blocksize)
    meta = _empty(SCHEMA)
    if not shared_behaviours:
        return dd.from_map(_segment_partition, batches, args=(fs, pipeline, input_options), meta=meta,
                           label="segment-files", enforce_metadata=False)
    results = [dask.delayed(_segment_batch, pure=True)(batch, fs, pipeline, input_options,
                                                        dask_key_name=f"segment-files-{dask.base.tokenize(batch, pipeline, input_options)}")
               for batch in batches]
    level = [dask.delayed(_summaries_of, pure=True)(r) for r in results]
    while len(level) > 1:   # a tree: no task waits on more than _GATHER_FAN_IN others
        level = [dask.delayed(_gather, pure=True)(*level[i:i + _GATHER_FAN_IN]) for i in range(0, len(level), _GATHER_FAN_IN)]
    ids = dask.delayed(_group, pure=True)(pipeline, *level)
    starts = np.cumsum([0] + [len(b) for b in batches])
    return dd.from_delayed([dask.delayed(_with_ids, pure=True)(r, ids[int(starts[i]):int(starts[i + 1])]) for i, r in enumerate(results)],
                           meta=meta, verify_meta=False)


def cuts(urlpath_or_list: Union[str, "os.PathLike[str]", Sequence[str]], *,
         storage_options: Optional[Dict[str, Any]] = None, shared_behaviours: bool = False,
         files_per_partition: Optional[int] = None, blocksize: Union[int, str, None] = None, **options: Any) -> "dd.DataFrame":
    """One row per cut of every file, as a lazy ``dask.dataframe.DataFrame`` of :data:`CUTS_SCHEMA`;
    arguments as :func:`segments`."""
    table = segments(urlpath_or_list, storage_options=storage_options, shared_behaviours=shared_behaviours,
                     files_per_partition=files_per_partition, blocksize=blocksize, **options)
    return table.map_partitions(_cuts_of, meta=_empty(CUTS_SCHEMA))
