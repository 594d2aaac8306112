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
venv="${1:-$src/build/pyvenv}"
py="$venv/bin/python"
check='import pyvista, sys; sys.exit(0 if pyvista.__version__.startswith("0.44.") else 1)'
if [ -x "$py" ] && "$py" -c "$check" 2>/dev/null; then
  echo "$py"; exit 0
fi
mkdir -p "$(dirname "$venv")"
exec 9>"$venv.lock"             # parallel ctest runs: one installer at a time
flock 9
if [ -x "$py" ] && "$py" -c "$check" 2>/dev/null; then
  echo "$py"; exit 0
fi
[ -x "$py" ] || /usr/bin/python3 -m venv --system-site-packages "$venv"
log="$venv.pip.log"
if ! "$py" -m pip install --disable-pip-version-check --no-input --no-deps --timeout 30 --retries 2 \
      "pyvista>=0.44,<0.45" "scooby>=0.5" >"$log" 2>&1; then
  if grep -qiE "NewConnectionError|Max retries exceeded|Temporary failure in name resolution|Network is unreachable|ConnectTimeout|Connection refused|ProxyError|No route to host|timed out" "$log"; then
    echo "[pyvista-venv] PyPI cannot be reached: $(grep -m1 -iE 'error|warning' "$log")" >&2
    exit 75
  fi
  cat "$log" >&2
  exit 1
fi
"$py" -c "$check" || { echo "[pyvista-venv] pyvista 0.44 does not import in $venv" >&2; exit 1; }
echo "$py"
