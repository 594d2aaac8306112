#!/usr/bin/env bash
# Regenerate the gathered-image baselines of Filters/RadGather/Testing/Data/Baseline (run after an intended
# change of the Core's estimators, and say why in the commit):
#   scripts/make-baselines.sh [build-dir]     (default: ./build-vtk, else ./build)
# The rendering baseline (TestRGRendering.png) is the test image that a failing
# Filters.Rendering run leaves in <build>/Testing/Temporary.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
build="${1:-}"
if [ -z "$build" ]; then
  if [ -d "$src/build-vtk" ]; then build="$src/build-vtk"; else build="$src/build"; fi
fi
build="$(cd "$build" && pwd)"  # absolute: the script changes directory below
export PYTHONPATH="$build/lib/python3/site-packages${PYTHONPATH:+:$PYTHONPATH}"
cd "$src/Filters/RadGather/Testing/Python"
/usr/bin/python3 - <<'PY'
import os
import radgather
import rgutil

for name, kw in (("cornell_nee_64.exr", dict(estimator="nee")),):
    p = radgather.pipeline(rgutil.CORNELL, width=rgutil.SIZE, height=rgutil.SIZE, spp=rgutil.SPP,
                           seed=1, **kw)
    w = radgather.vtkRGEXRWriter()
    w.SetInputConnection(p["gather"].GetOutputPort())
    out = os.path.join(rgutil.BASELINES, name)
    w.SetFileName(out)
    w.Write()
    print("wrote", out, os.path.getsize(out), "bytes")
PY
