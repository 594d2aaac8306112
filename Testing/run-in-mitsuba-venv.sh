#!/usr/bin/env bash
# Runs a command with the study's Mitsuba venv python: Testing/run-in-mitsuba-venv.sh BUILD ARGS...
# runs BUILD/mtsvenv/bin/python ARGS. Exit 75 (ctest: skipped) when PyPI cannot be reached.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$1"; shift
py="$(bash "$here/../scripts/mitsuba-venv.sh" "$build/mtsvenv")"
rc=$?
if [ $rc -ne 0 ]; then exit $rc; fi
exec "$py" "$@"
