#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Leave-one-recording-out and sensitivity tables on the four development recordings (issue 11), and
# the derived sets made from them (tests/derived_sets.hpp: trimmed takes, shortened behaviours, splice
# controls, subtle changes, 30 fps): builds the validator and runs the ctest label "validate", which
# `make test` leaves out.
# Usage: scripts/validate.sh [BUILD_DIR]   (default build; needs ../shared/data)
set -euo pipefail
build=${1:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target mocapseg-validate
ctest --test-dir "$build" -L validate --output-on-failure --verbose | sed -n 's/^[0-9]*: //p'
