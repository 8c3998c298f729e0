#!/usr/bin/env bash
# Resume after kill -9 (sweep issue): for several kill times, start a sweep, SIGKILL it, resume it,
# and compare the exported rows with an uninterrupted run's, byte for byte.
set -euo pipefail
sasmc="$1"; sweep="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$sasmc" sweep "$sweep" --db "$work/full.db" --quiet --threads 2 >/dev/null
"$sasmc" export "$work/full.db" --csv "$work/full.csv"
killed=0
for delay in 0.05 0.3 0.8 1.5; do
  rm -f "$work/part.db"*
  "$sasmc" sweep "$sweep" --db "$work/part.db" --quiet --threads 2 --batch 4 >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -9 "$pid" 2>/dev/null; then killed=$((killed + 1)); fi
  wait "$pid" 2>/dev/null || true
  if [ ! -f "$work/part.db" ]; then
    "$sasmc" sweep "$sweep" --db "$work/part.db" --quiet --threads 2 >/dev/null
  else
    "$sasmc" sweep "$sweep" --db "$work/part.db" --resume --quiet --threads 1 >/dev/null
  fi
  "$sasmc" export "$work/part.db" --csv "$work/part.csv"
  if ! cmp -s "$work/full.csv" "$work/part.csv"; then
    echo "kill after ${delay}s: resumed rows differ from the uninterrupted run"
    diff "$work/full.csv" "$work/part.csv" | head -5
    exit 1
  fi
  echo "kill after ${delay}s: resumed store equals the uninterrupted run"
done
[ "$killed" -ge 2 ] || { echo "only $killed of the runs were still alive to kill: make the sweep longer"; exit 1; }
