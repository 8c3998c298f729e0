#!/usr/bin/env bash
# sweep -> summary -> export -> compare, with compare's exit code on a regression (sweep issue).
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
