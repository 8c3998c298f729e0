// Generates the ROS 2 bag fixtures of tests/bags from the DFKI recording in ../shared/data,
// with implementations sasmc did not write: @mcap/core (MCAP writer), @foxglove/rosmsg (message
// definitions) and @foxglove/rosmsg2-serialization (CDR), lz4js and @foxglove/wasm-zstd (chunk
// compression). The .db3 bags are written by make_db3.py (Python's sqlite3) from the same CDR bytes.
//
//   cd tests/bags && npm install && node generate.mjs && python3 make_db3.py
//
// What the bags hold: the first SECONDS of design_C.0_sysid_trajectory_00.csv.
//   /joint_states (sensor_msgs/msg/JointState): names ["elbow", "shoulder", "wrist"] (not the model's
//     order, and one joint the model has not), position/velocity/effort = (q2, q1, 0), (q̇2, q̇1, 0),
//     (tau_meas2, tau_meas1, 0); header.stamp = T0 + round(time * 1e9) ns; received 150 µs later.
//   /effort_controller/commands (std_msgs/msg/Float64MultiArray): data = [tau_con1, tau_con2],
//     received 50 µs after the row's stamp (so the latest command at each state is that row's).
// The split bags (dfki_00_split/: two zstd MCAP files; dfki_00_split_db3/: two .db3 files of schema
// 3, by make_db3.py) hold the same rows and, every 5th row (100 Hz, as a trajectory controller
// publishes its state), a third topic:
//   /joint_trajectory_controller/controller_state (control_msgs/msg/JointTrajectoryControllerState,
//     the layout of control_msgs from Iron on, JointTrajectoryControllerState.msg here):
//     joint_names ["elbow", "shoulder"], reference.positions = (pos_filt2, pos_filt1),
//     reference.velocities = (vel_filt2, vel_filt1), feedback = the measured, error = their
//     difference; received 100 µs after the row's stamp. The recordings have no desired trajectory:
//     the filtered positions stand in for one.
// cdr/cases.json: messages of other layouts (the pre-Iron controller state; every primitive, fixed
// and bounded arrays, constants, nested message arrays) with the values written, for the
// definition-driven decoder (tests/test_bags.cpp).
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { McapWriter } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";
import lz4 from "lz4js";
import * as zstd from "@foxglove/wasm-zstd";

const SECONDS = 3.5;  // the indices mode needs its final window of 3 s
const T0 = 1663156800n * 1000000000n;  // 2022-09-14T12:00:00Z, the recording's day
const csv = new URL("../../../shared/data/dfki_double_pendulum_sysid/design_C.0_sysid_trajectory_00.csv", import.meta.url);

const jointStateDef = `std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
`;
const float64MultiArrayDef = `MultiArrayLayout layout
float64[] data
================================================================================
MSG: std_msgs/MultiArrayLayout
MultiArrayDimension[] dim
uint32 data_offset
================================================================================
MSG: std_msgs/MultiArrayDimension
string label
uint32 size
uint32 stride
`;

const pointDef = `float64[] positions
float64[] velocities
float64[] accelerations
float64[] effort
builtin_interfaces/Duration time_from_start`;
// The dependencies both controller-state layouts share: Header, Time, JointTrajectoryPoint, Duration.
const pointDeps = `================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: trajectory_msgs/JointTrajectoryPoint
${pointDef}
================================================================================
MSG: builtin_interfaces/Duration
int32 sec
uint32 nanosec
`;
const controllerStateDef = `# This message presents current controller state of JTC

# Header timestamp should be update time of controller state
std_msgs/Header header

string[] joint_names
# The set point, that is, desired state.
trajectory_msgs/JointTrajectoryPoint reference
# Current value of the process (ie: latest sensor readings on the controlled value).
trajectory_msgs/JointTrajectoryPoint feedback
# The error of the controlled value, essentially reference - feedback (for a regular PID implementation).
trajectory_msgs/JointTrajectoryPoint error
# Current output of the controller.
trajectory_msgs/JointTrajectoryPoint output

string[] multi_dof_joint_names
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_reference
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_feedback
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_error
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_output
${pointDeps}================================================================================
MSG: trajectory_msgs/MultiDOFJointTrajectoryPoint
geometry_msgs/Transform[] transforms
geometry_msgs/Twist[] velocities
geometry_msgs/Twist[] accelerations
builtin_interfaces/Duration time_from_start
================================================================================
MSG: geometry_msgs/Transform
Vector3 translation
Quaternion rotation
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
================================================================================
MSG: geometry_msgs/Twist
Vector3  linear
Vector3  angular
`;
writeFileSync(new URL("JointTrajectoryControllerState.msg", import.meta.url), controllerStateDef);

