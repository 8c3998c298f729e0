#!/usr/bin/env bash
# What a user reads about stores: `report` of a store cut in half prints nothing on stdout (no stray
# "report: ") and says on stderr that the file is damaged and what to do (the WAL, --resume,
# sqlite3 .recover), exit 2; `compare` of two runs where every run is ok prints no empty
# status-rates table.
set -euo pipefail
sasmc="$1"; sweep="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$sasmc" sweep "$sweep" --db "$work/s.db" --quiet > /dev/null
size="$(stat -c %s "$work/s.db")"
head -c "$((size / 2))" "$work/s.db" > "$work/half.db"
for cmd in report summary; do
  set +e
  if [ "$cmd" = report ]; then "$sasmc" report --db "$work/half.db" --out "$work/r" > "$work/out.txt" 2> "$work/err.txt"; rc=$?
  else "$sasmc" summary "$work/half.db" > "$work/out.txt" 2> "$work/err.txt"; rc=$?; fi
  set -e
  [ "$rc" -eq 2 ] || { echo "$cmd of a store cut in half exited $rc, expected 2"; cat "$work/err.txt"; exit 1; }
  [ ! -s "$work/out.txt" ] || { echo "$cmd of a store cut in half printed on stdout:"; cat "$work/out.txt"; exit 1; }
  for want in "results store \"$work/half.db\" = damaged: SQLite finds the database file malformed" \
              "$work/half.db-wal" "--resume" "sqlite3 $work/half.db .recover"; do
    grep -qF -- "$want" "$work/err.txt" || { echo "$cmd: no '$want' in:"; cat "$work/err.txt"; exit 1; }
  done
done
echo "a store cut in half: damaged, and what to do"
"$sasmc" compare "$work/s.db" "$work/s.db" > "$work/cmp.txt"
# The status-rates table is printed only with rows (a status other than ok, or runs above the chatter
# threshold); without any, one line says so. Never a header without rows.
rows="$(awk '/^controller +status/ {on = 1; next} /^metrics of the runs/ {on = 0} on' "$work/cmp.txt" | wc -l)"
if grep -Eq "^controller +status" "$work/cmp.txt"; then
  [ "$rows" -ge 1 ] || { echo "compare printed an empty status-rates table"; cat "$work/cmp.txt"; exit 1; }
else
  grep -q "^status rates: every run ok in both stores, none above the chatter threshold" "$work/cmp.txt" || { cat "$work/cmp.txt"; exit 1; }
fi
# A sweep whose runs are all ok and none chatters: the one line, no table.
"$sasmc" sweep "$(dirname "$sweep")/gate_base.toml" --db "$work/g.db" --quiet > /dev/null
"$sasmc" compare "$work/g.db" "$work/g.db" > "$work/cmp2.txt"
grep -q "^status rates: every run ok in both stores, none above the chatter threshold" "$work/cmp2.txt" || { cat "$work/cmp2.txt"; exit 1; }
if grep -Eq "^controller +status" "$work/cmp2.txt"; then echo "compare printed an empty status-rates table"; cat "$work/cmp2.txt"; exit 1; fi
echo "compare: no status-rates table without rows"
