#!/usr/bin/env bash
# The README's sweep-file example is examples/first-sweep.toml, word for word, and it runs: its 32
# samples x 2 controllers are stored, summary and estimate read it, and a changed key is refused as
# the README's table says.
set -uo pipefail
sasmc="$1"; root="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
example="$root/examples/first-sweep.toml"

# The ```toml block that follows the line naming readme.sweep_example.
awk '/readme.sweep_example/ {armed = 1; next}
     armed && /^```toml$/ {inside = 1; next}
     inside && /^```$/ {exit}
     inside {print}' "$root/README.md" > "$work/block.toml"
[ -s "$work/block.toml" ] || fail "README.md has no toml block after the readme.sweep_example line"
diff -u "$example" "$work/block.toml" || fail "README.md's sweep example is not examples/first-sweep.toml"

"$sasmc" sweep "$example" --db "$work/first.db" --quiet > "$work/sweep.txt" 2>&1 || { cat "$work/sweep.txt"; fail "the example does not run"; }
grep -Eq ": 32 samples run, 0 already in the store; results ok 64," "$work/sweep.txt" \
  || { cat "$work/sweep.txt"; fail "expected 32 samples and 64 ok runs"; }
"$sasmc" summary "$work/first.db" > "$work/summary.txt" 2>&1 || { cat "$work/summary.txt"; fail "summary of the example's store"; }
grep -Eq "^SASMC II +eM\[2\] \[rad\] +32 " "$work/summary.txt" || { cat "$work/summary.txt"; fail "summary lacks SASMC II's eM[2]"; }
grep -q "theorem3_23" "$work/summary.txt" || fail "summary lacks the example's check"
# Its [[failure]] tables are usable by estimate (subset simulation with a tiny budget: 0 or 1, a p or a stated reason).
"$sasmc" estimate "$example" --db "$work/estimate.db" --method subset --level-size 20 --replicates 2 --max-levels 2 --quiet > "$work/estimate.txt" 2>&1
rc=$?
[ "$rc" -le 1 ] || { cat "$work/estimate.txt"; fail "estimate on the example exited $rc"; }
# A key the table does not list is a located error (exit 2).
sed 's/^design = "lhs"/desing = "lhs"/' "$example" > "$work/typo.toml"
sed -i "s#^base = \"../scenarios/paper-sim.toml\"#base = \"$root/scenarios/paper-sim.toml\"#" "$work/typo.toml"
"$sasmc" sweep "$work/typo.toml" --db "$work/typo.db" > "$work/typo.txt" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { cat "$work/typo.txt"; fail "a misspelt key exited $rc, expected 2"; }
grep -Eq "typo.toml:[0-9]+: .*desing" "$work/typo.txt" || { cat "$work/typo.txt"; fail "the misspelt key is not located"; }
# `sasmc help sweep-file` prints the parser's own schema: every key the example uses is listed there,
# in its table, and a name outside the schema is not.
"$sasmc" help sweep-file > "$work/help.txt" 2>&1 || { cat "$work/help.txt"; fail "help sweep-file exited non-zero"; }
table=""
while IFS= read -r line; do
  case "$line" in
    "[[parameter]]"*) table="[[parameter]]" ;;
    "[[failure]]"*) table="[[failure]]" ;;
    "[sweep]"*) table="[sweep]" ;;
    "[limits]"*) table="[limits]"; continue ;;
  esac
  [ "$table" = "[limits]" ] && continue   # index = limit: any index name
  key="$(printf '%s\n' "$line" | sed -n 's/^\([a-z_]*\) *=.*/\1/p')"
  [ -n "$key" ] || continue
  awk -v t="$table" -v k="  $key (" 'index($0, t) == 1 {on = 1; next} /^\[/ || /^The file/ {on = 0} on && index($0, k) == 1 {found = 1} END {exit !found}' \
    "$work/help.txt" || { cat "$work/help.txt"; fail "help sweep-file does not list $table $key"; }
done < "$example"
grep -q "^  desing (" "$work/help.txt" && fail "help sweep-file lists a key the parser refuses"
grep -q "^\[\[failure\]\]" "$work/help.txt" || fail "help sweep-file has no [[failure]] table"
echo "readme sweep example: ok"
