#!/usr/bin/env bash
# softdob_estimate's report.html renders in headless Chromium (issue 22): the golden pole log
# with its hand-checked contacts (3 contacts; the change test declares 2: the first push begins
# 0.63 s into the log, before its first reference window), then scripts/check_report.sh.
#   report_render_test.sh SOFTDOB_ESTIMATE SOURCE_DIR WORK_DIR
# Fails (exit 1, naming the tool) without gnuplot (no plots to load) or chromium: both are
# dependencies of the test command, which scripts/install_deps.sh installs; a skip would let
# a machine without them pass without ever rendering the page.
set -euo pipefail
bin="$1"; src="$2"; work="$3"
g="$src/tests/data/estimate_golden"
missing() {
  echo "report_render_test: $1 is not installed (not on PATH): this test needs it ($2);" \
       "scripts/install_deps.sh installs it (Debian package $3)" >&2
  exit 1
}
command -v gnuplot > /dev/null || missing gnuplot "the report's plots" gnuplot-nox
command -v chromium > /dev/null || command -v chromium-browser > /dev/null \
  || missing chromium "the headless render of report.html" chromium
rm -rf "$work"
"$bin" --model="$g/model.yaml" --log="$g/pole.csv" --observer=learned --gamma0=0.5 \
  --gp="$g/gp.yaml" --gp_input=u --point=3:1 --calibration_log="$g/cal.csv" \
  --calibration_motion=false --contacts="$g/pole_contacts.csv" --out="$work" > /dev/null 2>&1
# The page names what it shows (catches a report without its tables or plots).
for needle in 'id="events"' 'id="contacts"' 'src="estimate.png"' 'src="events.png"' \
              '--contacts' 'localiser covariance'; do
  grep -q -- "$needle" "$work/report.html" || { echo "report.html lacks $needle"; exit 1; }
done
# check_report.sh exits 77 ("skipped") when it finds no Chromium: a failure here.
rc=0
SOFTDOB_REPORT_SCREENSHOT=0 "$src/scripts/check_report.sh" "$work" 2 || rc=$?
if [ "$rc" -eq 77 ]; then
  echo "report_render_test: check_report.sh found no chromium; scripts/install_deps.sh installs it" >&2
  exit 1
fi
exit "$rc"
