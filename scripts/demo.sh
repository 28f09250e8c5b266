#!/usr/bin/env bash
# The demo: installs the dependencies, builds, and runs the pipeline on the paper's
# simulated robot. Writes everything under out/demo/ (or $1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOFTDOB_BUILD_DIR:-$root/build}"
out="${1:-$root/out/demo}"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" softdob_simulate
mkdir -p "$out"
echo "demo: [1/1] simulating the paper's Simulation 1 (full PCC dynamics, 30 s)"
"$build/problems/softdob_simulate" --scenario=sim1 --out="$out/sim1"
echo "demo: wrote"
ls -1 "$out"/sim1/* | sed 's/^/  /'
