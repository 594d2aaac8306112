#!/usr/bin/env bash
# Idempotent: a venv for the pyvista example and tests, made from Debian's /usr/bin/python3
# with --system-site-packages (numpy, matplotlib, pillow, pooch and ParaView's vtkmodules come
# from Debian), with pyvista 0.44.x (the newest that runs on ParaView 5.11's VTK 9.2) and
# scooby installed by pip --no-deps.
#   scripts/pyvista-venv.sh [venv-dir]        (default: ./build/pyvenv)
# Prints the venv's python on success. Exit status 0: ready; 75: PyPI cannot be reached
# (tests skip); anything else: a real failure.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
. "$here/venv-lib.sh"
make_venv pyvista-venv "${1:-$src/build/pyvenv}" \
  'import pyvista, sys; sys.exit(0 if pyvista.__version__.startswith("0.44.") else 1)' \
  --no-deps "pyvista>=0.44,<0.45" "scooby>=0.5"
