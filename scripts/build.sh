#!/usr/bin/env bash
# Configures and builds softdob (Release) into build/ (or $SOFTDOB_BUILD_DIR).
#   scripts/build.sh [TARGET...]     (no target: everything)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOFTDOB_BUILD_DIR:-$root/build}"
jobs="${SOFTDOB_JOBS:-$(nproc)}"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release ${SOFTDOB_CMAKE_ARGS:-} > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
if [ $# -eq 0 ]; then
  cmake --build "$build" -j "$jobs"
else
  cmake --build "$build" -j "$jobs" --target "$@"
fi
