#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Makes the virtual environment the Blender tests make their FBX and glTF files in: VENV (default
# build/blender-venv) gets `bpy` (Blender as a Python module) from PyPI. Idempotent. bpy is built for
# one Python version at a time (Blender 4.x and 5.x: Python 3.11), so where it cannot be installed
# this exits 3 with the reason on stderr, and the tests that need it skip saying so.
set -uo pipefail
venv=${1:-build/blender-venv}
python=${PYTHON:-python3}

if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c "import bpy" 2>/dev/null; then
  exit 0
fi
if ! { [ -x "$venv/bin/python" ] || "$python" -m venv "$venv"; }; then
  echo "blender-venv: cannot make a virtual environment with $python" >&2
  exit 3
fi
echo "installing bpy (Blender) into $venv"
if ! log=$("$venv/bin/python" -m pip install --quiet --disable-pip-version-check bpy 2>&1); then
  echo "blender-venv: pip cannot install bpy for $("$venv/bin/python" -V 2>&1): $(tail -n 1 <<<"$log")" >&2
  exit 3
fi
"$venv/bin/python" -c "import bpy" >/dev/null 2>&1 || { echo "blender-venv: bpy installed but does not import" >&2; exit 3; }
