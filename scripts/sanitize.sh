#!/usr/bin/env bash
# The Core and command-line tests under AddressSanitizer (with its LeakSanitizer, the leak check)
# and UndefinedBehaviorSanitizer, in a build of their own (RADGATHER_SANITIZE=ON).
#   scripts/sanitize.sh [build-dir]      (default: ./build-asan)
# The VTK filters are built and tested here too: the C++ filter tests (Filters.Pipeline, the
# filters' leak check, and Filters.Rendering) as they are; the Python and ParaView ones with the
# ASan runtime preloaded into the uninstrumented interpreters and the leak check off there
# (Filters/RadGather/Testing/Python/CMakeLists.txt says why). Not built: the benchmarks. Not run:
# the tests that need Mitsuba (Study.*, Python.StudyMetrics, Readme.examples: no code of ours
# runs in them, or only the normal build/). Not run either, for time: the slowest Core tests, each an agreement of estimators in
# expectation that takes 3.5 to 7.5 minutes under ASan (GatherImages.*, 5 tests, and
# Clustering.AgreesWithAllPairsOnTheCornellBox); the rest of their files (gather/TestGather.cpp,
# radiosity/TestCluster.cpp) runs. Extra arguments go to ctest.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(dirname "$here")"
build="${1:-$src/build-asan}"
[ $# -gt 0 ] && shift
bash "$here/bootstrap.sh"
if [ ! -f "$build/build.ninja" ]; then
  # -O1 -g without NDEBUG: readable stacks, reasonable speed.
  cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DRADGATHER_SANITIZE=ON -DRADGATHER_BUILD_FILTERS=ON -DRADGATHER_BUILD_BENCHMARKS=OFF \
    >"$build.cmake.log" 2>&1 || { cat "$build.cmake.log" >&2; exit 1; }
fi
cmake --build "$build" -j "${CMAKE_BUILD_PARALLEL_LEVEL:-2}"

# The first error stops the process with its stack; detect_leaks is ASan's default on Linux,
# spelled out. Suppressions, each with its reason, in scripts/sanitizer/.
supp="$here/sanitizer"
export ASAN_OPTIONS="halt_on_error=1:print_stacktrace=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
cd "$build"
ctest --output-on-failure -j "${CMAKE_BUILD_PARALLEL_LEVEL:-2}" \
  -E '^(Study\.|Python\.StudyMetrics$|Readme\.examples$|GatherImages\.|Clustering\.AgreesWithAllPairsOnTheCornellBox$)' "$@"
