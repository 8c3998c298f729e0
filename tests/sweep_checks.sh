#!/usr/bin/env bash
# A sweep with the theorem checks on: per-sample margins in the store, summary's check table, and
# the same rows for 1 and 2 threads.
set -euo pipefail
sasmc="$1"; dir="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$sasmc" sweep "$dir/checks.toml" --db "$work/one.db" --threads 1 --quiet >/dev/null
"$sasmc" sweep "$dir/checks.toml" --db "$work/two.db" --threads 2 --quiet >/dev/null
"$sasmc" export "$work/one.db" --csv "$work/one.csv"
"$sasmc" export "$work/two.db" --csv "$work/two.csv"
cmp "$work/one.csv" "$work/two.csv" || { echo "check margins differ between 1 and 2 threads"; exit 1; }
head -1 "$work/one.csv" | grep -q "check.theorem5_43.margin" || { echo "no check.theorem5_43.margin column"; exit 1; }
"$sasmc" summary "$work/one.db" > "$work/summary.txt"
grep -q "Theorem checks" "$work/summary.txt"
grep -Eq "SASMC I +theorem5_43 +8 +0 " "$work/summary.txt" || { echo "theorem5_43 row missing"; cat "$work/summary.txt"; exit 1; }
grep -Eq "SSMC II +pointwise_24 +8 +8 +0/8" "$work/summary.txt" || { echo "pointwise_24 row missing"; exit 1; }
echo "sweep with checks: ok"
