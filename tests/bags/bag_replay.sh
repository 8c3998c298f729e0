#!/usr/bin/env bash
# ctest bags.replay_equals_csv: every fixture bag (MCAP uncompressed, zstd, lz4; .db3
# schema 2, 3 as a bag folder with metadata.yaml, 4) replays in all four modes to the same numbers
# as the DFKI CSV it was generated from, cut to the bag's 3.5 s and with its times at the bag's
# nanosecond resolution: the modes' text reports agree line for line and their series files byte
# for byte. `sasmc convert` of each bag gives that CSV's values exactly.
# The split bags (two MCAP files; two .db3 files of schema 3, whose controller-state definition comes
# from the mapping's file) add q_d from the trajectory controller's state every 5th row: they replay
# as the CSV with q_d columns held the same way (the replay then tracks that q_d: --reference auto).
set -euo pipefail
sasmc="$1"; dir="$2"; data="$3"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
params="$data/design_C.0_model_3.0_parameters.yml"
python3 - "$data/design_C.0_sysid_trajectory_00.csv" "$work/ref.csv" <<'PY'
import sys
src, out = sys.argv[1], sys.argv[2]
with open(src) as f, open(out, "w") as g:
    g.write(f.readline())
    for line in f:
        cells = line.strip().split(",")
        t = float(cells[0])
        if t >= 3.5:  # generate.mjs: the rows with time < SECONDS
            continue
        cells[0] = repr(round(t * 1e9) / 1e9)  # header.stamp = T0 + round(time * 1e9) ns; seconds from the first
        g.write(",".join(cells) + "\n")
