#!/usr/bin/env bash
# sasmc estimate: the three estimators on failures of known probability (on the parameters alone: no
# simulation), Monte Carlo's stops, the outcomes without an estimate (flat, not reached, refused:
# exit 1), --resume replaying the store, bad input. Coverage over many seeds: estimate_coverage.cpp.
set -euo pipefail
sasmc="$1"; dir="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The interval printed must contain the known p; and at most `max_points` points may be used.
within() {  # file p max_points
  python3 - "$@" <<'PY'
import re, sys
text = open(sys.argv[1]).read(); p = float(sys.argv[2]); most = int(sys.argv[3])
m = re.search(r"p = ([0-9.e+-]+), 95 % interval \[([0-9.e+-]+), ([0-9.e+-]+)\]", text)
n = int(re.search(r"points (\d+)", text).group(1))
assert m, text
est, lo, hi = map(float, m.groups())
if not (lo <= p <= hi): sys.exit(f"{sys.argv[1]}: p = {p} outside [{lo}, {hi}] (estimate {est})\n{text}")
if n > most: sys.exit(f"{sys.argv[1]}: {n} points, more than {most}\n{text}")
PY
}
# P(payload > 5.94) = 0.01 under U[0, 6].
"$sasmc" estimate "$dir/known_1e-2.toml" --db "$work/mc.db" --quiet > "$work/mc.txt"
within "$work/mc.txt" 0.01 20000
grep -q "simulations 0 (the failure is on parameters alone" "$work/mc.txt"
"$sasmc" estimate "$dir/known_1e-2.toml" --db "$work/ss.db" --method subset --quiet > "$work/ss.txt"
within "$work/ss.txt" 0.01 4000
grep -q "acceptance per level:" "$work/ss.txt" && grep -q "replicates (4):" "$work/ss.txt" || { cat "$work/ss.txt"; exit 1; }
"$sasmc" estimate "$dir/known_1e-2.toml" --db "$work/ce.db" --method ce --quiet > "$work/ce.txt"
within "$work/ce.txt" 0.01 5000
grep -q "largest weight's share" "$work/ce.txt" && grep -q "fitted density: 0.1 nominal" "$work/ce.txt" || { cat "$work/ce.txt"; exit 1; }
python3 -c "import json,sqlite3,sys; c=sqlite3.connect(sys.argv[1]); j=json.loads(c.execute(\"select value from meta where key='estimate'\").fetchone()[0]); assert j['status']=='estimate' and j['ess']>0 and 0<j['max_weight_share']<1 and j['density'][0]['mean'], j" "$work/ce.db"
# 1e-5 (a product of two events): plain Monte Carlo's 20,000 points see none; the rare-event
# estimators find it within their intervals in about 6,300 and 5,000 points.
"$sasmc" estimate "$dir/known_1e-5.toml" --db "$work/mc5.db" --quiet > "$work/mc5.txt"
grep -q "p = 0, 95 % interval \[0, 0.0001844\]" "$work/mc5.txt" || { cat "$work/mc5.txt"; exit 1; }
"$sasmc" estimate "$dir/known_1e-5.toml" --db "$work/ss5.db" --method subset --quiet > "$work/ss5.txt"
within "$work/ss5.txt" 1e-5 8000
"$sasmc" estimate "$dir/known_1e-5.toml" --db "$work/ce5.db" --method ce --quiet > "$work/ce5.txt"
within "$work/ce5.txt" 1e-5 12000
# With ten parameters the failure ignores both hold their intervals (cross-entropy's fit keeps the
# axes it cannot tell from the nominal at N(0, 1)).
"$sasmc" estimate "$dir/known_1e-5_12_parameters.toml" --db "$work/ss12.db" --method subset --quiet > "$work/ss12.txt"
within "$work/ss12.txt" 1e-5 8000
"$sasmc" estimate "$dir/known_1e-5_12_parameters.toml" --db "$work/ce12.db" --method ce --quiet > "$work/ce12.txt"
within "$work/ce12.txt" 1e-5 12000
# Outcomes without an estimate: exit 1, no p, the reason and what to do instead.
none() {  # expected-text args...
  local want="$1"; shift
  set +e
  "$sasmc" estimate "$@" --quiet > "$work/none.txt"; local rc=$?
  set -e
  [ "$rc" -eq 1 ] || { echo "estimate $*: exit $rc, expected 1"; cat "$work/none.txt"; exit 1; }
  grep -qF -- "$want" "$work/none.txt" || { echo "estimate $*: expected '$want'"; cat "$work/none.txt"; exit 1; }
  ! grep -q "p = .*interval" "$work/none.txt" || { echo "estimate $*: printed an interval"; cat "$work/none.txt"; exit 1; }
}
# A status (every point 0 or 1): distinct points tie across the split.
none "stopped: flat: at level 0 distinct points share the performance 0 across the split" \
  "$dir/flat_status.toml" --db "$work/flat.db" --method subset --level-size 20
