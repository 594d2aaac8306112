# Sourced by scripts/*-venv.sh: make_venv NAME VENV CHECK PIP-ARGS...
# Idempotent venv of Debian's /usr/bin/python3 with --system-site-packages (numpy, matplotlib,
# pytest and ParaView's vtkmodules come from Debian), then `pip install PIP-ARGS` unless the
# python snippet CHECK already succeeds in it. One installer at a time (flock: parallel ctest).
# Prints the venv's python. Exit 0: ready; 75: PyPI cannot be reached; other: a real failure.
make_venv() {
  local name="$1" venv="$2" check="$3"
  shift 3
  local py="$venv/bin/python"
  if [ -x "$py" ] && "$py" -c "$check" 2>/dev/null; then
    echo "$py"; return 0
  fi
  mkdir -p "$(dirname "$venv")"
  exec 9>"$venv.lock"
  flock 9
  if [ -x "$py" ] && "$py" -c "$check" 2>/dev/null; then
    echo "$py"; return 0
  fi
  [ -x "$py" ] || /usr/bin/python3 -m venv --system-site-packages "$venv"
  local log="$venv.pip.log"
  if ! "$py" -m pip install --disable-pip-version-check --no-input --timeout 60 --retries 2 "$@" >"$log" 2>&1; then
    if grep -qiE "NewConnectionError|Max retries exceeded|Temporary failure in name resolution|Network is unreachable|ConnectTimeout|Connection refused|ProxyError|No route to host|timed out" "$log"; then
      echo "[$name] PyPI cannot be reached: $(grep -m1 -iE 'error|warning' "$log")" >&2
      exit 75
    fi
    cat "$log" >&2
    exit 1
  fi
  "$py" -c "$check" || { echo "[$name] the installed packages do not import in $venv" >&2; exit 1; }
  echo "$py"
}
