// Generates the ROS 2 bag fixtures of tests/bags (issue 20) from the DFKI recording in ../shared/data,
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
import { readFileSync, writeFileSync } from "node:fs";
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

const lines = readFileSync(csv, "utf8").trim().split("\n");
const header = lines[0].split(",");
const col = (name) => header.indexOf(name);
const rows = lines.slice(1).map((l) => l.split(",").map(Number)).filter((r) => r[0] < SECONDS);

const jsWriter = new MessageWriter(parse(jointStateDef, { ros2: true }));
const cmdWriter = new MessageWriter(parse(float64MultiArrayDef, { ros2: true }));
const messages = [];  // {topic, logTime (bigint ns), data (Uint8Array)}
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
  messages.push({ topic: "/effort_controller/commands", logTime: stamp + 50000n, data: cmdWriter.writeMessage(cmd) });
  messages.push({ topic: "/joint_states", logTime: stamp + 150000n, data: jsWriter.writeMessage(js) });
}

class Sink {
  constructor() { this.parts = []; this.size = 0n; }
  position() { return this.size; }
  async write(buf) { this.parts.push(Buffer.from(buf)); this.size += BigInt(buf.byteLength); }
  bytes() { return Buffer.concat(this.parts); }
}

async function writeMcap(file, compressChunk, only = messages) {
  const sink = new Sink();
  const w = new McapWriter({ writable: sink, useChunks: true, chunkSize: 64 * 1024, compressChunk });
  await w.start({ profile: "ros2", library: "@mcap/core (sasmc tests/bags/generate.mjs)" });
  const ids = {};
  for (const [topic, type, def] of [["/joint_states", "sensor_msgs/msg/JointState", jointStateDef],
                                    ["/effort_controller/commands", "std_msgs/msg/Float64MultiArray", float64MultiArrayDef]]) {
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
await writeMcap("dfki_00.mcap", undefined);
await writeMcap("dfki_00_zstd.mcap", (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) }));
await writeMcap("dfki_00_lz4.mcap", (d) => ({ compression: "lz4", compressedData: lz4.compress(d) }));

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
  topics: [["/joint_states", "sensor_msgs/msg/JointState", jointStateDef],
           ["/effort_controller/commands", "std_msgs/msg/Float64MultiArray", float64MultiArrayDef]],
  messages: messages.map((m) => [m.topic, m.logTime.toString(), Buffer.from(m.data).toString("base64")]),
}));
console.log(`messages.json: ${messages.length} messages for make_db3.py`);
