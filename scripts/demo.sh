#!/usr/bin/env bash
# Command 1 of the README: build, solve the bundled Cornell box with hierarchical radiosity and
# final-gather it per pixel. Writes into out/:
#   cornell_elements.vtp  leaf elements with Radiosity, Radiance, Reflectance, Emission, PatchId, Level
#   cornell_links.vtp     one line per link with FormFactor, Visibility, VisClass
#   cornell.exr           float image: R, G, B, StdError.R/G/B, Samples
#   cornell.png           tone-mapped sRGB preview
#   cornell_solve.json, cornell_render.json   every figure of the reports
# Extra arguments go to `radgather render` (e.g. --spp 256 --estimator nee).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
bash "$here/build.sh" "$src/build"
mkdir -p "$src/out"
"$src/build/bin/radgather" solve "$src/Data/cornell_box.obj" \
  --out "$src/out/cornell_elements.vtp" \
  --links "$src/out/cornell_links.vtp" \
  --stats "$src/out/cornell_solve.json"
echo
"$src/build/bin/radgather" render "$src/Data/cornell_box.obj" \
  --size 400 400 --spp 64 --estimator links --method B --colour balance \
  --out "$src/out/cornell.exr" --stats "$src/out/cornell_render.json" "$@"
