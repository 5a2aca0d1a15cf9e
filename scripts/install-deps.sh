#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages mocapseg builds and tests with. Idempotent: does nothing when all are
# present; uses sudo when not run as root.
set -euo pipefail

packages=(cmake make g++ libeigen3-dev libspectra-dev libcli11-dev nlohmann-json3-dev catch2 clang libclang-rt-14-dev python3-pytest
          help2man pkg-config python3-venv python3-dev libassimp-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "installing: ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
