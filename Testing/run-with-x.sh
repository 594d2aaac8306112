#!/usr/bin/env bash
# Runs a command under its own virtual X server: run-with-x.sh DISPLAY_BASE COMMAND [ARGS...]
#
# Why not plain `xvfb-run -a`: on CI, pvbatch found a freshly started server at a fixed display
# number unreachable ("bad X server connection") three times in a row, because each retry took
# the same number again. Here each attempt takes a different display number (DISPLAY_BASE plus
# a random offset; Xvfb's lock file refuses one in use), a cookie of our own guards the server
# (xauth), and the command runs only once xdpyinfo, with that cookie, has connected to it. Only the X set-up is retried (at most 5 attempts); the command runs once, and its output
# and exit status pass through unchanged.
set -u
base="$1"; shift
tmp="$(mktemp -d)"
xpid=""
stop_server() {
  if [[ -n "$xpid" ]]; then kill "$xpid" 2>/dev/null; wait "$xpid" 2>/dev/null; xpid=""; fi
}
trap 'stop_server; rm -rf "$tmp"' EXIT
trap 'exit 143' TERM INT

start_server() {  # $1: display number. Returns 0 with the server up and reachable.
  local n="$1" cookie
  cookie="$(mcookie)"
  export XAUTHORITY="$tmp/auth"
  rm -f "$XAUTHORITY"
  xauth -q -f "$XAUTHORITY" add ":$n" . "$cookie" 2>/dev/null || return 1
  # -noreset: by default the server resets when its last client disconnects, and a client that
  # connects during the reset is refused; pvbatch opens and closes displays while it starts.
  Xvfb ":$n" -noreset -auth "$XAUTHORITY" -screen 0 1280x1024x24 -nolisten tcp >"$tmp/xvfb.log" 2>&1 &
  xpid=$!
  local i
  for ((i = 0; i < 150; i++)); do          # up to 15 s for a client to get through
    kill -0 "$xpid" 2>/dev/null || { wait "$xpid" 2>/dev/null; xpid=""; return 1; }
    DISPLAY=":$n" xdpyinfo >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  return 1
}

for attempt in 1 2 3 4 5; do
  n=$(( base + RANDOM % 400 ))
  if start_server "$n"; then
    DISPLAY=":$n" "$@"
    exit $?
  fi
  echo "[run-with-x] no usable X server on :$n (attempt $attempt of 5): $(grep -m1 -vE '^\(EE\) *$|^$|Fatal server error' "$tmp/xvfb.log" 2>/dev/null)" >&2
  stop_server
done
echo "[run-with-x] could not start a virtual X server" >&2
exit 1
