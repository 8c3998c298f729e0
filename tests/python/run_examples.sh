#!/usr/bin/env bash
# ctest python.examples: both examples run headless and write their PNG.
set -euo pipefail
python="$1"; src="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
"$python" "$src/examples/sweep_payload.py" "$work/sweep_payload.png" 100 2>/dev/null
"$python" "$src/examples/dfki_residual.py" "$work/dfki_residual.png"
for f in sweep_payload.png dfki_residual.png; do
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "$f is not a PNG"; exit 1; }
  [ "$(stat -c %s "$f")" -gt 20000 ] || { echo "$f is too small to hold the figure"; exit 1; }
done
echo "examples: ok"
