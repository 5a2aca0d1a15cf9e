#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fuzzes the ASF, AMC, BVH, truth and joint-map readers, the scene reader (FBX, glTF, Collada
# through Assimp), the whole pipeline and the CLI's output and option planning with libFuzzer under
# ASan + UBSan:
# builds fuzz/ with clang into build-fuzz/ (outside the CMake test build), then runs each harness
# for SECONDS (default 60). Fails on any crash, leak, timeout (one input > 10 s), memory use
# > 2048 MB or sanitizer report; the input at fault is saved as build-fuzz/artifacts/<harness>-*.
# Installs nothing (scripts/install-deps.sh provides clang and libclang-rt-14-dev).
#
#   scripts/fuzz.sh              # 60 s for each of asf amc bvh segment truth joint_map plan scene
#   scripts/fuzz.sh 300 amc bvh  # 5 min each, two harnesses
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
[ $# -gt 0 ] && shift
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(asf amc bvh segment truth joint_map plan scene)
build=${FUZZ_BUILD:-build-fuzz}

if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ not found; run scripts/install-deps.sh" >&2
  exit 1
fi
cmake -S fuzz -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE= >/dev/null
if ! cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1; then
  cat "$build/build.log" >&2
  echo "fuzz.sh: building the harnesses failed" >&2
  exit 1
fi

# Inputs the pipeline harness must name by extension go here, not into /dev/shm for good.
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export MOCAPSEG_FUZZ_TMP="$scratch"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

mkdir -p "$build/artifacts"
failed=()
for harness in "${harnesses[@]}"; do
  binary="$build/fuzz-$harness"
  [ -x "$binary" ] || { echo "fuzz.sh: no harness '$harness' (expected $binary)" >&2; exit 1; }
  corpus="$build/corpus/$harness"   # grows from run to run; the seeds in fuzz/corpus stay as they are
  log="$build/$harness.log"
  mkdir -p "$corpus"
  max_len=8192
  [ "$harness" = segment ] && max_len=12288   # a dozen frames of the sample skeleton
  [ "$harness" = scene ] && max_len=32768     # Blender's smallest FBX (two bones, three frames) is 29 kB
  # A harness's LeakSanitizer suppressions (fuzz/scene.lsan: leaks allocated inside Assimp).
  suppressions=""
  [ -f "fuzz/$harness.lsan" ] && suppressions="suppressions=$PWD/fuzz/$harness.lsan:print_suppressions=0"
  status=ok
  LSAN_OPTIONS="${suppressions}${LSAN_OPTIONS:+:$LSAN_OPTIONS}" "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
    -dict="fuzz/$harness.dict" -print_final_stats=1 -artifact_prefix="$build/artifacts/$harness-" \
    "$corpus" "fuzz/corpus/$harness" >"$log" 2>&1 || status=FAILED
  grep -aq "runtime error:" "$log" && status=FAILED
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  coverage=$(grep -ao 'cov: [0-9]* ft: [0-9]*' "$log" | tail -n 1 || true)
  printf 'fuzz %-8s %-6s %s execs, %s (log: %s)\n' "$harness" "$status" "${execs:-?}" "${coverage:-no coverage}" "$log"
  if [ "$status" != ok ]; then
    failed+=("$harness")
    grep -aE "ERROR|BUG|runtime error|Test unit written|SUMMARY" "$log" | head -n 20 >&2 || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: failures in: ${failed[*]} (inputs in $build/artifacts/)" >&2
  exit 1
fi
