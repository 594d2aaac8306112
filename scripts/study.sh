#!/usr/bin/env bash
# What accuracy costs in time: builds, then runs radgather-study on the Cornell box and writes
# out/study/study.json plus the equal-ray comparison images (paper Figs. 1-4) as EXR + PNG.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
bash "$here/build.sh" "$src/build"
mkdir -p "$src/out/study"
"$src/build/bin/radgather-study" "$src/Data/cornell_box.obj" --size 128 --budget 32 --ref-spp 1024 \
  --json "$src/out/study/study.json" --images "$src/out/study" "$@"