const lines = readFileSync(csv, "utf8").trim().split("\n");
const header = lines[0].split(",");
const col = (name) => header.indexOf(name);
const rows = lines.slice(1).map((l) => l.split(",").map(Number)).filter((r) => r[0] < SECONDS);

const jsWriter = new MessageWriter(parse(jointStateDef, { ros2: true }));
const cmdWriter = new MessageWriter(parse(float64MultiArrayDef, { ros2: true }));
const stateWriter = new MessageWriter(parse(controllerStateDef, { ros2: true }));
const messages = [];  // {topic, logTime (bigint ns), data (Uint8Array)}
const withReference = [];  // the same and the controller state every 5th row
const emptyPoint = { positions: new Float64Array(), velocities: new Float64Array(), accelerations: new Float64Array(),
                     effort: new Float64Array(), time_from_start: { sec: 0, nanosec: 0 } };
const emptyMulti = { transforms: [], velocities: [], accelerations: [], time_from_start: { sec: 0, nanosec: 0 } };
let rowIndex = 0;
for (const r of rows) {
  const stamp = T0 + BigInt(Math.round(r[col("time")] * 1e9));
  const sec = Number(stamp / 1000000000n), nanosec = Number(stamp % 1000000000n);
  const js = {
    header: { stamp: { sec, nanosec }, frame_id: "" },
    name: ["elbow", "shoulder", "wrist"],
    position: new Float64Array([r[col("pos_meas2")], r[col("pos_meas1")], 0]),
    velocity: new Float64Array([r[col("vel_meas2")], r[col("vel_meas1")], 0]),
    effort: new Float64Array([r[col("tau_meas2")], r[col("tau_meas1")], 0]),
  };
  const cmd = { layout: { dim: [{ label: "joints", size: 2, stride: 2 }], data_offset: 0 },
                data: new Float64Array([r[col("tau_con1")], r[col("tau_con2")]]) };
  const c = { topic: "/effort_controller/commands", logTime: stamp + 50000n, data: cmdWriter.writeMessage(cmd) };
  const j = { topic: "/joint_states", logTime: stamp + 150000n, data: jsWriter.writeMessage(js) };
  messages.push(c, j);
  withReference.push(c);
  if (rowIndex++ % 5 === 0) {
    const ref = [r[col("pos_filt2")], r[col("pos_filt1")]], fb = [r[col("pos_meas2")], r[col("pos_meas1")]];
    const st = {
      header: { stamp: { sec, nanosec }, frame_id: "" },
      joint_names: ["elbow", "shoulder"],
      reference: { ...emptyPoint, positions: new Float64Array(ref),
                   velocities: new Float64Array([r[col("vel_filt2")], r[col("vel_filt1")]]) },
      feedback: { ...emptyPoint, positions: new Float64Array(fb),
                  velocities: new Float64Array([r[col("vel_meas2")], r[col("vel_meas1")]]) },
      error: { ...emptyPoint, positions: new Float64Array([ref[0] - fb[0], ref[1] - fb[1]]) },
      output: { ...emptyPoint, effort: new Float64Array([r[col("tau_con2")], r[col("tau_con1")]]) },
      multi_dof_joint_names: ["base"],
      multi_dof_reference: { ...emptyMulti, transforms: [{ translation: { x: 1, y: 2, z: 3 }, rotation: { x: 0, y: 0, z: 0, w: 1 } }] },
      multi_dof_feedback: emptyMulti, multi_dof_error: emptyMulti, multi_dof_output: emptyMulti,
    };
    withReference.push({ topic: "/joint_trajectory_controller/controller_state", logTime: stamp + 100000n,
                         data: stateWriter.writeMessage(st) });
  }
  withReference.push(j);
}

