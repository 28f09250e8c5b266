#!/usr/bin/env bash
# softdob_estimate's report.html renders in headless Chromium (issue 22): the golden pole log
# with its hand-checked contacts (3 events, 3 contacts), then scripts/check_report.sh.
#   report_render_test.sh SOFTDOB_ESTIMATE SOURCE_DIR WORK_DIR
# Exit 77 (skipped) without chromium or gnuplot (no plots to load).
set -euo pipefail
bin="$1"; src="$2"; work="$3"
g="$src/tests/data/estimate_golden"
command -v gnuplot > /dev/null || { echo "no gnuplot: skipped"; exit 77; }
rm -rf "$work"
"$bin" --model="$g/model.yaml" --log="$g/pole.csv" --observer=learned --gamma0=0.5 \
  --gp="$g/gp.yaml" --gp_input=u --point=3:1 --calibration_log="$g/cal.csv" \
  --calibration_motion=false --contacts="$g/pole_contacts.csv" --out="$work" > /dev/null 2>&1
# The page names what it shows (catches a report without its tables or plots).
for needle in 'id="events"' 'id="contacts"' 'src="estimate.png"' 'src="events.png"' \
              '--contacts' 'localiser covariance'; do
  grep -q -- "$needle" "$work/report.html" || { echo "report.html lacks $needle"; exit 1; }
done
SOFTDOB_REPORT_SCREENSHOT=0 exec "$src/scripts/check_report.sh" "$work" 3