PY
# The same rows with q_d, q_d_dot: the controller state of every 5th row (pos_filt, vel_filt), held.
python3 - "$work/ref.csv" "$work/ref_qd.csv" <<'PY'
import sys
rows = [l.strip().split(",") for l in open(sys.argv[1])]
h = rows[0]
with open(sys.argv[2], "w") as g:
    g.write(",".join(h + ["q_d1", "q_d2", "q_d_dot1", "q_d_dot2"]) + "\n")
    for k, r in enumerate(rows[1:]):
        held = rows[1 + 5 * (k // 5)]
        g.write(",".join(r + [held[h.index(c)] for c in ("pos_filt1", "pos_filt2", "vel_filt1", "vel_filt2")]) + "\n")
PY
cat > "$work/ref_qd.toml" <<'TOML'
[columns]
q1 = "pos_meas1"
q2 = "pos_meas2"
q_dot1 = "vel_meas1"
q_dot2 = "vel_meas2"
tau1 = "tau_con1"
tau2 = "tau_con2"
tau_meas1 = "tau_meas1"
tau_meas2 = "tau_meas2"
q_d1 = "q_d1"
q_d2 = "q_d2"
q_d_dot1 = "q_d_dot1"
q_d_dot2 = "q_d_dot2"
ignored = ["pos_filt1", "pos_filt2", "vel_filt1", "vel_filt2", "tau_fric1", "tau_fric2"]
TOML
converted_equals() {  # REF_CSV CONVERTED_CSV [all]: every value of `sasmc convert` equals the CSV's, by
                      # name; with "all", the converted header is every name below (q_d included)
  python3 - "$1" "$2" "${3:-}" <<'PY'
import sys
ref = [l.strip().split(",") for l in open(sys.argv[1])]
got = [l.strip().split(",") for l in open(sys.argv[2])]
h = ref[0]
source = {"time": "time", "q1": "pos_meas1", "q2": "pos_meas2", "q_dot1": "vel_meas1", "q_dot2": "vel_meas2",
          "tau_meas1": "tau_meas1", "tau_meas2": "tau_meas2", "tau1": "tau_con1", "tau2": "tau_con2",
          "q_d1": "q_d1", "q_d2": "q_d2", "q_d_dot1": "q_d_dot1", "q_d_dot2": "q_d_dot2"}
assert all(name in source and source[name] in h for name in got[0]), (got[0], h)
if sys.argv[3] == "all":
    assert got[0] == list(source), got[0]
assert len(got) == len(ref), (len(got), len(ref))
for r, g in zip(ref[1:], got[1:]):
    for name, v in zip(got[0], g):
        assert float(v) == float(r[h.index(source[name])]), (name, v, r[h.index(source[name])])
PY
}
replay() {  # replay LOG MAP NAME
  "$sasmc" replay "$1" --model dfki --params "$params" --map "$2" --mode controller,indices,residual,resim \
    --out "$work/$3.controller.csv" --residual-out "$work/$3.residual.csv" > "$work/$3.txt"
  # The report without its first lines (the log's name and map, the bag's alignment).
  grep -v '^sasmc replay \|^  bag: ' "$work/$3.txt" > "$work/$3.body"
}
# The CSV that `sasmc convert` wrote replays, with the column map it wrote beside it, to the
# numbers of the bag's own replay: the report line for line, the series byte for byte.
replayed_equals() {  # CONVERTED_NAME BAG_NAME
  [ -f "$work/$1.map.toml" ] || { echo "$1.csv: convert wrote no column map beside it"; exit 1; }
  replay "$work/$1.csv" "$work/$1.map.toml" "$1"
  diff "$work/$2.body" "$work/$1.body" > "$work/diff.txt" || { echo "$1: the replay differs from the bag's"; cat "$work/diff.txt"; exit 1; }
  for s in controller residual; do
    cmp -s "$work/$2.$s.csv" "$work/$1.$s.csv" || { echo "$1: the $s series differs from the bag's"; exit 1; }
  done
}
replay "$work/ref.csv" dfki ref
n=0
for bag in dfki_00.mcap dfki_00_zstd.mcap dfki_00_lz4.mcap dfki_00_v2.db3 dfki_00_v3 dfki_00_v4.db3; do
  replay "$dir/$bag" "$dir/dfki.toml" "$bag"
  grep -q "^  bag: time from the JointState header stamps" "$work/$bag.txt"
  diff "$work/ref.body" "$work/$bag.body" > "$work/diff.txt" || { echo "$bag: the report differs from the CSV's"; cat "$work/diff.txt"; exit 1; }
  for s in controller residual; do
    cmp -s "$work/ref.$s.csv" "$work/$bag.$s.csv" || { echo "$bag: the $s series differs from the CSV's"; exit 1; }
  done
  "$sasmc" convert "$dir/$bag" --map "$dir/dfki.toml" --out "$work/$bag.converted.csv" > /dev/null
  converted_equals "$work/ref.csv" "$work/$bag.converted.csv"
  replayed_equals "$bag.converted" "$bag"
  n=$((n + 1))
done
replay "$work/ref_qd.csv" "$work/ref_qd.toml" ref_qd
grep -q "q_d from the log's q_d columns, q_d_dot logged" "$work/ref_qd.txt" || { cat "$work/ref_qd.txt"; exit 1; }
if diff -q "$work/ref.controller.csv" "$work/ref_qd.controller.csv" > /dev/null; then
  echo "the held q_d did not change the controller replay: the reference is not used"; exit 1
fi
for bag in "dfki_00_split dfki_ref.toml" "dfki_00_split_db3 dfki_ref_def.toml"; do
  set -- $bag
  replay "$dir/$1" "$dir/$2" "$1"
  grep -q "^  bag: .*q_d, q_d_dot = reference.positions.*, reference.velocities of the latest /joint_trajectory_controller/controller_state" "$work/$1.txt" \
    || { cat "$work/$1.txt"; exit 1; }
  diff "$work/ref_qd.body" "$work/$1.body" > "$work/diff.txt" || { echo "$1: the report differs from the CSV's"; cat "$work/diff.txt"; exit 1; }
  for s in controller residual; do
    cmp -s "$work/ref_qd.$s.csv" "$work/$1.$s.csv" || { echo "$1: the $s series differs from the CSV's"; exit 1; }
  done
  "$sasmc" convert "$dir/$1" --map "$dir/$2" --out "$work/$1.converted.csv" > /dev/null
  converted_equals "$work/ref_qd.csv" "$work/$1.converted.csv" all
  replayed_equals "$1.converted" "$1"
  n=$((n + 1))
done
# A conversion that fails (a joint the bag does not name) exits 2 and leaves no file, half-written or not.
printf '[bag]\njoints = ["shoulder", "knee"]\n' > "$work/knee.toml"
set +e
"$sasmc" convert "$dir/dfki_00.mcap" --map "$work/knee.toml" --out "$work/knee.csv" 2> "$work/knee.err"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "convert with a missing joint exited $rc, expected 2"; exit 1; }
grep -q 'topic /joint_states, message 1 (stamp 1663156800000000000 ns): name = \[elbow, shoulder, wrist\]: expected names that include joint "knee"' "$work/knee.err" \
  || { cat "$work/knee.err"; exit 1; }
[ ! -e "$work/knee.csv" ] && [ ! -e "$work/knee.csv.partial" ] || { echo "convert left a file behind"; exit 1; }
set +e
"$sasmc" convert "$dir/dfki_00.mcap" --map "$dir/dfki.toml" --out "$work/ref.csv" 2> /dev/null; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "convert over an existing file exited $rc, expected 2"; exit 1; }
# An existing output is refused with a located message; --force replaces the CSV and its map.
cp "$work/dfki_00.mcap.converted.csv" "$work/again.csv"
set +e
"$sasmc" convert "$dir/dfki_00.mcap" --map "$dir/dfki.toml" --out "$work/again.csv" > /dev/null 2> "$work/again.err"; rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "convert over an existing file exited $rc, expected 2"; exit 1; }
grep -q "^sasmc: error: --out = \"$work/again.csv\" (exists): expected a path where no file exists yet (or --force to replace it)" "$work/again.err" \
  || { cat "$work/again.err"; exit 1; }