class Sink {
  constructor() { this.parts = []; this.size = 0n; }
  position() { return this.size; }
  async write(buf) { this.parts.push(Buffer.from(buf)); this.size += BigInt(buf.byteLength); }
  bytes() { return Buffer.concat(this.parts); }
}

const TOPICS = [["/joint_states", "sensor_msgs/msg/JointState", jointStateDef],
                ["/effort_controller/commands", "std_msgs/msg/Float64MultiArray", float64MultiArrayDef]];
const STATE_TOPIC = ["/joint_trajectory_controller/controller_state", "control_msgs/msg/JointTrajectoryControllerState",
                     controllerStateDef];

async function writeMcap(file, compressChunk, only = messages, topics = TOPICS) {
  const sink = new Sink();
  const w = new McapWriter({ writable: sink, useChunks: true, chunkSize: 64 * 1024, compressChunk });
  await w.start({ profile: "ros2", library: "@mcap/core (sasmc tests/bags/generate.mjs)" });
  const ids = {};
  for (const [topic, type, def] of topics) {
    const schemaId = await w.registerSchema({ name: type, encoding: "ros2msg", data: new TextEncoder().encode(def) });
    ids[topic] = await w.registerChannel({ topic, schemaId, messageEncoding: "cdr", metadata: new Map() });
  }
  let seq = 0;
  for (const m of only)
    await w.addMessage({ channelId: ids[m.topic], sequence: seq++, logTime: m.logTime, publishTime: m.logTime, data: m.data });
  await w.end();
  writeFileSync(new URL(file, import.meta.url), sink.bytes());
  console.log(`${file}: ${only.length} messages, ${sink.size} bytes`);
}

await zstd.isLoaded;
mkdirSync(new URL("dfki_00_split", import.meta.url), { recursive: true });
mkdirSync(new URL("cdr", import.meta.url), { recursive: true });
await writeMcap("dfki_00.mcap", undefined);
await writeMcap("dfki_00_zstd.mcap", (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) }));
await writeMcap("dfki_00_lz4.mcap", (d) => ({ compression: "lz4", compressedData: lz4.compress(d) }));

// The split MCAP bag: a folder with metadata.yaml and two files, cut at the middle row's messages.
{
  const cut = withReference.findIndex((m) => m.topic === "/joint_states" && m.logTime > T0 + 1750000000n);
  const first = withReference.slice(0, cut), second = withReference.slice(cut);
  const zstdChunk = (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) });
  await writeMcap("dfki_00_split/dfki_00_split_0.mcap", zstdChunk, first, [...TOPICS, STATE_TOPIC]);
  await writeMcap("dfki_00_split/dfki_00_split_1.mcap", zstdChunk, second, [...TOPICS, STATE_TOPIC]);
  const t = withReference.map((m) => m.logTime);
  writeFileSync(new URL("dfki_00_split/metadata.yaml", import.meta.url),
    "rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n" +
    `  duration:\n    nanoseconds: ${t[t.length - 1] - t[0]}\n  starting_time:\n    nanoseconds_since_epoch: ${t[0]}\n` +
    `  message_count: ${withReference.length}\n  relative_file_paths:\n    - dfki_00_split_0.mcap\n    - dfki_00_split_1.mcap\n`);
}

