#!/usr/bin/env bash
# The test command: installs the dependencies (Debian packages, idempotent), builds
# everything (Release), runs the whole GoogleTest suite with ctest, then installs softdob
# into a temporary prefix and builds a downstream project against it with
# find_package(softdob).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOFTDOB_BUILD_DIR:-$root/build}"
"$root/scripts/install_deps.sh"
start=$(date +%s)
"$root/scripts/build.sh"
echo "test.sh: build finished in $(( $(date +%s) - start )) s"
(cd "$build" && ctest --output-on-failure -j "$(nproc)" --timeout 600)
echo "test.sh: downstream find_package(softdob) check"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/install" > /dev/null
cmake -S "$root/examples/downstream" -B "$prefix/downstream" -DCMAKE_PREFIX_PATH="$prefix/install" \
  -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$prefix/downstream" -j "$(nproc)" > /dev/null
"$prefix/downstream/downstream_demo"
echo "test.sh: all done in $(( $(date +%s) - start )) s"
