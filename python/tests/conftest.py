# SPDX-License-Identifier: MIT
"""Paths the tests share: the bundled sample, the CMU recordings (../shared/data/cmu86, or
MOCAPSEG_CMU_DATA; the exercise routines in ../shared/data/cmu-exercise, or MOCAPSEG_EXERCISE_DATA)
and the CLI (MOCAPSEG_CLI, set by ctest)."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "data" / "sample.amc"
SAMPLE_TRUTH = ROOT / "data" / "sample_truth.tsv"
CMU = pathlib.Path(os.environ.get("MOCAPSEG_CMU_DATA", ROOT.parent / "shared" / "data" / "cmu86"))
EXERCISE = pathlib.Path(os.environ.get("MOCAPSEG_EXERCISE_DATA", ROOT.parent / "shared" / "data" / "cmu-exercise"))


@pytest.fixture
def cmu():
    if not (CMU / "86_01.amc").exists():
        pytest.skip(f"CMU recordings not found in {CMU} (set MOCAPSEG_CMU_DATA)")
    return CMU


@pytest.fixture
def exercise():
    if not (EXERCISE / "13_29.amc").exists():
        pytest.skip(f"exercise recordings not found in {EXERCISE} (set MOCAPSEG_EXERCISE_DATA)")
    return EXERCISE


def run_cli(*args):
    """The CLI's parsed JSON for `args`; skips when MOCAPSEG_CLI is not set."""
    cli = os.environ.get("MOCAPSEG_CLI")
    if not cli:
        pytest.skip("MOCAPSEG_CLI is not set (ctest sets it to the built mocapseg-cli)")
    out = subprocess.run([cli, *map(str, args)], check=True, capture_output=True, text=True).stdout
    return json.loads(out)
