#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Proves mocapseg builds inside another project (add_subdirectory, as FetchContent does): builds
# tests/consumer with this tree as its subdirectory and runs it; only the library may be built.
set -euo pipefail
cd "$(dirname "$0")/.."
consumer_build=$(mktemp -d)
trap 'rm -rf "$consumer_build"' EXIT
# Unoptimised: this proves the build works there, and the consumer's one short run needs no speed.
cmake -S tests/consumer -B "$consumer_build" -DCMAKE_BUILD_TYPE= -DMOCAPSEG_SOURCE_DIR="$PWD" >/dev/null
cmake --build "$consumer_build" -j "${JOBS:-$(nproc)}" >/dev/null
"$consumer_build/consumer"
if [ -e "$consumer_build/mocapseg/apps" ] || [ -e "$consumer_build/mocapseg/tests" ]; then
  echo "check-subproject: apps or tests were configured inside another project" >&2
  exit 1
fi
echo "subproject: mocapseg built with add_subdirectory, library only"
