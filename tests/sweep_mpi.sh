#!/usr/bin/env bash
# MPI sweeps: mpirun -np 2 gives the single-process rows byte for byte; after one
# rank is killed (SIGKILL, mpirun then ends the job) a --resume with the same -np completes the
# sweep with the same rows; bad uses exit non-zero with a message. $1 is sasmc-mpi (the executable
# that links MPI), $4 the plain sasmc, which loads no MPI and under mpirun names sasmc-mpi.
set -euo pipefail
sasmc="$1"; dir="$2"; mpirun="${3:-mpirun}"; plain="${4:-$1}"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mpi=("$mpirun" --allow-run-as-root --oversubscribe)

"$plain" sweep "$dir/small.toml" --db "$work/whole.db" --quiet --threads 2 >/dev/null
"$plain" export "$work/whole.db" --csv "$work/whole.csv"
if [ "$plain" != "$sasmc" ]; then
  set +e
  "${mpi[@]}" -np 2 "$plain" sweep "$dir/small.toml" --db "$work/plain.db" --quiet >/dev/null 2>"$work/err.txt"; rc=$?
  set -e
  [ "$rc" -ne 0 ] || { echo "plain sasmc under mpirun exited 0"; exit 1; }
  grep -q "expected sasmc-mpi under the launcher" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
  [ ! -e "$work/plain.db" ] || { echo "plain sasmc under mpirun wrote a store"; exit 1; }
  echo "sasmc under mpirun: refused, naming sasmc-mpi"
fi
"${mpi[@]}" -np 2 "$sasmc" sweep "$dir/small.toml" --db "$work/mpi.db" --quiet --threads 1 > "$work/out.txt"
grep -q "(2 MPI ranks): 24 samples run" "$work/out.txt" || { cat "$work/out.txt"; exit 1; }
"$sasmc" export "$work/mpi.db" --csv "$work/mpi.csv"
cmp "$work/whole.csv" "$work/mpi.csv" || { echo "mpirun -np 2: rows differ from the single-process run"; exit 1; }
ls "$work"/mpi.db.rank-* >/dev/null 2>&1 && { echo "rank stores left after the merge"; exit 1; }
echo "mpirun -np 2: rows equal the single-process run"

# Three ranks, two threads each (oversubscribed): the same rows.
"${mpi[@]}" -np 3 "$sasmc" sweep "$dir/small.toml" --db "$work/mpi3.db" --quiet --threads 2 >/dev/null
"$sasmc" export "$work/mpi3.db" --csv "$work/mpi3.csv"
cmp "$work/whole.csv" "$work/mpi3.csv" || { echo "mpirun -np 3: rows differ"; exit 1; }
echo "mpirun -np 3: rows equal the single-process run"

# An existing store without --resume: every rank refuses, exit non-zero.
set +e
"${mpi[@]}" -np 2 "$sasmc" sweep "$dir/small.toml" --db "$work/mpi.db" --quiet >/dev/null 2>"$work/err.txt"; rc=$?
set -e
[ "$rc" -ne 0 ] || { echo "mpirun onto an existing store exited 0"; exit 1; }
grep -q "results store \"$work/mpi.db\" = a file that already exists" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
# A resume of the merged store: nothing to run.
"${mpi[@]}" -np 2 "$sasmc" sweep "$dir/small.toml" --db "$work/mpi.db" --quiet --resume | grep -q "complete already"

# Kill one rank mid-way, then resume.
"$sasmc" sweep "$dir/resume.toml" --db "$work/rwhole.db" --quiet --threads 2 >/dev/null
"$sasmc" export "$work/rwhole.db" --csv "$work/rwhole.csv"
killed=0
for delay in 1.0 2.0; do
  rm -f "$work"/rmpi.db*
  "${mpi[@]}" -np 2 "$sasmc" sweep "$dir/resume.toml" --db "$work/rmpi.db" --quiet --threads 1 --batch 4 >/dev/null 2>&1 &
  mpid=$!
  sleep "$delay"
  rank_pid="$(pgrep -P "$mpid" | head -1 || true)"
  what="finished before the kill"
  if [ -n "$rank_pid" ] && kill -9 "$rank_pid" 2>/dev/null; then killed=$((killed + 1)); what="rank $rank_pid killed"; fi
  wait "$mpid" 2>/dev/null || true
  if [ ! -e "$work/rmpi.db" ]; then
    # A different -np on resume is refused (it would split the samples differently).
    set +e
    "${mpi[@]}" -np 3 "$sasmc" sweep "$dir/resume.toml" --db "$work/rmpi.db" --quiet --resume >/dev/null 2>"$work/err.txt"; rc=$?
    set -e
    [ "$rc" -ne 0 ] || { echo "resume with -np 3 of a -np 2 run exited 0"; exit 1; }
    grep -q "of an MPI run with 2 ranks: expected the number of ranks the sweep was started with" "$work/err.txt" \
      || { cat "$work/err.txt"; exit 1; }
    "${mpi[@]}" -np 2 "$sasmc" sweep "$dir/resume.toml" --db "$work/rmpi.db" --quiet --resume --threads 1 >/dev/null
  fi
  "$sasmc" export "$work/rmpi.db" --csv "$work/rmpi.csv"
  cmp "$work/rwhole.csv" "$work/rmpi.csv" || { echo "kill after ${delay}s: resumed rows differ"; exit 1; }
  echo "after ${delay}s $what: the store equals the single-process run"
done
[ "$killed" -ge 1 ] || { echo "no rank was still alive to kill: make the sweep longer"; exit 1; }
