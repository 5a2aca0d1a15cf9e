#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Makes the virtual environment the Python package is built and tested in: VENV (default
# build/venv) sees the system's site-packages and gets nanobind and scikit-build-core from PyPI,
# plus numpy and pytest when the system lacks them, and the `dask` extra (dask[dataframe],
# distributed, fsspec, pyarrow, as pyproject.toml lists it) so that the tests of mocapseg.dask run.
# Idempotent; fails (never skips) when a package cannot be installed, e.g. without a network.
set -euo pipefail
venv=${1:-build/venv}
python=${PYTHON:-python3}

if [ ! -x "$venv/bin/python" ]; then
  "$python" -m venv --system-site-packages "$venv"
fi
need=()
"$venv/bin/python" -c "import nanobind" 2>/dev/null || need+=(nanobind)
"$venv/bin/python" -c "import scikit_build_core" 2>/dev/null || need+=(scikit-build-core)
"$venv/bin/python" -c "import numpy" 2>/dev/null || need+=(numpy)
"$venv/bin/python" -c "import pytest" 2>/dev/null || need+=(pytest)
# The dask extra of pyproject.toml; the base package needs none of it.
"$venv/bin/python" -c "import dask.dataframe, distributed, fsspec, pyarrow" 2>/dev/null ||
  need+=("dask[dataframe]" distributed fsspec pyarrow)
[ ${#need[@]} -eq 0 ] && exit 0
echo "installing into $venv: ${need[*]}"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${need[@]}"
