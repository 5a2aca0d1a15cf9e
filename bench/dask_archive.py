# SPDX-License-Identifier: MIT
"""Benchmark of mocapseg.dask against mocapseg-cli -j N on one synthetic archive, in the same run.

    build/venv/bin/python bench/dask_archive.py                       # 200 files of 6,000 frames, 2 workers
    build/venv/bin/python bench/dask_archive.py --files 50 --frames 3600 --workers 2 --keep /tmp/archive

Writes the archive with mocapseg-synth (each file its own seed and sequence, in its own folder with
its skeleton, as a CMU subject folder would be), then times, on the same files:
  - ``mocapseg-cli -j N`` on every file (one process, N threads; the JSON goes to /dev/null);
  - ``mocapseg.dask.segments(glob).compute()`` on a LocalCluster of N single-threaded worker
    processes, started (and warmed) before the clock starts, with one file a partition and then
    ``--batch`` files a partition, and on one worker process of N threads;
and prints each one's wall time, files/s and frames/s, the ratio Dask / CLI (the target is at most
1.3), and checks that both found the same number of segments. With ``--grouping 1000,2000`` it also
times what ``shared_behaviours=True`` adds at those archive sizes: the archive's own segment summaries,
repeated to that many recordings, gathered (their bytes) and grouped once (``group_summaries``, the
code behind ``--shared-behaviours``), for extrapolating to larger archives. Not run by ``make test``
(it takes a minute or more); README "Archives" records its results.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
SEQUENCES = ["walk,jump,punch", "squat,arm_circle,walk", "leg_kick,walk,jump", "punch,squat,leg_kick,arm_circle"]


def write_archive(folder: pathlib.Path, synth: pathlib.Path, files: int, frames: int) -> list:
    paths = []
    for i in range(files):
        take = folder / f"s{i:03d}"
        path = take / f"s{i:03d}_01.amc"
        if not path.exists():
            subprocess.run([str(synth), "--out-dir", str(take), "--name", f"s{i:03d}_01", "--frames", str(frames),
                            "--seed", str(i + 1), "--sequence", SEQUENCES[i % len(SEQUENCES)]],
                           check=True, capture_output=True)
            (take / f"s{i:03d}_01_truth.tsv").unlink()
        paths.append(str(path))
    return paths


def report(name: str, seconds: float, files: int, frames: int) -> None:
    print(f"{name:<34} {seconds:8.2f} s  {files / seconds:8.1f} files/s  {frames / seconds:12,.0f} frames/s")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(ROOT / "build"), help="the build folder (mocapseg-cli, mocapseg-synth, python/)")
    parser.add_argument("--files", type=int, default=200)
    parser.add_argument("--frames", type=int, default=6000, help="frames per file (120 fps)")
    parser.add_argument("--workers", type=int, default=2, help="Dask workers and CLI -j")
    parser.add_argument("--batch", type=int, default=10, help="files a partition in the second Dask run")
    parser.add_argument("--keep", help="write (or reuse) the archive here instead of a temporary folder")
    parser.add_argument("--grouping", default="", help="archive sizes (comma-separated) to time shared behaviours at")
    args = parser.parse_args()

    build = pathlib.Path(args.build)
    sys.path.insert(0, str(build / "python"))
    import distributed
    import mocapseg.dask

    cli, synth = build / "apps" / "mocapseg-cli", build / "apps" / "mocapseg-synth"
    with tempfile.TemporaryDirectory(prefix="mocapseg-archive-") as scratch:
        folder = pathlib.Path(args.keep or scratch)
        folder.mkdir(parents=True, exist_ok=True)
        start = time.perf_counter()
        paths = write_archive(folder, synth, args.files, args.frames)
        total_frames = args.files * args.frames
        size = sum(os.path.getsize(p) for p in paths)
        print(f"archive: {args.files} files x {args.frames:,} frames = {total_frames:,} frames, {size / 1e6:,.0f} MB "
              f"(written in {time.perf_counter() - start:.1f} s); load {os.getloadavg()[0]:.1f}")

        start = time.perf_counter()
        with open(os.devnull, "w") as devnull:
            run = subprocess.run([str(cli), "-j", str(args.workers), "--no-progress", *paths], stdout=subprocess.PIPE,
                                 stderr=devnull, text=True)
        cli_seconds = time.perf_counter() - start
        if run.returncode != 0:
            print(f"mocapseg-cli failed with exit code {run.returncode}", file=sys.stderr)
            return 1
        cli_segments = sum(len(r["segments"]) for r in json.loads(run.stdout))
        report(f"mocapseg-cli -j {args.workers}", cli_seconds, args.files, total_frames)

        env_path = str(build / "python")
        os.environ["PYTHONPATH"] = env_path + os.pathsep + os.environ.get("PYTHONPATH", "")
        started = time.perf_counter()
        with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, distributed.Client(cluster):
            mocapseg.dask.segments(paths[0]).compute()   # every worker imports mocapseg before the clock starts
            mocapseg.dask.segments(paths[:args.workers]).compute()
            up = time.perf_counter() - started
            start = time.perf_counter()
            table = mocapseg.dask.segments(folder.as_posix() + "/*/*.amc").compute()
            dask_seconds = time.perf_counter() - start
            start = time.perf_counter()
            batched = mocapseg.dask.segments(folder.as_posix() + "/*/*.amc", files_per_partition=args.batch).compute()
            batched_seconds = time.perf_counter() - start
        # The same on threads of one worker process: the C++ work releases the GIL.
        with distributed.LocalCluster(n_workers=1, threads_per_worker=args.workers, processes=False,
                                      dashboard_address=":0") as cluster, distributed.Client(cluster):
            mocapseg.dask.segments(paths[:args.workers]).compute()
            start = time.perf_counter()
            threaded = mocapseg.dask.segments(folder.as_posix() + "/*/*.amc").compute()
            threaded_seconds = time.perf_counter() - start
        errors = table["error"].dropna()
        if len(errors):
            print(f"mocapseg.dask: {len(errors)} files failed, the first: {errors.iloc[0]}", file=sys.stderr)
            return 1
        report(f"mocapseg.dask, {args.workers} worker processes", dask_seconds, args.files, total_frames)
        report(f"  the same, {args.batch} files a partition", batched_seconds, args.files, total_frames)
        report(f"mocapseg.dask, 1 process, {args.workers} threads", threaded_seconds, args.files, total_frames)
        print(f"(the cluster took {up:.1f} s to start and warm, not counted)")
        for name, seconds in (("processes, 1 file a partition", dask_seconds),
                              (f"processes, {args.batch} files a partition", batched_seconds),
                              ("threads, 1 file a partition", threaded_seconds)):
            ratio = seconds / cli_seconds
            print(f"Dask ({name}) / CLI wall time: {ratio:.2f} (target at most 1.3): "
                  f"{'met' if ratio <= 1.3 else 'NOT met'}")
        if not len(table) == len(batched) == len(threaded) == cli_segments:
            print(f"segment counts differ: Dask {len(table)}, {len(batched)}, {len(threaded)}, CLI {cli_segments}",
                  file=sys.stderr)
            return 1
        print(f"segments: {cli_segments} from both")
        if args.grouping:
            time_grouping(paths, [int(n) for n in args.grouping.split(",")])
    return 0


def time_grouping(paths: list, sizes: list) -> None:
    from mocapseg import _core

    summaries = [_core.segment_summaries(_core.fit_file(p, {}, None, None, None, None).segment()) for p in paths]
    for n in sizes:
        archive = [summaries[i % len(summaries)] for i in range(n)]
        gathered = sum(a.nbytes for s in archive for a in s)
        segments = sum(len(s[0]) for s in archive)
        start = time.perf_counter()
        ids = _core.group_summaries(archive, {})
        seconds = time.perf_counter() - start
        behaviours = len({int(i) for file_ids in ids for i in file_ids})
        print(f"shared behaviours, {n:,} files: {segments:,} segments, {gathered / 1e6:,.1f} MB of summaries gathered, "
              f"grouped in {seconds:.2f} s into {behaviours} behaviours")


if __name__ == "__main__":
    sys.exit(main())
