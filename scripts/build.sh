#!/usr/bin/env bash
# Bootstrap the Debian dependencies (idempotent), configure and build RadGather.
#   scripts/build.sh [build-dir]      (default: ./build)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
build="${1:-$src/build}"
bash "$here/bootstrap.sh"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >"$build.cmake.log" 2>&1 || {
    cat "$build.cmake.log" >&2; exit 1; }
fi
# Two cores: two compile jobs (CMAKE_BUILD_PARALLEL_LEVEL overrides).
cmake --build "$build" -j "${CMAKE_BUILD_PARALLEL_LEVEL:-2}"
