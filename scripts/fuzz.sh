#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for a fixed number
# of executions from a seed corpus of the shipped files.
#   scripts/fuzz.sh [RUNS] [TARGET...]   (default 1000000 runs of every target)
# Each target's last lines (libFuzzer's final stats) go to build-fuzz/TARGET.log; a crash
# leaves its input as build-fuzz/crash-* and makes the script fail.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
runs="${1:-1000000}"
shift || true
all_targets=(fuzz_csv fuzz_model_yaml fuzz_motive fuzz_gp_model fuzz_gains)
if (( $# > 0 )); then targets=("$@"); else targets=("${all_targets[@]}"); fi
build="${SOFTDOB_FUZZ_BUILD_DIR:-$root/build-fuzz}"
"$root/scripts/install_deps.sh"
command -v clang++ > /dev/null || { echo "fuzz.sh: clang++ is required (apt-get install clang)"; exit 1; }
mkdir -p "$build"
CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSOFTDOB_FUZZ=ON \
  -DBUILD_BENCHMARKS=OFF > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
corpus="$build/corpus"
mkdir -p "$corpus"/{fuzz_csv,fuzz_model_yaml,fuzz_motive,fuzz_gp_model,fuzz_gains}
cp "$root"/data/models/*.yaml "$corpus/fuzz_model_yaml/"
cp "$root"/tests/fuzz/seeds/*.csv "$corpus/fuzz_csv/" 2>/dev/null || true
cp "$root"/tests/fuzz/seeds/*.csv "$corpus/fuzz_motive/" 2>/dev/null || true
cp "$root"/tests/fuzz/seeds/*.gp.yaml "$corpus/fuzz_gp_model/" 2>/dev/null || true
cp "$root"/tests/fuzz/seeds/*.gains.yaml "$corpus/fuzz_gains/" 2>/dev/null || true
for t in "${targets[@]}"; do
  echo "fuzz.sh: $t, $runs runs"
  # -rss_limit_mb: the GP reader legitimately allocates what a file asks for up to a bound.
  # The GP target: inputs up to 4 KB (the tiny seeds; the 12 KB seed is cut, which is one
  # more kind of malformed file), so that the base64 arrays stay small and runs stay fast.
  extra=()
  if [[ "$t" == fuzz_gp_model ]]; then extra=(-max_len=4096); fi
  (cd "$build" && "$build/tests/fuzz/$t" -runs="$runs" -timeout=10 -rss_limit_mb=4096 \
      "${extra[@]}" -print_final_stats=1 "$corpus/$t" > "$build/$t.full.log" 2>&1) || status=$?
  tail -n 12 "$build/$t.full.log" | tee "$build/$t.log"
  if (( ${status:-0} != 0 )); then echo "fuzz.sh: $t FAILED (exit $status), see $build/$t.full.log"; exit 1; fi
done
