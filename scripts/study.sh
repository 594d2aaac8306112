#!/usr/bin/env bash
# What accuracy costs in time: every RadGather setting against Mitsuba 3's path tracer, with plots
# and a report. Builds RadGather, makes the Mitsuba venv, then runs scripts/study/study.py:
#   bash scripts/study.sh [--quick] [--out DIR] [--scenes a,b] [--threads N] [--readme]
# Writes out/study/report.md, study.json and the plots (see scripts/study/study.py).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
bash "$here/build.sh" "$src/build" >/dev/null
py="$(bash "$here/mitsuba-venv.sh" "$src/build/mtsvenv")"
exec "$py" "$here/study/study.py" --build "$src/build" "$@"
