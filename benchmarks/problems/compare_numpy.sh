#!/bin/bash
# Side-by-side comparison of softdob's PCC dynamics (B, C qd, G) with a straightforward
# NumPy implementation of the same model (numpy_pcc.py), issue 2 "Benchmarks".
#
#   benchmarks/problems/compare_numpy.sh [BUILD_DIR]     (default build/ of this checkout)
#
# Builds nothing: BUILD_DIR must already hold problems/softdob_inspect and
# benchmarks/problems/problems_benchmark (Release). Steps, all in this one script:
#   1. correctness: NumPy B, G, Cqd, A against softdob_inspect (n = 3 and 6); stops on failure;
#   2. both sides use the same number of quadrature points for every n;
#   3. C++ BM_DynamicsTerms medians (5 repetitions) for n = 3, 6, 12, 24;
#   4. NumPy medians (timeit, 7 samples of >= 0.2 s) of one B + Cqd + G evaluation, same
#      model and configuration as the C++ fixture (benchmarks/problems/model_fixture.h);
#   5. the tables (wall clock and CPU time): medians, ratio, and the log-log growth
#      exponent n = 3 -> 24. C++ real_time/cpu_time against timeit with perf_counter /
#      process_time. On a loaded machine the CPU-time table is the steadier one.
# Everything runs single-threaded (BLAS threads pinned to 1).
set -euo pipefail

HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$(cd "${1:-$HERE/../../build}" && pwd)
PY=/usr/bin/python3
INSPECT="$BUILD/problems/softdob_inspect"
BENCH="$BUILD/benchmarks/problems/problems_benchmark"
SIZES=3,6,12,24
# Before the thread pinning below: GNU nproc honours OMP_NUM_THREADS.
CORES=$(nproc)
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

for f in "$INSPECT" "$BENCH"; do
  [ -x "$f" ] || { echo "compare_numpy.sh: missing $f (build it first)" >&2; exit 2; }
done
"$PY" -c 'import numpy' 2>/dev/null || {
  echo "compare_numpy.sh: $PY has no numpy (apt-get install python3-numpy)" >&2; exit 2; }

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

echo "== machine: $CORES cores (nproc), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== source: $(git -C "$HERE" log -1 --format='%h %cd' --date=iso 2>/dev/null || echo '?');" \
  "uncommitted in problems/: $(git -C "$HERE/../.." status --short -- problems 2>/dev/null | wc -l) files;" \
  "binaries: $(date -u -r "$BENCH" '+%H:%M') (benchmark), $(date -u -r "$INSPECT" '+%H:%M') (inspect)"
echo "== 1. correctness"
"$PY" "$HERE/numpy_pcc.py" check --inspect="$INSPECT" --model="$HERE/../../data/models/paper_simulation.yaml"
echo "== 2. quadrature points"
"$PY" "$HERE/numpy_pcc.py" points --inspect="$INSPECT" --sizes=$SIZES
echo "== 3. softdob (C++) BM_DynamicsTerms"
"$BENCH" --benchmark_filter='BM_DynamicsTerms/' --benchmark_format=json \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true > "$TMP/cpp.json" || {
  echo "compare_numpy.sh: $BENCH failed (a stale link against a changed library? rebuild)" >&2
  exit 3; }
echo "== 4. NumPy $("$PY" -c 'import numpy; print(numpy.__version__)')"
"$PY" "$HERE/numpy_pcc.py" time --sizes=$SIZES > "$TMP/numpy.json"
echo "== 5. result (load average at end: $(cut -d' ' -f1-3 /proc/loadavg))"
"$PY" - "$TMP/cpp.json" "$TMP/numpy.json" <<'EOF'
import json, math, sys

cpp = json.load(open(sys.argv[1]))
npy = json.load(open(sys.argv[2]))
scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
points = {r["n"]: r["points"] for r in npy["results"]}
for clock, cpp_key, np_key in (("wall clock", "real_time", "wall_median_s"),
                               ("CPU time", "cpu_time", "cpu_median_s")):
    cpp_us = {}
    for b in cpp["benchmarks"]:
        if b.get("aggregate_name") == "median":
            cpp_us[int(b["run_name"].split("/")[-1])] = b[cpp_key] * scale[b["time_unit"]]
    np_us = {r["n"]: 1e6 * r[np_key] for r in npy["results"]}
    sizes = sorted(np_us)
    print("B + Cqd + G, medians, %s (softdob: BM_DynamicsTerms, which also computes A)" % clock)
    print("%4s %6s %14s %14s %9s" % ("n", "points", "numpy [us]", "softdob [us]", "ratio"))
    for n in sizes:
        print("%4d %6d %14.1f %14.3f %8.0fx" % (n, points[n], np_us[n], cpp_us[n],
                                               np_us[n] / cpp_us[n]))
    lo, hi = sizes[0], sizes[-1]
    slope = lambda t: math.log(t[hi] / t[lo]) / math.log(hi / lo)
    print("growth exponent (log-log slope n = %d -> %d): numpy %.2f, softdob %.2f" %
          (lo, hi, slope(np_us), slope(cpp_us)))
    print()
EOF
