#!/usr/bin/env bash
# ctest install.consumer: installs the build into a temporary prefix, builds
# tests/consumer against it alone, and compares the consumer's SASMC II indices of 6-4 with the
# installed `sasmc reproduce paper-sim --json`, bit for bit. Then a version the package does not
# satisfy must fail to configure.
set -euo pipefail
build="$1"; src="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/sasmc lib/cmake/sasmc/sasmcConfig.cmake lib/cmake/sasmc/sasmcConfigVersion.cmake \
         lib/cmake/sasmc/sasmcTargets.cmake include/sasmc/core/closed_loop.hpp include/sasmc/scenarios/scenario.hpp \
         include/sasmc/proofs_checks/checks.hpp include/sasmc/hw_replay/log_csv.hpp; do
  [ -e "$work/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
"$work/prefix/bin/sasmc" --version | grep -q "math path" || { echo "sasmc --version does not state the math path"; exit 1; }
cmake -S "$src/tests/consumer" -B "$work/b" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
grep -q "math path: lanes: SLEEF" "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/b" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/b/consumer" "$src/scenarios/paper-sim.toml" > "$work/consumer.txt"
set +e  # exit 1: a claim of the paper that does not reproduce (README); the indices are written all the same
"$work/prefix/bin/sasmc" reproduce paper-sim --json "$work/r.json" > /dev/null; rc=$?
set -e
[ "$rc" -le 1 ] || { echo "sasmc reproduce paper-sim exited $rc"; exit 1; }
python3 - "$work/consumer.txt" "$work/r.json" <<'PY'
import json, re, sys
ref = json.load(open(sys.argv[2]))["SASMC II"]
n = 0
for line in open(sys.argv[1]):
    if line.startswith("#") or line.startswith("status"):
        continue
    name, value = line.split()
    m = re.match(r"(\w+)\[(\d)\]$", name)
    want = ref[m.group(1)][int(m.group(2)) - 1] if m else ref[name]
    if float(value) != want:
        sys.exit(f"consumer {name} = {value}, sasmc reproduce: {want!r}")
    n += 1
assert n == 13, n
print(f"consumer: {n} indices of SASMC II equal sasmc reproduce's bit for bit")
PY
grep -q "^status ok" "$work/consumer.txt"
if cmake -S "$src/tests/consumer" -B "$work/b2" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DSASMC_REQUIRED_VERSION=0.2 \
     > "$work/configure2.log" 2>&1; then
  echo "find_package(sasmc 0.2) succeeded against 0.1"; exit 1
fi
grep -q "compatible" "$work/configure2.log" || { cat "$work/configure2.log"; exit 1; }
echo "install + consumer: ok"
