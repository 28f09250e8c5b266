#!/usr/bin/env bash
# Regenerates README.md's results table and the figures in benchmarks/reproduce/figures/:
# runs every claim group of softdob_reproduce (full run: 100 per Monte Carlo; ~13 min on 2
# cores), copies its results.json to benchmarks/reproduce/results_full.json (committed: the
# run README.md's table shows), rewrites the table between README.md's results-table
# markers from it, and re-makes the Fig. 4 analogues (Simulations 1 and 2 through
# softdob_simulate + softdob_estimate) and the twin's Fig. 5 / Fig. 8 analogues.
#   scripts/reproduce.sh            full run into out/reproduce/, updates results_full.json,
#                                   README.md + figures
#   scripts/reproduce.sh --quick    quick run into out/reproduce-quick/; only checks
#                                   (scripts/results_table.py check, what CI does) that
#                                   README.md's table equals results_full.json's and that the
#                                   quick run has the same claim ids, all inside their bands
#   scripts/reproduce.sh --rescore  after a change of bands.yaml only: checks the committed
#                                   results_full.json against it again (softdob_reproduce
#                                   --rescore: the same values, bands and goals anew) and
#                                   rewrites it and README.md's table; no run
#   scripts/reproduce.sh --benchmarks
#                                   the full run, then the Google Benchmark suites
#                                   (scripts/benchmark_tables.py run, a few minutes more):
#                                   docs/benchmarks.md and README.md's benchmark tables
# Every mode ends by checking that README.md's benchmark tables equal docs/benchmarks.md's.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOFTDOB_BUILD_DIR:-$root/build}"
quick=0
benchmarks=0
[ "${1:-}" = "--quick" ] && quick=1
[ "${1:-}" = "--benchmarks" ] && benchmarks=1
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" softdob_reproduce softdob_simulate softdob_estimate
rep="$build/benchmarks/estimation/reproduce/softdob_reproduce"
if [ "${1:-}" = "--rescore" ]; then
  full_json="$root/benchmarks/reproduce/results_full.json"
  "$rep" --rescore="$full_json" --out="$root/out/reproduce-rescore"
  cp "$root/out/reproduce-rescore/results.json" "$full_json"
  python3 "$root/scripts/results_table.py" update "$root/README.md" "$full_json"
  python3 "$root/scripts/results_table.py" check "$root/README.md" "$full_json"
  exit 0
fi
if [ $quick = 1 ]; then
  out="$root/out/reproduce-quick"
  "$rep" --quick --out="$out"
  python3 "$root/scripts/results_table.py" check "$root/README.md" \
    "$root/benchmarks/reproduce/results_full.json" "$out/results.json"
  python3 "$root/scripts/benchmark_tables.py" check
  exit 0
fi
out="$root/out/reproduce"
"$rep" --out="$out"
full_json="$root/benchmarks/reproduce/results_full.json"
cp "$out/results.json" "$full_json"
python3 "$root/scripts/results_table.py" update "$root/README.md" "$full_json"
python3 "$root/scripts/results_table.py" check "$root/README.md" "$full_json"
figs="$root/benchmarks/reproduce/figures"
mkdir -p "$figs"
cp "$out"/figures/*.png "$figs/"
# (figures/ includes the held-out pushes on both MuJoCo twins, learned observer, first
# evaluation seed: heldout_ARM_pushes.png, written by the heldout group.)
# Fig. 4 analogues: the paper's Simulations 1 and 2, eqs. (11) and (12).
sim="$build/problems/softdob_simulate"
est="$build/estimation/softdob_estimate"
for s in sim1 sim2; do
  "$sim" --scenario=$s --out="$out/$s" > /dev/null
  point=""
  [ $s = sim2 ] && point="--point=2:0.5"
  for obs in constant variable; do
    "$est" --model="$out/$s/model.yaml" --log="$out/$s/log.csv" --observer=$obs $point \
      --out="$out/est_${s}_$obs" > /dev/null
    cp "$out/est_${s}_$obs/estimate.png" "$figs/${s}_$obs.png"
  done
done
echo "reproduce.sh: README.md's table and $(ls "$figs"/*.png | wc -l) figures in $figs updated"
if [ $benchmarks = 1 ]; then
  "$root/scripts/build.sh" estimation_benchmark problems_benchmark identification_benchmark learning_benchmark
  python3 "$root/scripts/benchmark_tables.py" run --build="$build" --json="$out/benchmarks"
fi
python3 "$root/scripts/benchmark_tables.py" check