// Messages of other layouts for the definition-driven decoder, with the values written.
{
  const oldStateDef = `Header header
string[] joint_names
trajectory_msgs/JointTrajectoryPoint desired
trajectory_msgs/JointTrajectoryPoint actual
trajectory_msgs/JointTrajectoryPoint error  # Redundant, but useful
${pointDeps}`;
  const p = (pos, vel) => ({ positions: new Float64Array(pos), velocities: new Float64Array(vel), accelerations: new Float64Array(),
                             effort: new Float64Array(), time_from_start: { sec: 1, nanosec: 500 } });
  const oldState = { header: { stamp: { sec: 12, nanosec: 345 }, frame_id: "base_link" }, joint_names: ["a", "b", "c"],
                     desired: p([0.1, -0.2, 0.3], [1.5, 2.5, -3.5]), actual: p([0.11, -0.21, 0.31], []), error: p([-0.01, 0.01, -0.01], []) };
  const everyDef = `# Every primitive, fixed and bounded arrays, constants and defaults, nested message arrays.
int32 MODE_A=1
string GREETING = "a # that is not a comment"
bool flag
byte b
char c
int8 i8
uint8 u8 7
int16 i16
uint16 u16
int32 i32
uint32 u32
int64 i64
uint64 u64
float32 f32
float64 f64
string<=10 short_name
float64[3] fixed
float64[<=4] bounded
pkg/Item[] items
Item[2] pair
string[2] labels
float64[] tail
================================================================================
MSG: pkg/Item
uint8 kind
float32[] weights
string note
`;
  const every = { flag: true, b: 255, c: 65, i8: -8, u8: 8, i16: -16, u16: 16, i32: -32, u32: 32, i64: -64n, u64: 64n,
                  f32: 0.5, f64: -1.25, short_name: "joint", fixed: new Float64Array([1, 2, 3]), bounded: new Float64Array([4, 5]),
                  items: [{ kind: 1, weights: new Float32Array([0.25, 0.75]), note: "x" }, { kind: 2, weights: new Float32Array(), note: "" }],
                  pair: [{ kind: 3, weights: new Float32Array([1]), note: "left" }, { kind: 4, weights: new Float32Array(), note: "right" }],
                  labels: ["first", "second"], tail: new Float64Array([6.5, -7.5, 8.5]) };
  const enc = (def, msg) => Buffer.from(new MessageWriter(parse(def, { ros2: true })).writeMessage(msg)).toString("base64");
  writeFileSync(new URL("cdr/cases.json", import.meta.url), JSON.stringify([
    { type: "control_msgs/msg/JointTrajectoryControllerState", definition: oldStateDef, cdr: enc(oldStateDef, oldState),
      doubles: { "desired.positions": [0.1, -0.2, 0.3], "desired.velocities": [1.5, 2.5, -3.5], "actual.velocities": [],
                 "error.positions": [-0.01, 0.01, -0.01] },
      strings: { joint_names: ["a", "b", "c"] } },
    { type: "pkg/msg/Every", definition: everyDef, cdr: enc(everyDef, every),
      doubles: { fixed: [1, 2, 3], bounded: [4, 5], tail: [6.5, -7.5, 8.5] }, strings: { labels: ["first", "second"] } },
  ], null, 1) + "\n");
  console.log("cdr/cases.json: 2 messages");
  writeFileSync(new URL("../fuzz/cdr_corpus/every.cdr", import.meta.url), new MessageWriter(parse(everyDef, { ros2: true })).writeMessage(every));
}

// Seeds of the fuzz targets (tests/fuzz/fuzz_mcap.cpp, fuzz_cdr.cpp): six messages per MCAP, and
// one message of each type.
const few = messages.slice(0, 6);
await writeMcap("../fuzz/mcap_corpus/seed_none.mcap", undefined, few);
await writeMcap("../fuzz/mcap_corpus/seed_zstd.mcap", (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) }), few);
await writeMcap("../fuzz/mcap_corpus/seed_lz4.mcap", (d) => ({ compression: "lz4", compressedData: lz4.compress(d) }), few);
writeFileSync(new URL("../fuzz/cdr_corpus/joint_state.cdr", import.meta.url), messages[1].data);
writeFileSync(new URL("../fuzz/cdr_corpus/float64_multi_array.cdr", import.meta.url), messages[0].data);

// The CDR bytes for the .db3 bags (make_db3.py), not committed.
writeFileSync(new URL("messages.json", import.meta.url), JSON.stringify({
  topics: TOPICS,
  messages: messages.map((m) => [m.topic, m.logTime.toString(), Buffer.from(m.data).toString("base64")]),
  split: {
    topics: [...TOPICS, STATE_TOPIC],
    messages: withReference.map((m) => [m.topic, m.logTime.toString(), Buffer.from(m.data).toString("base64")]),
  },
}));
console.log(`messages.json: ${messages.length} messages for make_db3.py`);
