#!/usr/bin/env bash
# Reports (issue 8): a reproduction's and a small sweep's (with the trend of two stores and the
# theorem checks) are built and validated by report_check (links resolve, PNG/SVG of the stated
# size, not blank); report_check itself must catch a blank figure and a broken link; bad input
# exits 2 with a message.
set -euo pipefail
sasmc="$1"; check="$2"; dir="$3"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
set +e
"$sasmc" reproduce paper-sim --report "$work/repro" > "$work/repro.txt"; rc=$?
set -e
[ "$rc" -le 1 ] || { echo "reproduce --report exited $rc"; cat "$work/repro.txt"; exit 1; }
grep -q "report: $work/repro/index.html" "$work/repro.txt"
"$check" "$work/repro" --min-figures 10
for f in index_eM index_Lu payload_estimate control_input_sasmc2 initial_error_e initial_error_xi; do
  [ -f "$work/repro/$f.png" ] || { echo "missing figure $f"; exit 1; }
done
"$sasmc" sweep "$dir/checks.toml" --db "$work/checks.db" --quiet >/dev/null
"$sasmc" sweep "$dir/small.toml" --db "$work/a.db" --quiet >/dev/null
"$sasmc" sweep "$dir/small_worse.toml" --db "$work/b.db" --quiet >/dev/null
"$sasmc" report --db "$work/checks.db" --out "$work/checks" > /dev/null
"$check" "$work/checks" --min-figures 20
ls "$work/checks" | grep -q "tightness_theorem5_43.png" || { echo "no tightness figure"; exit 1; }
"$sasmc" report --db "$work/b.db" --db "$work/a.db" --out "$work/trend" --allow-different-sweeps > /dev/null   # two sweep files
"$check" "$work/trend" --min-figures 30
[ -f "$work/trend/trend_L2_e.png" ] || { echo "no trend figure"; exit 1; }
grep -q "Per controller and metric" "$work/trend/index.html"   # the summary's tables
# The page renders in headless Chromium (Debian's chromium, flags from the machine notes): a
# screenshot that is not blank.
if command -v chromium >/dev/null; then
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$work/chromium" --window-size=1200,1600 \
    --screenshot="$work/shot.png" "file://$work/repro/index.html" >/dev/null 2>&1 || { echo "chromium failed"; exit 1; }
  "$check" --screenshot "$work/shot.png"
else
  echo "chromium not installed: no screenshot (.ci/setup installs it)"
fi
# The checker can fail: a blank figure and a broken link.
cp -r "$work/trend" "$work/broken"
gnuplot -e "set terminal pngcairo size 760,440; set output '$work/broken/rates.png'; unset border; unset tics; unset key; set yrange [0:1]; plot [0:1] -1"
rm "$work/broken/data/box_L2_e.dat"
set +e
"$check" "$work/broken" > "$work/broken.txt"; rc=$?
set -e
[ "$rc" -eq 1 ] || { echo "report_check accepted a broken report"; cat "$work/broken.txt"; exit 1; }
grep -q "rates.png is blank" "$work/broken.txt"
grep -q "link data/box_L2_e.dat does not resolve" "$work/broken.txt"
# Bad input.
set +e
"$sasmc" report --db "$work/missing.db" --out "$work/x" 2> "$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "report of a missing store exited $rc, expected 2"; exit 1; }
grep -q "missing.db" "$work/err.txt"
set +e
"$sasmc" report --db "$work/a.db" --out "$work/y" --metrics L2_e,nope 2> "$work/err2.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "report with an unknown metric exited $rc, expected 2"; exit 1; }
grep -q '"nope"' "$work/err2.txt"
echo "reports: ok"
