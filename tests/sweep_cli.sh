#!/usr/bin/env bash
# sweep -> summary -> export -> compare, with compare's exit code on a regression.
set -euo pipefail
sasmc="$1"; dir="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$sasmc" sweep "$dir/small.toml" --db "$work/a.db" --quiet >/dev/null
"$sasmc" sweep "$dir/small_worse.toml" --db "$work/b.db" --quiet >/dev/null
"$sasmc" summary "$work/a.db" --full > "$work/summary.txt"   # --full: every pair and the sensitivity from 10 samples
grep -q "Per controller and metric" "$work/summary.txt"
grep -q "Clopper-Pearson" "$work/summary.txt"
grep -q "Wilcoxon" "$work/summary.txt"
grep -q "spearman" "$work/summary.txt"
"$sasmc" export "$work/a.db" --csv "$work/a.csv" --json "$work/a.json"
[ "$(wc -l < "$work/a.csv")" -eq 49 ] || { echo "CSV: expected 1 + 24 x 2 rows"; exit 1; }
"$sasmc" compare "$work/a.db" "$work/a.db" > "$work/same.txt"   # exit 0
grep -q "no regression" "$work/same.txt"
set +e
"$sasmc" compare "$work/a.db" "$work/b.db" --allow-different-sweeps > "$work/worse.txt"; rc=$?   # small_worse.toml is another sweep
set -e
[ "$rc" -eq 1 ] || { echo "compare of a regressed sweep exited $rc, expected 1"; cat "$work/worse.txt"; exit 1; }
grep -q "REGRESSION" "$work/worse.txt"
set +e
"$sasmc" summary "$work/missing.db" 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "summary of a missing store exited $rc, expected 2"; exit 1; }
echo "sweep/summary/export/compare: ok"

# sasmc sample: a sample's file runs, and gives the stored row's L2[e] to the printed digits;
# an index outside the store names its range (exit 2) and writes nothing.
"$sasmc" sample "$work/a.db" 3 --out "$work/s3.toml" > /dev/null
"$sasmc" run "$work/s3.toml" > "$work/s3.txt"
want="$(awk -F, '$1 == 3 && $4 == "SASMC II" { printf "%.3e", $8 }' "$work/a.csv")"
grep -Eq "^SASMC II +ok +$want " "$work/s3.txt" || { echo "sample 3: expected L2[e] $want"; cat "$work/s3.txt"; exit 1; }
set +e
"$sasmc" sample "$work/a.db" 24 --out "$work/s24.toml" 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "sample 24 exited $rc, expected 2"; exit 1; }
grep -q "sample INDEX = 24: expected a sample of .*a.db (it holds 24 of the sweep's 24 samples, indices 0 to 23)" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
[ ! -e "$work/s24.toml" ] || { echo "sample 24 wrote a file"; exit 1; }
set +e
"$sasmc" sample "$work/a.db" 3 --out "$work/s3.toml" 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "a file that does not exist yet (or --force" "$work/err.txt" || { echo "sample over an existing file"; exit 1; }
echo "sample: ok"

# summary --by: per value of a parameter (rho: 4 choices) and in bins (payload).
"$sasmc" summary "$work/a.db" --by rho --metrics eM[2] > "$work/by.txt"
grep -q "By rho (4 values" "$work/by.txt" || { cat "$work/by.txt"; exit 1; }
[ "$(grep -c '^SASMC II .*eM\[2\]' "$work/by.txt")" -eq 4 ] || { echo "--by rho: expected 4 rows for SASMC II"; cat "$work/by.txt"; exit 1; }
"$sasmc" summary "$work/a.db" --by payload --bins 3 --metrics eM[2] > "$work/by2.txt"
grep -q "By payload (3 bins of equal counts" "$work/by2.txt" || { cat "$work/by2.txt"; exit 1; }
set +e
"$sasmc" summary "$work/a.db" --by mass 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q -- '--by = "mass": expected a parameter of the store: payload, rho' "$work/err.txt" || { echo "--by mass: rc $rc"; cat "$work/err.txt"; exit 1; }
echo "summary --by: ok"

