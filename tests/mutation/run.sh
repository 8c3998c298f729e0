#!/usr/bin/env bash
# The mutation table (README.md here): builds the mutation build (build-mut/,
# -DSASMC_MUTATION=ON, every seeded fault compiled in) and runs tests/mutation/table.py against it.
#   tests/mutation/run.sh            the whole table: TABLE.md and kills.json here (nightly)
#   tests/mutation/run.sh --subset   CI: a few mutants, one scenario, the checks only; fails if one survives
# Other options go to table.py (--jobs N, --only a,b). Prints the build's and the runs' seconds.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
build="${SASMC_MUTATION_BUILD:-$root/build-mut}"
targets=(sasmc sasmc_mutation_tests)
for a in "$@"; do [ "$a" = "--subset" ] && targets=(sasmc); done
t0=$(date +%s)
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSASMC_MUTATION=ON \
  -DSASMC_BUILD_BENCH=OFF -DSASMC_MPI=OFF -DSASMC_PYTHON=OFF >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]}"
t1=$(date +%s)
echo "mutation build: $(( t1 - t0 )) s"
# The mutation build's own guards: an unknown mutant is refused with the list (exit 2), the banner
# names the active one, and the build cannot be installed.
set +e
msg=$(SASMC_MUTANT=no_such_mutant "$build/analysis/sasmc" --version 2>&1); rc=$?
set -e
if [ "$rc" -ne 2 ] || ! grep -q 'SASMC_MUTANT = "no_such_mutant": expected none or one of robust_sign, ' <<<"$msg"; then
  echo "mutation build: an unknown SASMC_MUTANT was not refused with the list (exit $rc): $msg" >&2; exit 1
fi
msg=$(SASMC_MUTANT=z0_zero "$build/analysis/sasmc" --version 2>&1)
if ! grep -q "MUTATION BUILD.*active mutant z0_zero" <<<"$msg"; then
  echo "mutation build: no banner naming the active mutant" >&2; exit 1
fi
if cmake --install "$build" --prefix "$build/install-must-fail" >/dev/null 2>&1; then
  echo "mutation build: cmake --install succeeded; it must refuse" >&2; exit 1
fi
echo "mutation build guards: unknown name refused (exit 2), banner, install refused"
python3 "$root/tests/mutation/table.py" --build "$build" "$@"
echo "mutation runs: $(( $(date +%s) - t1 )) s"
