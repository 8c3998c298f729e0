#!/usr/bin/env bash
# Reports: a reproduction's and a small sweep's (with the trend of two stores and the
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
# No figure of either report rotates its tic labels: long names (checks, key paths) go on the y axis
# of horizontal bars, one line each.
if grep -l "rotate" "$work"/checks/data/*.gp "$work"/repro/data/*.gp; then echo "rotated tic labels in the scripts above"; exit 1; fi
grep -q "with boxxyerror" "$work/checks/data/check_violations.gp" && grep -q "ytic(1)" "$work/checks/data/check_violations.gp" \
  || { echo "the check rates are not horizontal bars with the checks' names"; exit 1; }
# Per stored check its statement and whether the mutation table shows it able to fail.
grep -q "whether it was shown able to fail" "$work/checks/index.html" || { echo "no mutation provenance table"; exit 1; }
grep -q "yes: [0-9]* of the seeded faults" "$work/checks/index.html" || { echo "no check shown able to fail"; exit 1; }
"$sasmc" report --db "$work/b.db" --db "$work/a.db" --out "$work/trend" --allow-different-sweeps > /dev/null   # two sweep files
"$check" "$work/trend" --min-figures 30
[ -f "$work/trend/trend_L2_e.png" ] || { echo "no trend figure"; exit 1; }
grep -q "Per controller and metric" "$work/trend/index.html"   # the summary's tables
# The report's summary section is `sasmc summary` of the newest store (one function, one chatter
# threshold): its JSON beside the page equals summary --json's, the page holds the summary's text,
# and the rate figure's caption states the same threshold.
"$sasmc" summary "$work/b.db" --json "$work/b_summary.json" > "$work/b_summary.txt"
python3 - "$work/b_summary.json" "$work/trend/summary.json" "$work/b_summary.txt" "$work/trend/index.html" <<'PY'
import html, json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert a == b, "the report's summary.json differs from summary --json"
page = html.unescape(open(sys.argv[4]).read())
text = open(sys.argv[3]).read()
assert text.strip() in page, "the page's summary section is not the text of sasmc summary"
assert a["chatter_threshold"]["how"] in page.split("fraction of runs that diverged, failed, or chatter")[1], "the rate figure's threshold is another"
PY
# The sweep's definition heads the page; axes carry units; the palette is
# colour-blind safe with distinct markers; an empty box says why.
grep -q 'Sweep &quot;ci-small-worse&quot;\|Sweep "ci-small-worse"' "$work/trend/index.html" || { echo "no sweep name in the header"; exit 1; }
grep -q "base scenario .*paper-sim.toml" "$work/trend/index.html" || { echo "no base scenario in the header"; exit 1; }
grep -q "The sweep's parameters" "$work/trend/index.html" || { echo "no parameter table"; exit 1; }
grep -q "\[0, 6\]" "$work/trend/index.html" || { echo "no payload range in the parameter table"; exit 1; }
grep -q "set ylabel 'L2_e \[rad\]'" "$work/trend/data/box_L2_e.gp" || { echo "no unit on the box plot axis"; exit 1; }
# Every numeric axis of every figure names its unit in brackets (categorical axes have no label).
for gp in "$work"/trend/data/*.gp "$work"/repro/data/*.gp; do
  if grep -E "^set [xy]label '[^']" "$gp" | grep -vq '\['; then
    echo "an axis without a unit in $gp:"; grep -E '^set [xy]label' "$gp"; exit 1
  fi
done
grep -q '#0072B2' "$work/trend/data/box_L2_e.gp" || { echo "not the colour-blind-safe palette"; exit 1; }
# --by draws each metric and the divergence rate against a parameter; the worst samples are
# linked as scenario files that run.
"$sasmc" report --db "$work/a.db" --out "$work/by" --by rho --metrics L2_e > /dev/null
for f in by_rho_L2_e by_rho_diverged; do [ -f "$work/by/$f.png" ] || { echo "no $f figure"; exit 1; }; done
grep -q "set xlabel 'rho \[1\]'" "$work/by/data/by_rho_L2_e.gp" || { echo "no unit on the --by axis"; exit 1; }
first="$(grep -o 'samples/sample_[0-9]*\.toml' "$work/by/index.html" | head -1)"
[ -n "$first" ] && "$sasmc" run "$work/by/$first" > /dev/null || { echo "no runnable worst-sample file linked"; exit 1; }
grep -q "<a href=\"$first\">" "$work/by/index.html" || { echo "the worst-sample link is not a link"; exit 1; }
grep -q "&lt;a href=" "$work/by/index.html" && { echo "a link shown as escaped markup"; exit 1; }
"$sasmc" sweep "$dir/gate_delay2_ac.toml" --db "$work/d2.db" --quiet >/dev/null
"$sasmc" report --db "$work/d2.db" --out "$work/d2" > /dev/null
grep -q "SASMC II (none: diverged 8/8, failed 0/8)" "$work/d2/data/box_L2_e.gp" || { echo "an empty box does not say why"; exit 1; }
# Time series of every controller: the reproduction's runs, and a sweep's nominal run.
for f in series_e1 series_e2 series_u1 series_u2; do
  [ -f "$work/repro/$f.png" ] || { echo "no $f figure in the reproduction report"; exit 1; }
  [ -f "$work/trend/nominal_$f.png" ] || { echo "no nominal_$f figure in the sweep report"; exit 1; }
done
grep -q "'SSMC I(ii)'" "$work/repro/data/series_u1.gp" || { echo "the time series lack a controller"; exit 1; }
# Figures fit for a paper. (1) Every sample is drawn: the largest torque u2 of SSMC I(ii) in its
# envelope equals the full run's (reproduce --csv writes every sample); a series thinned to every
# 10th sample misses it (135.7 against 162.3 N*m in 6-4).
"$sasmc" reproduce paper-sim --csv "$work/repro_csv" > /dev/null || [ $? -eq 1 ]
want="$(awk -F, 'NR == 1 {for (i = 1; i <= NF; ++i) if ($i == "tau2") c = i; next} {if (m == "" || $c + 0 > m + 0) m = $c} END {print m}'   "$work/repro_csv/SSMC_I_ii.csv")"
got="$(awk 'NR == 1 {for (i = 2; i <= NF; ++i) if ($i == "SSMC_I_ii_max") c = i - 1; next} $c != "NaN" {if (m == "" || $c + 0 > m + 0) m = $c} END {print m}'   "$work/repro/data/series_u2.dat")"
awk -v a="$want" -v b="$got" 'BEGIN {d = a - b; if (d < 0) d = -d; exit !(a != "" && b != "" && d <= 1e-8 * (a < 0 ? -a : a))}'   || { echo "the u2 figure does not keep SSMC I(ii)'s largest sample: $got against $want"; head -1 "$work/repro/data/series_u2.dat"; exit 1; }
# (2) The paper's symbols as UTF-8 text, never enhanced-text markup or ASCII stand-ins.
grep -q "set ylabel 'u₂ \[N·m\]'" "$work/repro/data/series_u2.gp" || { echo "no u₂ [N·m] label"; exit 1; }
grep -q "set ylabel 'ξ \[rad/s\]'" "$work/repro/data/initial_error_xi.gp" || { echo "no ξ label"; exit 1; }
grep -q "L\[Δu\]" "$work/repro/data/index_Ldu.gp" || { echo "no L[Δu] in the chattering figure"; exit 1; }
grep -q "'10⁻²' 1e-2" "$work/repro/data/index_eM.gp" || { echo "the log axis' decades are not 10⁻ⁿ"; exit 1; }
if grep -lE "^set (title|xlabel|ylabel) '.*(xi_|e_[12]|u_[12]|L\[du\]|\^\{)" "$work"/repro/data/*.gp; then
  echo "an ASCII stand-in for a symbol in the scripts above"; exit 1
fi
grep -q "set termoption noenhanced" "$work/repro/data/series_u2.gp" || { echo "enhanced text is on"; exit 1; }
# (3) The transient on a logarithmic time axis, and a caption that states the data's numbers.
grep -q "set logscale x" "$work/repro/data/initial_error_xi.gp" || { echo "the ξ figure has no logarithmic time"; exit 1; }
grep -q "removes the reaching transient" "$work/repro/index.html" && { echo "a caption contradicts the data"; exit 1; }
grep -q "in the first 10 ms ξ₁ spans \[" "$work/repro/index.html" || { echo "the ξ caption does not state the first 10 ms"; exit 1; }
# (4) Journal sizes: a two-column figure is 7.16 in wide in its PDF (515 pt) and the page links its PDF.
grep -q 'href="series_u2.pdf"' "$work/repro/index.html" || { echo "no PDF link"; exit 1; }
grep -aqE "MediaBox \[ ?0 0 515 " "$work/repro/series_u2.pdf" \
  || { echo "series_u2.pdf is not 7.16 in wide"; grep -ao "MediaBox[^]]*]" "$work/repro/series_u2.pdf" | head -2; exit 1; }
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
# Names are data (untrusted inputs): a controller named with backquotes, $( ), quotes and a single
# quote runs no command when its report is drawn (gnuplot expands `...` in double-quoted strings),
# the page shows the name as written (escaped), and `run --csv` keeps its files inside its folder.
# A name with a newline ("!cmd" on a line of its own is a gnuplot shell command) is refused by the
# parser, located, exit 2, and leaves no output behind.
hostile="$dir/../scenarios_hostile"
mkdir -p "$work/hostile/cwd"
(cd "$work/hostile/cwd" && "$sasmc" run "$hostile/names.toml" --report "$work/hostile/rep" --csv "$work/hostile/csv" \
   > "$work/hostile/out.txt") || { echo "run --report of the hostile names failed"; cat "$work/hostile/out.txt"; exit 1; }
for f in F G; do
  if [ -n "$(find "$work" "$hostile" -name "$f")" ]; then echo "a controller name ran a command: file $f was created"; exit 1; fi
done
grep -qF "x\`touch F\`\$(touch G)&quot;y'/../z" "$work/hostile/rep/index.html" || { echo "the page does not show the name as written"; exit 1; }
grep -qF "title 'x\`touch F\`\$(touch G)\"y''/../z' noenhanced" "$work/hostile/rep/data/series_e1.gp" \
  || { echo "the name is not single-quoted in the script"; grep title "$work/hostile/rep/data/series_e1.gp"; exit 1; }
[ "$(find "$work/hostile/csv" -name '*.csv' | wc -l)" -eq 2 ] && [ -z "$(find "$work/hostile" -maxdepth 1 -name '*.csv')" ] \
  || { echo "run --csv wrote outside its folder"; find "$work/hostile"; exit 1; }
"$check" "$work/hostile/rep" --min-figures 4
set +e
(cd "$work/hostile/cwd" && "$sasmc" run "$hostile/newline.toml" --report "$work/hostile/rep2" --csv "$work/hostile/csv2" 2> "$work/hostile/err.txt"); rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "a name with a newline exited $rc, expected 2"; exit 1; }
grep -q 'newline.toml:[0-9]*: controller\[0\]\.name = "a\\n!touch H": expected a name without control characters' "$work/hostile/err.txt" \
  || { echo "the refusal is not located:"; cat "$work/hostile/err.txt"; exit 1; }
[ ! -e "$work/hostile/rep2" ] && [ ! -e "$work/hostile/csv2" ] && [ -z "$(find "$work" -name H)" ] \
  || { echo "a refused scenario left output behind"; exit 1; }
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
