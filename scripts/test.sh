#!/usr/bin/env bash
# Command 2 of the README (and what CI runs): build, then run every test with ctest; then the Core
# and command-line tests under ASan/LSan/UBSan (scripts/sanitize.sh) and 45 s of fuzzing per reader
# (scripts/fuzz.sh --ci).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
bash "$here/build.sh" "$src/build"
cd "$src/build"
ctest --output-on-failure -j 2 "$@"
bash "$here/sanitize.sh"
bash "$here/fuzz.sh" --ci
