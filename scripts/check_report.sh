#!/usr/bin/env bash
# Renders softdob_estimate's OUT/report.html in headless Chromium and checks that it renders:
# the page's DOM after load has the report's body, its tables and every image loaded (the
# page's own inline script counts them into body[data-images-loaded]); every linked file
# exists in OUT; with SOFTDOB_REPORT_SCREENSHOT=1 (the default when run by hand; the ctest
# sets 0 to stay under 10 s) a screenshot OUT/report_screenshot.png is written and checked.
#   scripts/check_report.sh OUT [MIN_EVENT_ROWS]
# Exit 0 when it renders, 1 when a check fails, 77 when Chromium is not installed
# (Debian: chromium, scripts/install_deps.sh; ctest counts 77 as skipped).
set -euo pipefail
out="$(cd "${1:?usage: check_report.sh OUT [MIN_EVENT_ROWS]}" && pwd)"
min_events="${2:-0}"
browser="$(command -v chromium || command -v chromium-browser || true)"
if [ -z "$browser" ]; then
  echo "check_report: chromium not installed (scripts/install_deps.sh); skipped"
  exit 77
fi
page="$out/report.html"
[ -f "$page" ] || { echo "check_report: $page missing"; exit 1; }
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$profile"
       --allow-file-access-from-files --virtual-time-budget=5000)
dom="$("$browser" "${flags[@]}" --dump-dom "file://$page" 2>/dev/null)"
fail() { echo "check_report: $page: $*"; exit 1; }
grep -q 'id="softdob-report"' <<<"$dom" || fail "no report body in the rendered DOM"
images="$(sed -n 's/.*data-images="\([0-9]*\)".*/\1/p' <<<"$dom" | head -n1)"
loaded="$(sed -n 's/.*data-images-loaded="\([0-9]*\)".*/\1/p' <<<"$dom" | head -n1)"
[ -n "$images" ] && [ "$loaded" = "$images" ] || fail "$loaded of $images images loaded"
grep -q '<table id="flags">' <<<"$dom" || fail "no flags table"
grep -q '<pre id="summary">' <<<"$dom" || fail "no summary"
if [ "$min_events" -gt 0 ]; then
  rows="$(sed -n '/<table id="events">/,/<\/table>/p' <<<"$dom" | grep -c '<td>' || true)"
  [ "$rows" -ge "$min_events" ] || fail "events table has $rows rows, expected >= $min_events"
fi
# Every link is a file of the folder.
for f in $(grep -o 'href="[^"]*"' "$page" | sed 's/href="\(.*\)"/\1/' | sort -u); do
  [ -f "$out/$f" ] || fail "link to $f, which is not in $out"
done
shot=""
if [ "${SOFTDOB_REPORT_SCREENSHOT:-1}" = 1 ]; then
  "$browser" "${flags[@]}" --window-size=1200,2400 --screenshot="$out/report_screenshot.png" \
    "file://$page" > /dev/null 2>&1 || true
  [ -s "$out/report_screenshot.png" ] || fail "no screenshot"
  shot=", screenshot report_screenshot.png"
fi
echo "check_report: $page renders ($loaded of $images images$shot)"
