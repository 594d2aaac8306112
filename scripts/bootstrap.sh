#!/usr/bin/env bash
# Idempotent set-up of every RadGather dependency from Debian 12 packages.
# Safe to call on every build: it returns at once when everything is present.
# libllvm19 is for the study only: Mitsuba 3's llvm_ad_rgb variant loads it (scripts/study.sh).
# clang, libclang-rt-14-dev (libFuzzer and the sanitizer runtimes) and llvm (llvm-symbolizer, for
# the sanitizers' stacks) are for scripts/fuzz.sh.
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build ccache pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libembree-dev libtbb-dev
  libopenexr-dev libimath-dev
  libglm-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libpng-dev zlib1g-dev
  paraview-dev python3-paraview paraview
  libdouble-conversion-dev libglew-dev
  python3-numpy python3-matplotlib python3-pytest python3-venv python3-pip
  python3-pooch python3-typing-extensions
  xvfb xauth x11-utils
  libllvm19
  clang libclang-rt-14-dev llvm
)

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "[bootstrap] installing ${#missing[@]} Debian packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  ok=0
  for attempt in 1 2 3; do  # a mirror's passing hiccup should not fail a build
    if $SUDO apt-get update -qq >/tmp/radgather-apt.log 2>&1 &&
       $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >>/tmp/radgather-apt.log 2>&1; then
      ok=1
      break
    fi
    echo "[bootstrap] apt-get failed (attempt $attempt of 3)" >&2
    sleep $((attempt * 5))
  done
  if [ "$ok" != 1 ]; then
    echo "[bootstrap] apt-get install failed; last lines of /tmp/radgather-apt.log:" >&2
    tail -n 30 /tmp/radgather-apt.log >&2
    exit 1
  fi
else
  echo "[bootstrap] all Debian packages present"
fi