# compare --paired: the same design on another integration (RK4 x 2 instead of
# x 1) agrees sample by sample; a design with another seed cannot be paired; a plant that moves
# every run (h_f 7 -> 3.5: other controllers) is MOVED, exit 1.
mkdir -p "$work/pair"
sed 's/^substeps = 1 .*/substeps = 2/' "$dir/../../scenarios/paper-sim.toml" > "$work/pair/base.toml"
grep -q '^substeps = 2' "$work/pair/base.toml" || { echo "could not edit substeps"; exit 1; }
sed 's#^base = .*#base = "base.toml"#' "$dir/small.toml" > "$work/pair/sweep.toml"
"$sasmc" sweep "$work/pair/sweep.toml" --db "$work/pair/x2.db" --quiet >/dev/null
"$sasmc" compare "$work/a.db" "$work/pair/x2.db" --allow-different-sweeps --paired > "$work/pair/ok.txt"
grep -q "paired by sample (--paired, 24 samples in both" "$work/pair/ok.txt" || { cat "$work/pair/ok.txt"; exit 1; }
grep -Eq "paired: worst median .* 0 moved" "$work/pair/ok.txt" || { cat "$work/pair/ok.txt"; exit 1; }
sed 's/^seed = .*/seed = 8/' "$work/pair/sweep.toml" > "$work/pair/other_seed.toml"
"$sasmc" sweep "$work/pair/other_seed.toml" --db "$work/pair/seed8.db" --quiet >/dev/null
set +e
"$sasmc" compare "$work/pair/x2.db" "$work/pair/seed8.db" --allow-different-sweeps --paired > /dev/null 2>"$work/pair/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "paired compare of two designs exited $rc, expected 2"; cat "$work/pair/err.txt"; exit 1; }
grep -q "the same design points in both stores" "$work/pair/err.txt" || { cat "$work/pair/err.txt"; exit 1; }
sed 's/^h_f = 7.0 /h_f = 3.5 /' "$work/pair/base.toml" > "$work/pair/base_hf.toml"
grep -q '^h_f = 3.5' "$work/pair/base_hf.toml" || { echo "could not edit h_f"; exit 1; }
sed 's#^base = .*#base = "base_hf.toml"#' "$work/pair/sweep.toml" > "$work/pair/hf.toml"
"$sasmc" sweep "$work/pair/hf.toml" --db "$work/pair/hf.db" --quiet >/dev/null
set +e
"$sasmc" compare "$work/pair/x2.db" "$work/pair/hf.db" --allow-different-sweeps --paired > "$work/pair/moved.txt"; rc=$?
set -e
[ "$rc" -eq 1 ] || { echo "paired compare of another plant exited $rc, expected 1"; cat "$work/pair/moved.txt"; exit 1; }
grep -q "MOVED" "$work/pair/moved.txt" || { cat "$work/pair/moved.txt"; exit 1; }
set +e
"$sasmc" compare "$work/a.db" "$work/pair/x2.db" --allow-different-sweeps --paired --by-distribution 'Ldu[9]' > /dev/null 2>"$work/pair/err2.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q -- "--by-distribution" "$work/pair/err2.txt" || { echo "a bad --by-distribution index was not refused"; cat "$work/pair/err2.txt"; exit 1; }
echo "compare --paired: ok"

# The DFKI arm: a sweep of its base scenario, its own index names in the summary,
# the report, and estimate on one of its indices.
"$sasmc" sweep "$dir/dfki_small.toml" --db "$work/dfki.db" --quiet > /dev/null
"$sasmc" summary "$work/dfki.db" --by actuator.delay > "$work/dfki_summary.txt"
grep -q "g1_hat_final \[N\*m\]" "$work/dfki_summary.txt" || { echo "the DFKI summary lacks the arm's estimates"; cat "$work/dfki_summary.txt"; exit 1; }
if grep -q "mp_hat_final" "$work/dfki_summary.txt"; then echo "the DFKI summary names the SCARA's estimate"; exit 1; fi
"$sasmc" report --db "$work/dfki.db" --out "$work/dfki_report" > /dev/null
grep -q "nominal run's figures are drawn for the SCARA only" "$work/dfki_report/index.html"
"$sasmc" estimate "$dir/dfki_estimate.toml" --db "$work/dfki_est.db" --method subset --level-size 100 --max-levels 4 > "$work/dfki_est.txt"
grep -q "failure: any of eM\[2\] > 0.0025" "$work/dfki_est.txt" || { cat "$work/dfki_est.txt"; exit 1; }
grep -Eq "^  p = [0-9.e-]+, 95 % interval" "$work/dfki_est.txt" || { cat "$work/dfki_est.txt"; exit 1; }
echo "DFKI sweep/summary/report/estimate: ok"
