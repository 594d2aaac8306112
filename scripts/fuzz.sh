#!/usr/bin/env bash
# Coverage-guided fuzzing (libFuzzer, clang) of the readers, with AddressSanitizer (and its leak
# check) and UndefinedBehaviorSanitizer: Testing/Fuzz/ (targets obj, mgf, solution, exr).
#   scripts/fuzz.sh [--seconds N] [--ci] [--parallel P] [target ...]
# Each target runs N seconds (default 300; --ci: 45 and a fresh corpus), P at once (default 2),
# from its seed corpus Testing/Fuzz/corpus/<target>/ (replayed first: a file there that crashes
# fails the run) and the corpus it grew before in build-fuzz/corpus/<target>/. Any crash,
# sanitizer report, leak, uncaught exception, slow unit (-timeout=10 s: a hang is a bug) or
# memory blow-up (-rss_limit_mb=2048) fails the script; the input is saved in
# build-fuzz/artifacts/ and the log in build-fuzz/logs/<target>.log.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
build="$src/build-fuzz"
seconds="" ci=0 parallel=2 targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --ci) ci=1; shift ;;
    --parallel) parallel="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(obj mgf solution exr)
[ -n "$seconds" ] || seconds=$([ "$ci" = 1 ] && echo 45 || echo 300)

bash "$here/bootstrap.sh"
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DRADGATHER_SANITIZE=ON -DRADGATHER_BUILD_FUZZERS=ON -DRADGATHER_BUILD_TESTING=OFF \
    -DRADGATHER_BUILD_FILTERS=OFF -DRADGATHER_BUILD_BENCHMARKS=OFF \
    >"$build.cmake.log" 2>&1 || { cat "$build.cmake.log" >&2; exit 1; }
fi
cmake --build "$build" -j "${CMAKE_BUILD_PARALLEL_LEVEL:-2}" --target "${targets[@]/#/fuzz_}"

supp="$here/sanitizer"
export ASAN_OPTIONS="halt_on_error=1:print_stacktrace=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
mkdir -p "$build/logs" "$build/artifacts"
run() {  # target
  local t="$1" work="$build/corpus/$1"
  [ "$ci" = 1 ] && rm -rf "$work"
  mkdir -p "$work"
  # New inputs go to the first directory (the build's), never to the seeds in the repository.
  "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" \
    "$work" "$src/Testing/Fuzz/corpus/$t" >"$build/logs/$t.log" 2>&1
}
failed=()
for ((i = 0; i < ${#targets[@]}; i += parallel)); do
  pids=() names=()
  for t in "${targets[@]:i:parallel}"; do
    run "$t" & pids+=($!) names+=("$t")
  done
  for k in "${!pids[@]}"; do
    t="${names[$k]}"
    if wait "${pids[$k]}"; then status=ok; else status=FAILED; failed+=("$t"); fi
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/logs/$t.log")
    echo "[fuzz] $t: $status, ${runs:-?} executions in ${seconds} s (log: build-fuzz/logs/$t.log)"
  done
done
if [ ${#failed[@]} -gt 0 ]; then
  for t in "${failed[@]}"; do
    echo "[fuzz] ---- $t: the end of build-fuzz/logs/$t.log" >&2
    grep -v '^#[0-9]' "$build/logs/$t.log" | tail -n 40 >&2
  done
  echo "[fuzz] FAILED: ${failed[*]} (inputs in build-fuzz/artifacts/)" >&2
  exit 1
fi
