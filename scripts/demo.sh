#!/usr/bin/env bash
# The demo: installs the dependencies, builds, and runs the pipeline on the paper's
# simulated robot: simulate Simulations 1 and 2 with the full PCC dynamics, then estimate
# the external forces from q and u alone with the observers of eqs. (11) and (12).
# Writes everything under out/demo/ (or $1).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOFTDOB_BUILD_DIR:-$root/build}"
out="${1:-$root/out/demo}"
"$root/scripts/install_deps.sh"
echo "demo: building (Release)"
"$root/scripts/build.sh" softdob_simulate softdob_estimate
mkdir -p "$out"
sim="$build/problems/softdob_simulate"
est="$build/estimation/softdob_estimate"
echo "demo: [1/4] simulating the paper's Simulation 1 (configuration-space load at 15 s)"
"$sim" --scenario=sim1 --out="$out/sim1"
echo "demo: [2/4] simulating the paper's Simulation 2 (1 N Cartesian force at the middle of segment 2)"
"$sim" --scenario=sim2 --out="$out/sim2"
echo "demo: [3/4] estimating tau_ext on Simulation 1 with eq. (11) and eq. (12)"
for obs in constant variable; do
  "$est" --model="$out/sim1/model.yaml" --log="$out/sim1/log.csv" --observer=$obs --out="$out/est_sim1_$obs"
done
echo "demo: [4/4] estimating the Cartesian force on Simulation 2 (eq. 12, point 2:0.5)"
"$est" --model="$out/sim2/model.yaml" --log="$out/sim2/log.csv" --observer=variable --point=2:0.5 \
  --out="$out/est_sim2_variable"
echo "demo: summary"
for d in est_sim1_constant est_sim1_variable est_sim2_variable; do
  python3 - "$out/$d/summary.json" "$d" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
parts = ["%s %.3g N" % (k[:-2].replace("_", " "), j[k])
         for k in ("steady_state_error_N", "peak_error_before_contact_N", "rmse_N") if k in j]
if "f_hat_final_N" in j:
    parts.append("final f_hat [%s] N" % ", ".join("%.4f" % v for v in j["f_hat_final_N"]))
print("  %s: %s" % (sys.argv[2], "; ".join(parts)))
PY
done
echo "demo: plots"
find "$out" -name '*.png' | sort | sed 's/^/  /'
