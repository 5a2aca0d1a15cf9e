# SPDX-License-Identifier: MIT
"""Benchmark of mocapseg.dask against mocapseg-cli -j N on one synthetic archive, in the same run.

    build/venv/bin/python bench/dask_archive.py                       # 200 files of 6,000 frames, 2 workers
    build/venv/bin/python bench/dask_archive.py --files 50 --frames 3600 --workers 2 --keep /tmp/archive

Writes the archive with mocapseg-synth (each file its own seed and sequence, in its own folder with
its skeleton, as a CMU subject folder would be), then times, on the same files:
  - ``mocapseg-cli -j N`` on every file (one process, N threads; the JSON goes to /dev/null);
  - ``mocapseg.dask.segments(glob).compute()`` on a LocalCluster of N single-threaded worker
    processes, started (and warmed) before the clock starts, with the default partitions (about
    32 MiB of files each) and then one file a partition, and on one worker process of N threads;
in alternating rounds (``--rounds``, so that a slow spell of a shared machine slows every kind alike),
and prints each one's median wall time, files/s and frames/s, the ratio Dask / CLI (the target is at
most 1.3), and checks that every run found the same number of segments. With ``--grouping 1000,2000`` it also
times what ``shared_behaviours=True`` adds at those archive sizes: the archive's own segment summaries,
repeated to that many recordings, gathered (their bytes) and grouped once (``group_summaries``, the
code behind ``--shared-behaviours``), for extrapolating to larger archives. Not run by ``make test``
(it takes a minute or more); README "Archives" records its results.
"""
import argparse
import json
import os
import pathlib
import statistics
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


def report(name: str, seconds: float, files: int, frames: int, spread: str = "") -> None:
    print(f"{name:<34} {seconds:8.2f} s  {files / seconds:8.1f} files/s  {frames / seconds:12,.0f} frames/s{spread}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(ROOT / "build"), help="the build folder (mocapseg-cli, mocapseg-synth, python/)")
    parser.add_argument("--files", type=int, default=200)
    parser.add_argument("--frames", type=int, default=6000, help="frames per file (120 fps)")
    parser.add_argument("--workers", type=int, default=2, help="Dask workers and CLI -j")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of every run; medians are reported")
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

        glob = folder.as_posix() + "/*/*.amc"
        os.environ["PYTHONPATH"] = str(build / "python") + os.pathsep + os.environ.get("PYTHONPATH", "")

        def run_cli() -> int:
            with open(os.devnull, "w") as devnull:
                run = subprocess.run([str(cli), "-j", str(args.workers), "--no-progress", *paths], stdout=subprocess.PIPE,
                                     stderr=devnull, text=True)
            if run.returncode != 0:
                raise SystemExit(f"mocapseg-cli failed with exit code {run.returncode}")
            return sum(len(r["segments"]) for r in json.loads(run.stdout))

        def run_dask(files=glob, **partitioning) -> int:
            table = mocapseg.dask.segments(files, **partitioning).compute()
            errors = table["error"].dropna()
            if len(errors):
                raise SystemExit(f"mocapseg.dask: {len(errors)} files failed, the first: {errors.iloc[0]}")
            return len(table)

        seconds = {}
        counts = {}

        def timed(name: str, run, *a, **k) -> None:
            start = time.perf_counter()
            counts.setdefault(name, set()).add(run(*a, **k))
            seconds.setdefault(name, []).append(time.perf_counter() - start)

        processes = f"mocapseg.dask, {args.workers} worker processes"
        single = "  the same, 1 file a partition"
        threads = f"mocapseg.dask, 1 process, {args.workers} threads"
        with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, distributed.Client(cluster):
            started = time.perf_counter()
            run_dask(paths[:args.workers], files_per_partition=1)   # every worker imports mocapseg first
            up = time.perf_counter() - started
            for _ in range(args.rounds):
                timed(f"mocapseg-cli -j {args.workers}", run_cli)
                timed(processes, run_dask)
                timed(single, run_dask, files_per_partition=1)
        # The same on threads of one worker process: the C++ work releases the GIL.
        with distributed.LocalCluster(n_workers=1, threads_per_worker=args.workers, processes=False,
                                      dashboard_address=":0") as cluster, distributed.Client(cluster):
            run_dask(paths[:args.workers], files_per_partition=1)
            for _ in range(args.rounds):
                timed(f"mocapseg-cli -j {args.workers}", run_cli)
                timed(threads, run_dask)
        median = {name: statistics.median(times) for name, times in seconds.items()}
        cli_name = f"mocapseg-cli -j {args.workers}"
        print(f"median of {args.rounds} rounds (CLI: {2 * args.rounds}), in alternation; load {os.getloadavg()[0]:.1f}")
        for name in (cli_name, processes, single, threads):
            report(name, median[name], args.files, total_frames, f"  ({min(seconds[name]):.2f}-{max(seconds[name]):.2f} s)")
        print(f"(the first call, which imports mocapseg on every worker, took {up:.1f} s; not counted)")
        for name, label in ((processes, "processes, default partitions"), (single, "processes, 1 file a partition"),
                            (threads, "threads, default partitions")):
            ratio = median[name] / median[cli_name]
            print(f"Dask ({label}) / CLI wall time: {ratio:.2f} (target at most 1.3): {'met' if ratio <= 1.3 else 'NOT met'}")
        found = set().union(*counts.values())
        if len(found) != 1:
            print(f"segment counts differ between runs: {sorted(found)}", file=sys.stderr)
            return 1
        print(f"segments: {found.pop()} from every run")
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
