#!/usr/bin/env bash
# Asking for more outputs changes no number: `reproduce paper-sim` and `run scenarios/paper-sim.toml`
# write byte-identical --json and print the same text (but for the wall time and the report's
# path) with and without --report, --csv and --log, which record the series. Usage: SASMC SOURCE_DIR
set -euo pipefail
sasmc="$1"; src="$2"; d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
fail=0
# The printed text without the lines that name the outputs or the time.
text() { grep -v -e '^wall time ' -e '^report: ' "$1"; }
same() {  # FILE_A FILE_B WHAT
  if cmp -s "$1" "$2"; then return; fi
  echo "FAIL: $3 differ"
  diff <(tr ',' '\n' <"$1") <(tr ',' '\n' <"$2") | head -20 || true
  fail=1
}
# Runs sasmc with ARGS, its output to OUT; its exit code (1 when a claim of the paper fails, as
# SASMC I's e2^F of 6-4 does) must be that of the first run.
rc0=""
run() {  # OUT ARGS...
  local out="$1" rc=0; shift
  "$sasmc" "$@" >"$out" 2>&1 || rc=$?
  [ "$rc" -le 1 ] || { echo "FAIL: sasmc $* exited $rc"; cat "$out"; exit 1; }
  [ -n "$rc0" ] || rc0="$rc"
  [ "$rc" -eq "$rc0" ] || { echo "FAIL: sasmc $* exited $rc, the first run $rc0"; fail=1; }
}
same_text() {  # OUT_A OUT_B WHAT
  if diff -q <(text "$1") <(text "$2") >/dev/null; then return; fi
  echo "FAIL: $3 differ"
  diff <(text "$1") <(text "$2") | head -20 || true
  fail=1
}

run "$d/a.txt" reproduce paper-sim --json "$d/a.json"
run "$d/b.txt" reproduce paper-sim --json "$d/b.json" --report "$d/report"
run "$d/c.txt" reproduce paper-sim --json "$d/c.json" --csv "$d/csv"
[ -f "$d/report/index.html" ] || { echo "no report written"; exit 1; }
same "$d/a.json" "$d/b.json" "reproduce paper-sim --json without and with --report:"
same "$d/a.json" "$d/c.json" "reproduce paper-sim --json without and with --csv:"
same_text "$d/a.txt" "$d/b.txt" "reproduce paper-sim's printed text without and with --report:"
same_text "$d/a.txt" "$d/c.txt" "reproduce paper-sim's printed text without and with --csv:"

rc0=""
run "$d/r.txt" run "$src/scenarios/paper-sim.toml" --json "$d/r.json"
run "$d/s.txt" run "$src/scenarios/paper-sim.toml" --json "$d/s.json" --report "$d/report2" --csv "$d/csv2"
run "$d/t.txt" run "$src/scenarios/paper-sim.toml" --json "$d/t.json" --log "$d/log.csv"
same "$d/r.json" "$d/s.json" "run scenarios/paper-sim.toml --json without and with --report --csv:"
same "$d/r.json" "$d/t.json" "run scenarios/paper-sim.toml --json without and with --log:"
same_text "$d/r.txt" "$d/t.txt" "run scenarios/paper-sim.toml's printed text without and with --log:"
same_text "$d/r.txt" "$d/s.txt" "run scenarios/paper-sim.toml's printed text without and with --report --csv:"
# The scenario file is the set-up of `reproduce paper-sim`: the same runs, the same numbers.
same "$d/a.json" "$d/r.json" "reproduce paper-sim --json and run scenarios/paper-sim.toml --json:"

[ "$fail" -eq 0 ] || exit 1
echo "reproduce / run: the same numbers with and without --report and --csv: ok"
