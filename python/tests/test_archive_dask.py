# SPDX-License-Identifier: MIT
"""mocapseg.dask against mocapseg-cli: the same segments, scores, errors and shared behaviours on
the four development recordings plus a broken file and an AMC without a skeleton, on a cluster of
worker processes reached by its scheduler's address; memory:// storage on a threaded client; a
Parquet round trip that keeps the schema; a 1,000,000-frame recording under a 300 MB worker limit."""
import json
import os
import pathlib
import resource
import shutil
import subprocess

import pytest

dd = pytest.importorskip("dask.dataframe", reason="mocapseg.dask needs the dask extra (scripts/python-venv.sh installs it)")
distributed = pytest.importorskip("distributed")
fsspec = pytest.importorskip("fsspec")
pytest.importorskip("pyarrow")

import dask  # noqa: E402
import pandas as pd  # noqa: E402  (after the skips: pandas comes with dask[dataframe])

import mocapseg  # noqa: E402
import mocapseg.dask  # noqa: E402
from conftest import CMU, EXERCISE, ROOT, SAMPLE  # noqa: E402

SAMPLE_ASF = ROOT / "data" / "sample.asf"


def cli():
    path = os.environ.get("MOCAPSEG_CLI")
    if not path:
        pytest.skip("MOCAPSEG_CLI is not set (ctest sets it to the built mocapseg-cli)")
    return path


def cli_results(*args):
    """The CLI's JSON array for several files (exit 1 when some fail, which these tests expect)."""
    run = subprocess.run([cli(), *map(str, args)], capture_output=True, text=True)
    assert run.returncode in (0, 1), run.stderr
    return json.loads(run.stdout)


def rows_by_input(table):
    return {name: group.reset_index(drop=True) for name, group in table.groupby("input", sort=False)}


def same_as_cli(result, rows):
    """Every segment of a CLI result, in order, with its behaviour and the score of the cut that starts it."""
    assert rows["error"].isna().all()
    assert rows["start_frame"].tolist() == [s["start_frame"] for s in result["segments"]]
    assert rows["end_frame"].tolist() == [s["end_frame"] for s in result["segments"]]
    assert rows["behaviour"].tolist() == [s["behaviour"] for s in result["segments"]]
    assert rows["behaviour_name"].tolist() == [f"B{s['behaviour']}" for s in result["segments"]]
    assert pd.isna(rows["score"][0])
    assert rows["score"][1:].tolist() == pytest.approx([c["score"] for c in result["cuts"]], abs=1e-9)
    assert (rows["frames"] == result["frames"]).all() and (rows["fps"] == result["fps"]).all()
    assert (rows["method"] == "kernel").all()


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    """The four development recordings where they are, a broken AMC beside its skeleton, and an AMC
    in a folder without any skeleton."""
    recordings = [CMU / "86_01.amc", CMU / "86_09.amc", EXERCISE / "13_29.amc", EXERCISE / "14_14.amc"]
    if not all(p.exists() for p in recordings):
        pytest.skip(f"development recordings not found in {CMU} and {EXERCISE}")
    broken_dir = tmp_path_factory.mktemp("broken")
    shutil.copy(SAMPLE_ASF, broken_dir / "sample.asf")
    lines = SAMPLE.read_text().splitlines(keepends=True)
    lines[6] = "ltibia not-a-number\n"   # line 7
    (broken_dir / "sample_02.amc").write_text("".join(lines))
    lonely_dir = tmp_path_factory.mktemp("lonely")
    shutil.copy(SAMPLE, lonely_dir / "12_01.amc")
    return [str(p) for p in recordings] + [str(broken_dir / "sample_02.amc"), str(lonely_dir / "12_01.amc")]


