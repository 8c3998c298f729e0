#!/usr/bin/env bash
# A command that fails leaves no output file behind (outputs are written whole or not at all,
# core/atomic_file.hpp): falsify --out, whose file used to be created empty before the search, and
# sample --out on a sample the store does not hold.
set -euo pipefail
sasmc="$1"; scenario="$2"; sweep="$3"; d="$(mktemp -d)"
trap 'rm -rf "$d"' EXIT
set +e
"$sasmc" falsify "$scenario" --check no_such_check --out "$d/worst.toml" > /dev/null 2> "$d/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "falsify with an unknown check exited $rc, expected 2"; cat "$d/err.txt"; exit 1; }
grep -q -- '--check = "no_such_check"' "$d/err.txt" || { echo "the error does not name the check"; cat "$d/err.txt"; exit 1; }
"$sasmc" sweep "$sweep" --db "$d/s.db" --quiet > /dev/null
set +e
"$sasmc" sample "$d/s.db" 999999 --out "$d/sample.toml" > /dev/null 2> "$d/err2.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "sample INDEX = 999999" "$d/err2.txt" || { echo "sample of a missing index: exit $rc"; cat "$d/err2.txt"; exit 1; }
left="$(find "$d" -name 'worst.toml*' -o -name 'sample.toml*')"
[ -z "$left" ] || { echo "a failed command left output behind: $left"; exit 1; }
echo "failed outputs: none left"
