#!/usr/bin/env bash
# Command 1 of the README: build, then solve the bundled Cornell box.
# Writes out/cornell_elements.vtp, out/cornell_links.vtp and out/cornell_stats.json.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
bash "$here/build.sh" "$src/build"
mkdir -p "$src/out"
"$src/build/bin/radgather" solve "$src/Data/cornell_box.obj" \
  --out "$src/out/cornell_elements.vtp" \
  --links "$src/out/cornell_links.vtp" \
  --stats "$src/out/cornell_stats.json" "$@"