@pytest.fixture(scope="module")
def process_cluster():
    """Two worker processes of one thread each, reached as a remote cluster is, by address."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        with distributed.Client(cluster.scheduler_address) as client:
            yield client


def test_worker_processes_give_the_cli_segments_and_one_error_row_per_bad_file(archive, process_cluster):
    expected = cli_results(*archive)
    table = mocapseg.dask.segments(archive).compute()
    assert list(table.columns) == list(mocapseg.dask.SCHEMA)
    assert {c: str(t) for c, t in table.dtypes.items()} == mocapseg.dask.SCHEMA
    by_input = rows_by_input(table)
    assert list(by_input) == archive   # in the order given
    for path, result in zip(archive, expected):
        rows = by_input[path]
        if "error" in result:
            # The library names options by key (Python's keyword), the CLI by its flag.
            assert len(rows) == 1 and rows["error"][0].replace("option 'asf'", "--asf") == result["error"]
            assert rows.drop(columns=["input", "method", "error"]).isna().all(axis=None)
        else:
            same_as_cli(result, rows)
    errors = table["error"].dropna().tolist()
    assert len(errors) == 2
    assert errors[0].startswith(archive[4] + ":7: ")
    assert errors[1].startswith(archive[5] + ": no skeleton found")

    cut_table = mocapseg.dask.cuts(archive).compute()
    assert {c: str(t) for c, t in cut_table.dtypes.items()} == mocapseg.dask.CUTS_SCHEMA
    for path, result in zip(archive, expected):
        rows = cut_table[cut_table["input"] == path].reset_index(drop=True)
        if "error" in result:
            assert [e.replace("option 'asf'", "--asf") for e in rows["error"]] == [result["error"]]
            continue
        assert rows["frame"].tolist() == [c["frame"] for c in result["cuts"]]
        assert rows["time_s"].tolist() == pytest.approx([c["time_s"] for c in result["cuts"]])
        behaviours = [s["behaviour"] for s in result["segments"]]
        assert rows["behaviour_before"].tolist() == behaviours[:-1]
        assert rows["behaviour_after"].tolist() == behaviours[1:]


def test_shared_behaviours_equal_the_clis(archive, process_cluster):
    expected = cli_results("--shared-behaviours", *archive)
    table = mocapseg.dask.segments(archive, shared_behaviours=True).compute()
    by_input = rows_by_input(table)
    for path, result in zip(archive, expected):
        if "error" not in result:
            same_as_cli(result, by_input[path])
    # One space: the behaviours of the two exercise routines are named alike across the subjects.
    both = set(by_input[archive[2]]["behaviour"]) & set(by_input[archive[3]]["behaviour"])
    assert len(both) >= 2
    # Several files to a partition: the same table.
    batched = mocapseg.dask.segments(archive, shared_behaviours=True, files_per_partition=4).compute()
    pd.testing.assert_frame_equal(batched.reset_index(drop=True), table.reset_index(drop=True))


def partition_inputs(table):
    """The inputs of each partition, in order."""
    return [list(dict.fromkeys(part["input"])) for part in dask.compute(*table.to_delayed())]


def test_files_are_grouped_into_partitions_by_size_or_count_keeping_their_order(archive, process_cluster):
    one_each = mocapseg.dask.segments(archive, files_per_partition=1)
    assert partition_inputs(one_each) == [[p] for p in archive]
    expected = one_each.compute().reset_index(drop=True)
    for partitioning, parts in (({"files_per_partition": 4}, [archive[:4], archive[4:]]),
                                ({"blocksize": "1GiB"}, [archive]),   # all of them in one
                                ({"blocksize": 1}, [[p] for p in archive]),   # every file over the size alone
                                ({}, [[p] for p in archive])):   # 30 MB in all, but 4 partitions a thread (2 here)
        table = mocapseg.dask.segments(archive, **partitioning)
        assert partition_inputs(table) == parts, partitioning
        pd.testing.assert_frame_equal(table.compute().reset_index(drop=True), expected)


def test_by_default_an_archive_of_equal_files_fills_four_partitions_a_thread():
    memory = fsspec.filesystem("memory")
    takes = [f"memory:///equal/sample_{i:02d}.amc" for i in range(1, 25)]   # as fsspec names them
    memory.pipe({"/equal/sample.asf": SAMPLE_ASF.read_bytes(), **{t[len("memory://"):]: SAMPLE.read_bytes() for t in takes}})
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=":0"):
        table = mocapseg.dask.segments("memory://equal/*.amc")   # 2 threads: 8 partitions of 3 files
        assert partition_inputs(table) == [takes[i:i + 3] for i in range(0, 24, 3)]
        assert table["error"].isna().all().compute()


def test_partitioning_that_cannot_work_is_refused_before_anything_runs(archive):
    for partitioning, message in (({"files_per_partition": 0}, "files_per_partition: expected a whole number"),
                                  ({"files_per_partition": True}, "files_per_partition: expected a whole number"),
                                  ({"blocksize": 0}, "blocksize: expected a size in bytes"),
                                  ({"blocksize": "lots"}, "blocksize: expected a size in bytes"),
                                  ({"blocksize": "32MiB", "files_per_partition": 2}, "expected one of them, found both")):
        with pytest.raises(ValueError, match=message):
            mocapseg.dask.segments(archive, **partitioning)


def test_a_glob_over_a_folder_finds_the_skeleton_through_the_same_file_system(archive, process_cluster):
    url = "file://" + str(pathlib.Path(archive[0]).parent) + "/86_0*.amc"
    table = mocapseg.dask.segments(url, penalty_s=2.0).compute()
    expected = cli_results("--penalty-s", 2, *archive[:2])
    by_input = rows_by_input(table)
    assert list(by_input) == ["file://" + p for p in archive[:2]]
    for path, result in zip(archive[:2], expected):
        same_as_cli(result, by_input["file://" + path])


def test_options_that_cannot_work_fail_before_anything_runs(archive):
    with pytest.raises(mocapseg.Error, match="median_window"):
        mocapseg.dask.segments(archive, method="paper", median_window=4)
    with pytest.raises(TypeError, match="unknown option 'wobble'"):
        mocapseg.dask.cuts(archive, wobble=1)
    with pytest.raises(FileNotFoundError):
        mocapseg.dask.segments("memory://nothing-here/*.amc")


def test_memory_storage_on_a_threaded_client_and_a_parquet_round_trip(tmp_path):
    memory = fsspec.filesystem("memory")
    memory.pipe({"/takes/sample.asf": SAMPLE_ASF.read_bytes(), "/takes/sample_01.amc": SAMPLE.read_bytes(),
                 "/takes/sample_02.amc": SAMPLE.read_bytes()[:2000]})   # cut off inside a frame
    expected = mocapseg.segment(SAMPLE)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=":0"):
        table = mocapseg.dask.segments("memory://takes/*.amc")
        table.to_parquet(tmp_path / "segments.parquet")
        computed = table.compute()
    by_input = rows_by_input(computed)
    good, cut_off = (by_input[memory.unstrip_protocol(f"/takes/sample_0{i}.amc")] for i in (1, 2))
    assert good["start_frame"].tolist() == expected.segments["start_frame"].tolist()
    assert good["behaviour"].tolist() == expected.segments["behaviour"].tolist()
    assert good["input"][0].startswith("memory://") and good["input"][0].endswith("/takes/sample_01.amc")
    assert len(cut_off) == 1 and cut_off["error"][0].startswith(cut_off["input"][0] + ":")

    back = pd.read_parquet(tmp_path / "segments.parquet").reset_index(drop=True)
    assert {c: str(t) for c, t in back.dtypes.items()} == mocapseg.dask.SCHEMA
    pd.testing.assert_frame_equal(back, computed.reset_index(drop=True))


def test_a_million_frames_under_a_300_mb_worker_limit(tmp_path):
    synth = pathlib.Path(cli()).parent / "mocapseg-synth"
    subprocess.run([str(synth), "--out-dir", str(tmp_path), "--name", "long", "--frames", "1000000"], check=True,
                   capture_output=True)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, memory_limit="300MB",
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as client:
        before = set(client.scheduler_info()["workers"])
        rows = mocapseg.dask.segments(str(tmp_path / "long.amc")).compute()
        after = set(client.scheduler_info()["workers"])
        peaks = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
    (tmp_path / "long.amc").unlink()   # 800 MB
    assert rows["error"].isna().all(), rows["error"].dropna().tolist()
    assert rows["end_frame"].iloc[-1] == 1_000_000
    assert before == after   # the same worker: never restarted for memory
    [peak] = peaks.values()
    assert peak < 300e6, f"the worker's peak resident memory was {peak / 1e6:.0f} MB"
