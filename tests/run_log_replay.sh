#!/usr/bin/env bash
# sasmc run --log, then sasmc replay of that log through the same controller: bit for bit.
set -euo pipefail
sasmc="$1"; scenario="$2"; d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
"$sasmc" run "$scenario" --log "$d/run.csv" >/dev/null
[ -f "$d/run.SASMC_II.csv" ] || { echo "no per-controller log $d/run.SASMC_II.csv"; ls "$d"; exit 1; }
"$sasmc" replay "$d/run.SASMC_II.csv" --scenario "$scenario" --controller "SASMC II" --indices | tee "$d/out.txt"
grep -q "indices (6-2) from the log" "$d/out.txt"
grep -q "max difference 0 N.m.*bit for bit" "$d/out.txt"
grep -q "invariance (36): holds" "$d/out.txt"
grep -q "rows 10001" "$d/out.txt"
echo "run --log / replay: ok"
