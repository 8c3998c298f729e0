#!/usr/bin/env bash
# sasmc estimate on a simulated failure monotone in one parameter (tests/estimates/monotone_lu2.toml):
# the threshold x* of the payload by bisection on single runs (a one-point grid sweep each), the
# monotonicity around it checked, the true p = P(payload > x*) from the truncated normal; then
# subset simulation and cross-entropy over seeds (SASMC_CI_DEPTH=nightly: 100 seeds, else 3): the
# share of 95 % intervals containing p (at least 90 % at nightly depth; at submission every seed's
# interval must hold p), median simulations, median relative error, simulations per second.
set -euo pipefail
sasmc="$1"; dir="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
seeds=3; [ "${SASMC_CI_DEPTH:-}" = nightly ] && seeds=100
base="$(cd "$dir/../../scenarios" && pwd)/paper-sim.toml"
lu2() {  # payload -> L[u2] of one run
  cat > "$work/one.toml" <<TOML
[sweep]
name = "one"
base = "$base"
design = "grid"
seed = 1
controllers = ["SASMC II"]
[[parameter]]
name = "payload"
distribution = "grid"
values = [$1]
TOML
  rm -f "$work/one.db"
  "$sasmc" sweep "$work/one.toml" --db "$work/one.db" --quiet --threads 1 > /dev/null
  "$sasmc" export "$work/one.db" --csv - | python3 -c "import csv,sys; print(next(csv.DictReader(sys.stdin))['Lu[2]'])"
}
declare -f lu2 > "$work/lu2.sh"
echo "sasmc=\"$sasmc\"; work=\"$work\"; base=\"$base\"" >> "$work/lu2.sh"
python3 - "$work" <<'PY' > "$work/truth.txt"
import math, subprocess, sys
work = sys.argv[1]
def lu2(x): return float(subprocess.check_output(["bash", "-c", f"source {work}/lu2.sh; lu2 {x!r}"]).decode())
c = 7.5
lo, hi = 0.0, 8.0
assert lu2(lo) < c < lu2(hi), "L[u2] does not cross 7.5 on [0, 8]"
for _ in range(30):
    mid = 0.5 * (lo + hi)
    if lu2(mid) > c: hi = mid
    else: lo = mid
x = 0.5 * (lo + hi)
# Monotone around x*: increasing over x* -/+ 0.05, 0.01, 0.001 on either side.
pts = [x - 0.05, x - 0.01, x - 0.001, x + 0.001, x + 0.01, x + 0.05]
vals = [lu2(p) for p in pts]
assert all(b > a for a, b in zip(vals, vals[1:])), f"L[u2] not increasing around x* = {x}: {vals}"
assert vals[2] < c < vals[3]
F = lambda v: 0.5 * math.erfc(-(v - 2.0) / 0.6 / math.sqrt(2))
p = (F(8.0) - F(x)) / (F(8.0) - F(0.0))
print(f"{x!r} {p!r}")
PY
read -r xstar p < "$work/truth.txt"
echo "monotone: x* = $xstar (L[u2](x*) = 7.5), true p = $p"
for m in subset ce; do
  for k in $(seq 1 "$seeds"); do
    sed "s#^base = .*#base = \"$base\"#; s/^seed = 1$/seed = $((100 + k))/" "$dir/monotone_lu2.toml" > "$work/s$k.toml"
    t0=$(date +%s.%N)
    set +e
    "$sasmc" estimate "$work/s$k.toml" --db "$work/$m$k.db" --method "$m" --quiet > "$work/$m$k.txt"
    set -e
    t1=$(date +%s.%N)
    echo "$(python3 -c "print($t1 - $t0)")" > "$work/$m$k.sec"
  done
done
python3 - "$work" "$seeds" "$p" <<'PY'
import re, statistics, sys
work, seeds, p = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
bad = []
for m in ("subset", "ce"):
    cov = 0; sims = []; rel = []; rate = []; refused = 0
    for k in range(1, seeds + 1):
        t = open(f"{work}/{m}{k}.txt").read()
        s = int(re.search(r"simulations (\d+)", t).group(1)); sims.append(s)
        rate.append(s / float(open(f"{work}/{m}{k}.sec").read()))
        mm = re.search(r"p = ([0-9.e+-]+), 95 % interval \[([0-9.e+-]+), ([0-9.e+-]+)\]", t)
        if not mm: refused += 1; continue
        e, lo, hi = map(float, mm.groups())
        cov += lo <= p <= hi; rel.append(abs(e - p) / p)
    print(f"| monotone_lu2 (simulated) | {p:.3g} | {m} | {cov}/{seeds} | {refused} | {statistics.median(sims):.0f} | "
          f"{statistics.median(rel) if rel else float('nan'):.2f} | {statistics.median(rate):.0f} simulations/s |")
    need = seeds if seeds < 10 else -(-9 * seeds // 10)
    if cov < need: bad.append(f"{m}: {cov}/{seeds} intervals hold p (at least {need})")
for b in bad: print("MISSED:", b)
sys.exit(1 if bad else 0)
PY
echo "estimate monotone: ok"