printf 'stale\n' > "$work/again.csv"
"$sasmc" convert "$dir/dfki_00.mcap" --map "$dir/dfki.toml" --out "$work/again.csv" --force > /dev/null
cmp -s "$work/dfki_00.mcap.converted.csv" "$work/again.csv" || { echo "convert --force: the CSV differs"; exit 1; }
cmp -s <(grep -v '^#' "$work/dfki_00.mcap.converted.map.toml") <(grep -v '^#' "$work/again.map.toml") \
  || { echo "convert --force: the column map differs"; exit 1; }
# A bag from elsewhere that is broken is an input error (exit 2, "sasmc: error: FILE: ..."), never an
# internal one (exit 3): an MCAP summary whose first Schema record's name runs past the record (it
# was an McapError outside InputError), and a controller state typed by string[999999999] (it was a
# std::bad_alloc).
python3 - "$dir/dfki_00.mcap" "$work/bad_summary.mcap" <<'PY'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
p = 8
while b[p] != 0x0F:  # the DataEnd record; the summary's first record (a Schema) follows it
    p += 9 + struct.unpack_from("<Q", b, p + 1)[0]
schema = p + 9 + 4
assert b[schema] == 0x03
struct.pack_into("<I", b, schema + 9 + 2, 0xFFFFFF00)  # schema.name's length
open(sys.argv[2], "wb").write(b)
PY
printf 'string[999999999] joint_names\npkg/P reference\n===\nMSG: pkg/P\nfloat64[] positions\n' > "$work/Huge.msg"
printf '[bag]\njoints = ["shoulder", "elbow"]\n[reference]\ntopic = "/joint_trajectory_controller/controller_state"\ndefinition = "Huge.msg"\n' > "$work/huge.toml"
expect_input_error() {  # NAME EXPECTED_TEXT COMMAND...: exit 2 and the located message on stderr
  local name="$1" text="$2"; shift 2
  set +e
  "$@" > /dev/null 2> "$work/$name.err"; local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "$name: exited $rc, expected 2 (an input error)"; cat "$work/$name.err"; exit 1; }
  grep -qF "$text" "$work/$name.err" || { echo "$name: expected \"$text\" in:"; cat "$work/$name.err"; exit 1; }
}
expect_input_error bad_summary "sasmc: error: $work/bad_summary.mcap: offset " \
  "$sasmc" convert "$work/bad_summary.mcap" --map "$dir/dfki.toml" --out "$work/bad_summary.csv"
expect_input_error huge_reference "joint_names: fixed array of 999999999 elements" \
  "$sasmc" convert "$dir/dfki_00_split_db3" --map "$work/huge.toml" --out "$work/huge.csv"
rows=$(grep -m1 -o "\[controller\] rows [0-9]*" "$work/ref.txt")
echo "bags: $n bags replay to the CSV's numbers in all four modes ($rows), and convert to its values; the two split bags with q_d from the controller state"