grep -q "simulations 80," "$work/none.txt" || { cat "$work/none.txt"; exit 1; }
# A threshold these levels never reach: its own status, never p = 0 [0, 1].
none "stopped: not reached: the highest value seen is" "$dir/known_1e-5.toml" --db "$work/nr.db" --method subset --max-levels 3
grep -q "no estimate (not_reached)" "$work/none.txt" || { cat "$work/none.txt"; exit 1; }
none "stopped: not reached: the highest value seen is" "$dir/known_1e-5.toml" --db "$work/nrce.db" --method ce --max-levels 2
# A threshold beyond a parameter's range (payload above 7 under U[0, 6]): cross-entropy's elite piles
# on the bound's value, which it must not blame on a status alone; subset simulation says not reached.
sed "s#^base = .*#base = \"$(cd "$dir/../../scenarios" && pwd)/paper-sim.toml\"#; s/^above = 5.94\$/above = 7.0/" "$dir/known_1e-2.toml" > "$work/out_of_range.toml"
none "the highest value seen (the threshold is 1), which " "$work/out_of_range.toml" --db "$work/oor_ce.db" --method ce
grep -qF "either its largest value over the parameters' range" "$work/none.txt" || { cat "$work/none.txt"; exit 1; }
none "stopped: not reached: the highest value seen is 0.857143" "$work/out_of_range.toml" --db "$work/oor_ss.db" --method subset
# A union of two regions: one Gaussian is refused before any point; two Gaussians and subset hold p.
none "refused: the failure is a union of 2 conditions" "$dir/known_union_1.1e-2.toml" --db "$work/u1.db" --method ce
grep -q "points 0," "$work/none.txt" || { cat "$work/none.txt"; exit 1; }
"$sasmc" estimate "$dir/known_union_1.1e-2.toml" --db "$work/u2.db" --method ce --ce-components 2 --quiet > "$work/u2.txt"
within "$work/u2.txt" 0.01099 5000
"$sasmc" estimate "$dir/known_union_1.1e-2.toml" --db "$work/u3.db" --method subset --quiet > "$work/u3.txt"
within "$work/u3.txt" 0.01099 5000
# Sequential stops: the relative precision, and SPRT deciding both ways.
"$sasmc" estimate "$dir/known_1e-2.toml" --db "$work/rel.db" --rel-precision 0.3 --batch 500 --quiet > "$work/rel.txt"
grep -q "stopped: the interval's half-width is below 0.3 of the estimate" "$work/rel.txt" || { cat "$work/rel.txt"; exit 1; }
within "$work/rel.txt" 0.01 19999
"$sasmc" estimate "$dir/known_1e-2.toml" --db "$work/sprt1.db" --sprt 0.002,0.005,0.05,0.05 --batch 200 --quiet > "$work/sprt1.txt"
grep -q "SPRT (p0 0.002, p1 0.005): p >= p1" "$work/sprt1.txt" || { cat "$work/sprt1.txt"; exit 1; }
"$sasmc" estimate "$dir/known_1e-2.toml" --db "$work/sprt2.db" --sprt 0.02,0.05,0.05,0.05 --batch 200 --quiet > "$work/sprt2.txt"
grep -q "SPRT (p0 0.02, p1 0.05): p <= p0" "$work/sprt2.txt" || { cat "$work/sprt2.txt"; exit 1; }
# --resume replays the store: the same estimate; other options are refused.
"$sasmc" estimate "$dir/known_1e-5.toml" --db "$work/ss5.db" --method subset --quiet --resume > "$work/ss5b.txt"
diff "$work/ss5.txt" "$work/ss5b.txt"
set +e
"$sasmc" estimate "$dir/known_1e-5.toml" --db "$work/ss5.db" --method subset --level-size 500 --resume 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "expected the store of this estimate" "$work/err.txt" || { echo "resume with other options: rc $rc"; cat "$work/err.txt"; exit 1; }
# kill -9 during an estimate that simulates, then --resume: the estimate of an uninterrupted run (the
# points the store holds are read, the rest run). Whether the kill lands mid-run depends on the
# machine's speed; the comparison holds either way.
real=(estimate "$dir/real_1e-3.toml" --budget 30000 --batch 2000 --quiet)
"$sasmc" "${real[@]}" --db "$work/k1.db" > /dev/null 2>&1 &
pid=$!
sleep 1.5
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
"$sasmc" "${real[@]}" --db "$work/k1.db" --resume | sed 's/k1\.db/X.db/' > "$work/k1.txt"
"$sasmc" "${real[@]}" --db "$work/k2.db" | sed 's/k2\.db/X.db/' > "$work/k2.txt"
diff "$work/k1.txt" "$work/k2.txt" || { echo "resume after kill -9 gave another estimate"; exit 1; }
# Bad input: each a located error, exit 2, nothing written.
bad() {  # expected-message args...
  local want="$1"; shift
  set +e
  "$sasmc" estimate "$@" --db "$work/bad.db" 2>"$work/err.txt"; local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "estimate $*: exit $rc, expected 2"; cat "$work/err.txt"; exit 1; }
  grep -qF -- "$want" "$work/err.txt" || { echo "estimate $*: expected '$want'"; cat "$work/err.txt"; exit 1; }
  [ ! -e "$work/bad.db" ] || { echo "estimate $*: wrote a store"; exit 1; }
}
bad "--sprt = \"0.05,0.01,0.05,0.05\": expected p0,p1,alpha,beta with 0 < p0 < p1 < 1" "$dir/known_1e-2.toml" --sprt 0.05,0.01,0.05,0.05
bad "--method = \"mcmc\": expected monte_carlo (mc), subset or cross_entropy (ce)" "$dir/known_1e-2.toml" --method mcmc
bad "--sprt = (given): expected only with --method monte_carlo" "$dir/known_1e-2.toml" --method subset --sprt 0.01,0.02,0.05,0.05
bad "--budget = 500: expected only with --method monte_carlo" "$dir/known_1e-2.toml" --method subset --budget 500
bad "--level-size = 1005: expected a number of points per level that p_level = 0.1 divides" "$dir/known_1e-2.toml" --method subset --level-size 1005
bad "--replicates = 3: expected only with --method subset" "$dir/known_1e-2.toml" --method ce --replicates 3
bad "--replicates = 1: expected an integer in [2, 1000]" "$dir/known_1e-2.toml" --method subset --replicates 1
bad "--ce-components = 2: expected only with --method cross_entropy" "$dir/known_1e-2.toml" --method subset --ce-components 2
bad "--ce-defensive = 1.5: expected a share in (0, 1)" "$dir/known_1e-2.toml" --method ce --ce-defensive 1.5
for f in "$dir"/bad_*.toml; do
  bad "$(sed -n '1s/^# expect: //p' "$f")" "$f"
done
# Nightly depth: the real rare case (real_1e-3.toml, simulations through the controllers): plain Monte
# Carlo at 100,000 samples is the reference; subset simulation and cross-entropy must contain its
# estimate in their intervals with at most 10,000 simulations each (10x fewer).
if [ "${SASMC_CI_DEPTH:-}" = nightly ]; then
  "$sasmc" estimate "$dir/real_1e-3.toml" --db "$work/real_mc.db" --batch 20000 --quiet > "$work/real_mc.txt"
  p_mc="$(sed -n 's/^  p = \([0-9.e+-]*\),.*/\1/p' "$work/real_mc.txt")"
  for m in subset ce; do
    "$sasmc" estimate "$dir/real_1e-3.toml" --db "$work/real_$m.db" --method $m --quiet > "$work/real_$m.txt"
    within "$work/real_$m.txt" "$p_mc" 10000
  done
  cat "$work"/real_*.txt
fi
echo "estimate: ok"
