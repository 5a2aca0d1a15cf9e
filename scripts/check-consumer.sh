#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Proves the installed package works: installs the build into a temporary prefix, then builds and
# runs tests/consumer, a separate project that does find_package(mocapseg), builds the same program
# again with pkg-config alone, and checks that the man page and licence were installed.
set -euo pipefail
build=${1:-build}
prefix=$(mktemp -d)
consumer_build=$(mktemp -d)
trap 'rm -rf "$prefix" "$consumer_build"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S tests/consumer -B "$consumer_build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$consumer_build" >/dev/null
"$consumer_build/consumer"

PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --exists --print-errors mocapseg
# shellcheck disable=SC2046  # pkg-config's flags are meant to be split
g++ -std=c++17 -o "$consumer_build/consumer-pc" tests/consumer/main.cpp \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs mocapseg)
"$consumer_build/consumer-pc" >/dev/null
if [ -x "$build/apps/mocapseg-cli" ]; then
  grep -q '^\.TH MOCAPSEG-CLI "1"' "$prefix/share/man/man1/mocapseg-cli.1" || { echo "no man page installed" >&2; exit 1; }
fi
[ -f "$prefix/share/doc/mocapseg/LICENSE" ] || { echo "LICENSE not installed" >&2; exit 1; }
echo "consumer: CMake package, pkg-config file, man page and licence installed"
