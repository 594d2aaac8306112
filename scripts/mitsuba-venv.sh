#!/usr/bin/env bash
# Idempotent: the venv of the accuracy study (scripts/study.sh) and its tests, made from Debian's
# /usr/bin/python3 with --system-site-packages (numpy, matplotlib and pytest come from Debian),
# with Mitsuba 3 from PyPI (ground truth only; RadGather never links it). Its llvm_ad_rgb variant
# uses Debian's libllvm19 (installed by scripts/bootstrap.sh); scalar_rgb works without it.
#   scripts/mitsuba-venv.sh [venv-dir]        (default: ./build/mtsvenv)
# Prints the venv's python on success. Exit status 0: ready; 75: PyPI cannot be reached
# (tests skip); anything else: a real failure.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
. "$here/venv-lib.sh"
# Mitsuba 3.9.1 on Dr.Jit 1.5.0: the versions the study was written and checked against.
make_venv mitsuba-venv "${1:-$src/build/mtsvenv}" \
  'import mitsuba, sys; sys.exit(0 if mitsuba.__version__ == "3.9.1" else 1)' \
  "mitsuba==3.9.1" "drjit==1.5.0"
