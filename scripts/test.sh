#!/usr/bin/env bash
# Command 2 of the README (and what CI runs): build, then run every test with ctest.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
bash "$here/build.sh" "$src/build"
cd "$src/build"
ctest --output-on-failure -j 2 "$@"
