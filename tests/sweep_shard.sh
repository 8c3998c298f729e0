#!/usr/bin/env bash
# Shards without MPI: sweep --shard i/N into one store per shard, then sasmc merge;
# the merged rows equal the single-process run's, byte for byte, for N = 3 and N = 2. merge refuses
# shards of another sweep and names missing samples (exit 2).
set -euo pipefail
sasmc="$1"; dir="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$sasmc" sweep "$dir/small.toml" --db "$work/whole.db" --quiet --threads 2 >/dev/null
"$sasmc" export "$work/whole.db" --csv "$work/whole.csv"
for n in 3 2; do
  for ((i = 0; i < n; i++)); do
    "$sasmc" sweep "$dir/small.toml" --shard "$i/$n" --db "$work/shard_${i}_of_$n.db" --quiet --threads 1 >/dev/null
  done
  "$sasmc" merge "$work/merged_$n.db" "$work"/shard_*_of_$n.db > "$work/merge.txt"
  grep -q "24 samples from $n shard stores" "$work/merge.txt" || { cat "$work/merge.txt"; exit 1; }
  "$sasmc" export "$work/merged_$n.db" --csv "$work/merged_$n.csv"
  cmp "$work/whole.csv" "$work/merged_$n.csv" || { echo "N=$n: merged rows differ from the single-process run"; exit 1; }
  echo "N=$n: merged shards equal the single-process run"
done

expect_fail() {  # expect_fail REGEX CMD...: exit 2 and REGEX in stderr
  local regex="$1"; shift
  set +e
  "$@" >/dev/null 2>"$work/err.txt"; local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "exit $rc, expected 2: $*"; cat "$work/err.txt"; exit 1; }
  grep -Eq -e "$regex" "$work/err.txt" || { echo "message does not match /$regex/: $*"; cat "$work/err.txt"; exit 1; }
}
# Another sweep's shard.
"$sasmc" sweep "$dir/small_worse.toml" --shard 1/3 --db "$work/worse_1_of_3.db" --quiet >/dev/null
expect_fail "shard store \"$work/worse_1_of_3.db\" = sweep hash [0-9a-f]+, seed 7: expected the sweep of the first shard.*different sweeps" \
  "$sasmc" merge "$work/out.db" "$work/shard_0_of_3.db" "$work/worse_1_of_3.db" "$work/shard_2_of_3.db"
# A missing shard.
expect_fail "no shard store holds samples 1, 4, 7, 10, 13, 16, 19, 22 \(8 samples\) \(no store of shard 1/3 given\)" \
  "$sasmc" merge "$work/out.db" "$work/shard_0_of_3.db" "$work/shard_2_of_3.db"
# Doubled samples (shards of two different splits).
expect_fail "shard stores \"$work/shard_0_of_3.db\" \(shard 0/3\) and \"$work/shard_0_of_2.db\" \(shard 0/2\) both hold samples 0, 6, 12, 18" \
  "$sasmc" merge "$work/out.db" "$work/shard_0_of_3.db" "$work/shard_0_of_2.db" "$work/shard_1_of_2.db" "$work/shard_1_of_3.db" "$work/shard_2_of_3.db"
[ ! -e "$work/out.db" ] || { echo "a refused merge left out.db"; exit 1; }
# Bad --shard values, and a resume with another shard.
expect_fail "--shard = \"3/3\": expected i/N with integers 0 <= i < N" "$sasmc" sweep "$dir/small.toml" --shard 3/3 --db "$work/x.db"
expect_fail "--shard = \"1\": expected i/N" "$sasmc" sweep "$dir/small.toml" --shard 1 --db "$work/x.db"
expect_fail "a store of shard 1/3: expected the store of shard 1/2" \
  "$sasmc" sweep "$dir/small.toml" --shard 1/2 --db "$work/shard_1_of_3.db" --resume
echo "merge refuses other sweeps, missing and doubled samples: ok"
