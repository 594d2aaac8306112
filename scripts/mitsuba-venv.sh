#!/usr/bin/env bash
# Idempotent: the venv of the accuracy study (scripts/study.sh) and its tests, made from Debian's
# /usr/bin/python3 with --system-site-packages (numpy and matplotlib come from Debian), with
# Mitsuba 3 from PyPI (ground truth only; RadGather never links it). Its llvm_ad_rgb variant
# uses Debian's libllvm19 (installed by scripts/bootstrap.sh); scalar_rgb works without it.
#   scripts/mitsuba-venv.sh [venv-dir]        (default: ./build/mtsvenv)
# Prints the venv's python on success. Exit status 0: ready; 75: PyPI cannot be reached
# (tests skip); anything else: a real failure.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
venv="${1:-$src/build/mtsvenv}"
py="$venv/bin/python"
# Mitsuba 3.9 on Dr.Jit 1.5: the versions this study was written and checked against.
spec=("mitsuba==3.9.1" "drjit==1.5.0")
check='import mitsuba, sys; sys.exit(0 if mitsuba.__version__ == "3.9.1" else 1)'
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
if ! "$py" -m pip install --disable-pip-version-check --no-input --timeout 60 --retries 2 "${spec[@]}" >"$log" 2>&1; then
  if grep -qiE "NewConnectionError|Max retries exceeded|Temporary failure in name resolution|Network is unreachable|ConnectTimeout|Connection refused|ProxyError|No route to host|timed out" "$log"; then
    echo "[mitsuba-venv] PyPI cannot be reached: $(grep -m1 -iE 'error|warning' "$log")" >&2
    exit 75
  fi
  cat "$log" >&2
  exit 1
fi
"$py" -c "$check"
echo "$py"
