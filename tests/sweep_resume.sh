#!/usr/bin/env bash
# Resume after kill -9: for several kill times, start a sweep, SIGKILL it, resume it,
# and compare the exported rows with an uninterrupted run's, byte for byte. Then two writers: a
# --resume while another sweep writes the store is refused at once, naming that process.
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

# A second writer on a store another sweep is writing: refused at once (exit 2), naming the holder;
# a reader is not; once the holder is killed, --resume completes the store.
rm -f "$work/two.db"*
"$sasmc" sweep "$sweep" --db "$work/two.db" --quiet --threads 1 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do [ -f "$work/two.db" ] && break; sleep 0.05; done
rc=0
"$sasmc" sweep "$sweep" --db "$work/two.db" --resume --quiet --threads 1 >/dev/null 2>"$work/two.err" || rc=$?
kill -0 "$pid" 2>/dev/null || { echo "the first sweep ended before the second writer was tried: make the sweep longer"; exit 1; }
[ "$rc" -eq 2 ] || { echo "second writer: exit $rc, expected 2"; cat "$work/two.err"; exit 1; }
grep -q "expected a results store no other process is writing (held by process pid $pid on host " "$work/two.err" ||
  { echo "second writer: the refusal does not name process $pid:"; cat "$work/two.err"; exit 1; }
"$sasmc" summary "$work/two.db" >/dev/null
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
"$sasmc" sweep "$sweep" --db "$work/two.db" --resume --quiet --threads 2 >/dev/null
"$sasmc" export "$work/two.db" --csv "$work/two.csv"
cmp -s "$work/full.csv" "$work/two.csv" || { echo "second writer: the store resumed after the refusal differs"; exit 1; }
echo "a second writer is refused naming process $pid; after its kill -9 the store resumes"
