#!/usr/bin/env bash
# sasmc run --log, then sasmc replay of that log in all four modes: the controller replay is bit
# for bit, the indices come from the log, the residual and the open-loop re-simulation of the
# scenario's own plant are near zero (no disturbance in paper-sim).
set -euo pipefail
sasmc="$1"; scenario="$2"; d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
"$sasmc" run "$scenario" --log "$d/run.csv" >/dev/null
[ -f "$d/run.SASMC_II.csv" ] || { echo "no per-controller log $d/run.SASMC_II.csv"; ls "$d"; exit 1; }
"$sasmc" replay "$d/run.SASMC_II.csv" --scenario "$scenario" --controller "SASMC II" \
  --mode controller,indices,residual,resim --velocity log --residual-out "$d/res.csv" | tee "$d/out.txt"
grep -q "indices (6-2) from the log.*q_d from the log" "$d/out.txt"
grep -q "max difference 0 N.m.*bit for bit" "$d/out.txt"
grep -q "invariance (36): holds" "$d/out.txt"
grep -q "rows 10001" "$d/out.txt"
grep -q "model residual f = u - (M qdd" "$d/out.txt"
grep -q "windows 10, diverged 0" "$d/out.txt"
head -1 "$d/res.csv" | grep -q "^time,q_dot1,q_dot2,q_ddot1,q_ddot2,f_tilde1,f_tilde2$"
# The re-simulation follows the log to the integration error: every horizon's max below 1e-6 rad.
awk '/horizon \[s\]/{on=1; next} on && NF==6 { if ($5+0 > 1e-6) { print "resim error " $5 " at horizon " $1; bad=1 } n++ }
     END { if (n < 7) { print "too few horizons: " n; exit 1 } exit bad }' "$d/out.txt"
# Outputs are whole or absent: a replay whose log goes bad at row 5000 exits 2 and leaves neither
# --out nor --residual-out (not a well-formed shorter CSV that a later replay would accept), and an
# existing --out file stays as it was.
head -5001 "$d/run.SASMC_II.csv" > "$d/bad.csv"
echo "9.999,not-a-number$(head -2 "$d/run.SASMC_II.csv" | tail -1 | cut -d, -f3- | sed 's/^/,/')" >> "$d/bad.csv"
tail -n +5002 "$d/run.SASMC_II.csv" >> "$d/bad.csv"
echo "old" > "$d/kept.csv"
for out in "--out $d/ctrl.csv" "--residual-out $d/res2.csv" "--out $d/kept.csv"; do
  set +e
  # shellcheck disable=SC2086
  "$sasmc" replay "$d/bad.csv" --scenario "$scenario" --controller "SASMC II" --mode controller,residual --velocity log $out \
    > /dev/null 2> "$d/err.txt"; rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "replay of a log bad at row 5000 exited $rc, expected 2"; cat "$d/err.txt"; exit 1; }
  grep -q "bad.csv:5002" "$d/err.txt" || { echo "the error is not located at line 5002:"; cat "$d/err.txt"; exit 1; }
done
[ ! -e "$d/ctrl.csv" ] && [ ! -e "$d/res2.csv" ] || { echo "a failed replay left a shorter output log"; ls "$d"; exit 1; }
[ "$(cat "$d/kept.csv")" = old ] || { echo "a failed replay changed an existing output file"; exit 1; }
[ -z "$(find "$d" -name '*partial*')" ] || { echo "a failed replay left a temporary file"; ls "$d"; exit 1; }
echo "run --log / replay, four modes: ok"
