#!/usr/bin/env bash
# Runs a command under its own virtual X server: run-with-x.sh DISPLAY_BASE COMMAND [ARGS...]
# (xvfb-run -a -n DISPLAY_BASE). Under ctest, pvbatch has been seen, about one run in ten, to
# find the freshly started server unreachable ("bad X server connection"): that is the X
# set-up failing, not the test, so such a run is retried (at most 3 attempts). The command's
# own output and exit status pass through unchanged otherwise.
set -u
base="$1"; shift
out=""
rc=0
for attempt in 1 2 3; do
  out="$(xvfb-run -a -n "$base" -s "-screen 0 1280x1024x24 -nolisten tcp" "$@" 2>&1)"
  rc=$?
  if ! grep -qE "bad X server connection|Xvfb failed to start|cannot open display" <<<"$out"; then
    printf '%s\n' "$out"
    exit "$rc"
  fi
  echo "[run-with-x] the X server could not be reached (attempt $attempt of 3)" >&2
  sleep 1
done
printf '%s\n' "$out"
exit "$rc"
