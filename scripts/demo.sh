#!/usr/bin/env bash
# The demo: installs the dependencies, builds, and runs the whole pipeline on the digital
# twin of the paper's arm, each step a command a user runs on their own logs:
#   1. softdob_twin       what a lab records of the twin (training holds, random-pressure
#                         calibration holds, table edge, pole pushes): each run's motion
#                         capture as an OptiTrack Motive export and the controller's log of u
#   2. softdob_frames     each Motive export plus its controller log into the pipeline's log
#                         (t, q, u), as a lab imports its mocap
#   3. softdob_identify   stiffness per segment from the training log's rest phases
#   4. softdob_learn_psi  Algorithm 1: a GP of the model error Psi from the same log
#   5. softdob_tune       gain schedule tuned with NLopt on simulated scenarios of the
#                         identified model
#   6. softdob_estimate   the learned observer (eq. 14) on the table and pole logs: tau_hat,
#                         Cartesian force, its covariance (calibrated on the contact-free
#                         random-pressure log), contact events with their localised point;
#                         the pole log again with the tuned schedule plus the GP
# then prints a summary (also written to out/demo/results.json) and lists the plots; per
# estimated run it says, besides the pushes detected, how much of the contact-free time lies
# inside an event, the median event against the median true contact duration and the
# samples above the ON threshold, so events that tile the run show. Only the summary reads
# the twin's ground truth (its <run>_log.csv and pole events); every step of the pipeline
# sees the imported mocap and the controller's u, nothing else.
#   scripts/demo.sh [OUT]      (default out/demo)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOFTDOB_BUILD_DIR:-$root/build}"
out="${1:-$root/out/demo}"
"$root/scripts/install_deps.sh"
echo "demo: building (Release)"
"$root/scripts/build.sh" softdob_twin softdob_frames softdob_identify softdob_learn_psi softdob_tune softdob_estimate
mkdir -p "$out"
bin_twin="$build/estimation/softdob_twin"
bin_frames="$build/problems/softdob_frames"
bin_identify="$build/identification/softdob_identify"
bin_learn="$build/estimation/softdob_learn_psi"
bin_tune="$build/estimation/softdob_tune"
bin_estimate="$build/estimation/softdob_estimate"
start=$(date +%s)
step() { echo "demo: [$(( $(date +%s) - start )) s] $*"; }

step "[1/6] softdob_twin: simulating the twin (training holds, random calibration holds, table edge at 50/75 kPa, 12 pole pushes)"
"$bin_twin" --experiments=training,calibration,table,pole --out="$out/twin"

step "[2/6] softdob_frames: each run's Motive export and controller log into a log of t, q, u"
runs="training calibration table_50kPa table_75kPa pole_set0"
for run in $runs; do
  "$bin_frames" --model="$out/twin/model.yaml" --input="$out/twin/${run}_motive.csv" \
    --format=motive --rigid_bodies="$out/twin/rigid_bodies.yaml" \
    --inputs="$out/twin/${run}_inputs.csv" --out="$out/mocap/$run" | sed "s/^/  $run: /"
done

step "[3/6] softdob_identify: stiffness per segment from the training log's rest phases, damping from its transients"
# Motion capture noise is 0.2 mm: a rest is q within 2 mm for 1 s.
"$bin_identify" --model="$out/twin/model.yaml" --logs="$out/mocap/training/log.csv" \
  --stiffness=per_segment --rest_threshold=2e-3 --out="$out/identified" \
  2> "$out/identify.log" | tail -n 3

step "[4/6] softdob_learn_psi: Algorithm 1 on the training log (GP of the model error)"
"$bin_learn" --model="$out/identified/model.yaml" --log="$out/mocap/training/log.csv" \
  --gamma0=0.5 --eps=3e-3 --filter=0.5 --dwell=8 --gp_input=u --out="$out/psi"

step "[5/6] softdob_tune: gain schedule on simulated scenarios of the identified model"
"$bin_tune" --model="$out/identified/model.yaml" --scenarios=sim2:2,steps:2 --u_max=5e4 \
  --q_noise=2e-4 --max_evals=40 --out="$out/tune" > "$out/tune.log" 2>&1 \
  || { cat "$out/tune.log"; exit 1; }
grep -v '^tune: eval' "$out/tune.log"   # the per-evaluation progress lines stay in tune.log

step "[6/6] softdob_estimate: the learned observer on the table and pole logs"
for run in table_50kPa table_75kPa pole_set0; do
  "$bin_estimate" --model="$out/identified/model.yaml" --log="$out/mocap/$run/log.csv" \
    --observer=learned --gamma0=0.5 --gp="$out/psi/gp.yaml" --gp_input=u --point=3:1 \
    --calibration_log="$out/mocap/calibration/log.csv" --out="$out/estimate_$run"
done
"$bin_estimate" --model="$out/identified/model.yaml" --log="$out/mocap/pole_set0/log.csv" \
  --gains="$out/tune/gains.yaml" --gp="$out/psi/gp.yaml" --gp_input=u --point=3:1 \
  --calibration_log="$out/mocap/calibration/log.csv" --out="$out/estimate_pole_set0_tuned"

step "summary (also in $out/results.json)"
python3 "$root/scripts/demo_summary.py" "$out"
echo "demo: plots"
find "$out" -name '*.png' | sort | sed 's/^/  /'
step "done"
