// ROS 2 bags: the CDR decoder, the MCAP reader and the rosbag2 sqlite3 reader on the
// fixtures of tests/bags (written by @mcap/core, @foxglove/rosmsg2-serialization and Python's
// sqlite3, generate.mjs and make_db3.py) and on malformed copies of them: each a located error that
// names the file and the offset, or the topic, the message's index and its timestamp.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "source_dir.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/bag.hpp"
#include "sasmc/hw_replay/cdr.hpp"
#include "sasmc/hw_replay/log_csv.hpp"
#include "sasmc/hw_replay/mcap.hpp"
#include "sasmc/scenarios/dfki_params.hpp"

using namespace sasmc;
namespace fs = std::filesystem;

namespace {

const std::string bags = sasmc::test::source_dir() + "/tests/bags";

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void spit(const std::string& p, const std::string& b) { std::ofstream(p, std::ios::binary) << b; }

fs::path temp(const std::string& name) {
  return sasmc::test::scratch_dir("bags_" + name);
}

// A message of the fixture .db3 (id 1: a command; id 2: a JointState), read with SQLite.
std::string db3_message(long id) {
  sqlite3* db = nullptr;
  sqlite3_open_v2((bags + "/dfki_00_v4.db3").c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT data FROM messages WHERE id = ?", -1, &s, nullptr);
  sqlite3_bind_int64(s, 1, id);
  std::string out;
  if (sqlite3_step(s) == SQLITE_ROW)
    out.assign(static_cast<const char*>(sqlite3_column_blob(s, 0)), static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

void db3_exec(const std::string& path, const std::string& sql, const std::string& blob = {}) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  if (!blob.empty()) sqlite3_bind_blob(s, 1, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
  ASSERT_EQ(sqlite3_step(s), SQLITE_DONE) << sqlite3_errmsg(db);
  sqlite3_finalize(s);
  sqlite3_close(db);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// Every row of a bag through the mapping.
long read_all(const std::string& bag, const std::string& mapping) {
  ColumnMap m;
  m.bag = std::make_shared<const BagMapping>(load_bag_mapping(mapping));
  LogReader r(bag, m.bag->columns(), m);
  double t = 0;
  std::vector<double> v;
  long n = 0;
  while (r.next(t, v)) ++n;
  return n;
}

// The offset of the first top-level record with `opcode` (MCAP: magic, then opcode u8, length u64).
std::size_t first_record(const std::string& b, unsigned char opcode) {
  std::size_t p = 8;
  while (p + 9 <= b.size()) {
    std::uint64_t n = 0;
    std::memcpy(&n, b.data() + p + 1, 8);
    if (static_cast<unsigned char>(b[p]) == opcode) return p;
    p += 9 + n;
  }
  return std::string::npos;
}

}  // namespace

TEST(Cdr, DecodesTheFixturesJointStateAndCommand) {
  cdr::JointState js;
  cdr::decode(db3_message(2), js);
  EXPECT_EQ(js.stamp.sec, 1663156800);
  EXPECT_EQ(js.stamp.nanosec, 0u);
  EXPECT_EQ(js.frame_id, "");
  EXPECT_EQ(js.name, (std::vector<std::string>{"elbow", "shoulder", "wrist"}));
  ASSERT_EQ(js.position.size(), 3u);
  // The first row of design_C.0_sysid_trajectory_00.csv: pos_meas2, pos_meas1, 0.
  EXPECT_EQ(js.position[0], 5.722133211261137831e-04);
  EXPECT_EQ(js.position[1], 1.907377737087045944e-04);
  EXPECT_EQ(js.effort[1], 8.791208791208759976e-03);
  std::vector<double> cmd;
  cdr::decode_float64_multi_array(db3_message(1), cmd);
  ASSERT_EQ(cmd.size(), 2u);
  EXPECT_EQ(cmd[0], -7.354565258720901881e-03);  // tau_con1
  EXPECT_EQ(cmd[1], 7.927749011923179712e-01);   // tau_con2
}

TEST(Cdr, MalformedMessagesAreRefusedNamingTheOffset) {
  const std::string good = db3_message(2);
  cdr::JointState js;
  auto err = [&](std::string b) { return error_of([&] { cdr::decode(b, js); }); };
  std::string be = good;
  be[1] = 0x00;  // encapsulation 00 00: big-endian CDR
  EXPECT_NE(err(be).find("big-endian CDR (encapsulation 00 00): not supported"), std::string::npos) << err(be);
  std::string no_nul = good;
  ASSERT_EQ(no_nul[16], '\0');  // header.frame_id = "": length 1 at offset 12, its NUL at 16
  no_nul[16] = 'x';
  EXPECT_NE(err(no_nul).find("CDR offset 16: header.frame_id: string without its NUL terminator"), std::string::npos) << err(no_nul);
  EXPECT_NE(err(good.substr(0, 60)).find("CDR offset 56: name[]: needs 6 bytes, the message has 4 left (truncated)"), std::string::npos)
      << err(good.substr(0, 60));
  EXPECT_NE(err(good.substr(0, 26)).find("CDR offset 20: name: sequence of 3 elements in the 2 bytes left"), std::string::npos)
      << err(good.substr(0, 26));
  EXPECT_NE(err(good.substr(0, 3)).find("shorter than the 4-byte encapsulation header"), std::string::npos);
  std::string huge = good;
  const std::uint32_t n = 0x7fffffff;
  std::memcpy(huge.data() + 20, &n, 4);  // the name count, after frame_id (offset 17, aligned to 20)
  EXPECT_NE(err(huge).find("name: sequence of 2147483647 elements"), std::string::npos) << err(huge);
  std::string ns = good;
  const std::uint32_t bad_ns = 1000000000u;
  std::memcpy(ns.data() + 8, &bad_ns, 4);
  EXPECT_NE(err(ns).find("header.stamp.nanosec = 1000000000"), std::string::npos) << err(ns);
}

TEST(Mcap, ReadsTheFixturesInEveryCompression) {
  for (const char* f : {"dfki_00.mcap", "dfki_00_zstd.mcap", "dfki_00_lz4.mcap"}) {
    mcap::Reader r(bags + "/" + f);
    EXPECT_TRUE(r.has_summary()) << f;  // @mcap/core writes one: the channels are known first
    mcap::Message m;
    long n = 0, states = 0;
    std::uint64_t last = 0;
    while (r.next(m)) {
      EXPECT_GE(m.log_time, last);
      last = m.log_time;
      states += r.channels().at(m.channel).topic == "/joint_states";
      ++n;
    }
    EXPECT_EQ(n, 3486) << f;
    EXPECT_EQ(states, 1743) << f;
  }
}

TEST(Mcap, MalformedFilesAreLocatedErrors) {
  const fs::path d = temp("mcap");
  const std::string good = slurp(bags + "/dfki_00.mcap"), zstd = slurp(bags + "/dfki_00_zstd.mcap");
  auto err = [&](const std::string& name, const std::string& bytes) {
    const std::string p = (d / name).string();
    spit(p, bytes);
    return error_of([&] {
      mcap::Reader r(p);
      mcap::Message m;
      while (r.next(m)) {
      }
    });
  };
  std::string magic = good;
  magic[1] = 'X';
  EXPECT_NE(err("magic.mcap", magic).find("magic.mcap: offset 0: bad magic"), std::string::npos);
  const std::size_t chunk = first_record(good, 0x06);
  ASSERT_NE(chunk, std::string::npos);
  const std::string cut = good.substr(0, chunk + 100);
  EXPECT_NE(err("cut.mcap", cut).find("cut.mcap: offset " + std::to_string(chunk) + ": truncated inside a record"), std::string::npos)
      << err("cut.mcap", cut);
  // Chunk content: start, end, uncompressed size (u64 each), CRC (u32), compression (u32 length 0),
  // records length (u64), records.
  const std::size_t records = chunk + 9 + 8 + 8 + 8 + 4 + 4 + 8;
  std::string crc = good;
  crc[records + 40] ^= 0x01;
  EXPECT_NE(err("crc.mcap", crc).find("crc.mcap: offset " + std::to_string(chunk) + ": chunk CRC-32"), std::string::npos)
      << err("crc.mcap", crc);
  std::string inner = good;
  std::memset(inner.data() + chunk + 9 + 24, 0, 4);  // no CRC, so the inner record is what fails
  const std::uint64_t big = 1u << 30;
  std::memcpy(inner.data() + records + 1, &big, 8);
  EXPECT_NE(err("inner.mcap", inner).find("(chunk), record at 0: truncated inside the chunk"), std::string::npos)
      << err("inner.mcap", inner);
  const std::size_t zchunk = first_record(zstd, 0x06);
  std::string comp = zstd;
  const std::size_t name = zchunk + 9 + 8 + 8 + 8 + 4 + 4;
  ASSERT_EQ(comp.substr(name, 4), "zstd");
  comp[name + 3] = 'x';
  EXPECT_NE(err("comp.mcap", comp).find("chunk compression \"zstx\": expected \"\", \"lz4\" or \"zstd\""), std::string::npos)
      << err("comp.mcap", comp);
}

TEST(Db3, EverySchemaVersionReadsTheSameRows) {
  const std::string map = bags + "/dfki.toml";
  for (const char* b : {"dfki_00_v2.db3", "dfki_00_v3", "dfki_00_v4.db3", "dfki_00.mcap"}) EXPECT_EQ(read_all(bags + "/" + b, map), 1743) << b;
}

TEST(Bags, BadBagsAndMappingsAreLocatedErrors) {
  const fs::path d = temp("db3");
  const std::string map = bags + "/dfki.toml";
  auto copy = [&](const std::string& name) {
    const fs::path p = d / name;
    fs::copy_file(bags + "/dfki_00_v4.db3", p, fs::copy_options::overwrite_existing);
    return p.string();
  };
  auto mapping = [&](const std::string& name, const std::string& text) {
    const std::string p = (d / name).string();
    spit(p, text);
    return p;
  };
  // A schema version this reader does not know.
  const std::string v7 = copy("v7.db3");
  db3_exec(v7, "UPDATE schema SET schema_version = 7");
  EXPECT_NE(error_of([&] { read_all(v7, map); }).find("v7.db3: schema.schema_version = 7: expected 3 or 4"), std::string::npos)
      << error_of([&] { read_all(v7, map); });
  // A SQLite file that is not a bag, and a file that is not SQLite.
  const std::string other = (d / "other.db3").string();
  db3_exec(other, "CREATE TABLE t(x)");
  EXPECT_NE(error_of([&] { read_all(other, map); }).find("is not a rosbag2 sqlite3 bag"), std::string::npos);
  const std::string junk = (d / "junk.db3").string();
  spit(junk, "this is not a database, just text long enough to be read as a header of one........");
  EXPECT_NE(error_of([&] { read_all(junk, map); }).find("junk.db3"), std::string::npos) << error_of([&] { read_all(junk, map); });
  // A topic the bag has not: the mapping's key and the bag's topics.
  const std::string nope = mapping("nope.toml", "[bag]\njoints = [\"shoulder\", \"elbow\"]\n[state]\ntopic = \"/nope\"\n");
  EXPECT_NE(error_of([&] { read_all(bags + "/dfki_00_v4.db3", nope); })
                .find("nope.toml: state.topic = \"/nope\": expected a topic of "),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_all(bags + "/dfki_00_zstd.mcap", nope); }).find("/joint_states (sensor_msgs/msg/JointState)"),
            std::string::npos);
  // A joint the messages do not name: the file, topic, message index and stamp.
  const std::string knee = mapping("knee.toml", "[bag]\njoints = [\"shoulder\", \"knee\"]\n");
  const std::string e_knee = error_of([&] { read_all(bags + "/dfki_00.mcap", knee); });
  EXPECT_NE(e_knee.find("dfki_00.mcap: topic /joint_states, message 1 (stamp 1663156800000000000 ns): name = "
                        "[elbow, shoulder, wrist]: expected names that include joint \"knee\""),
            std::string::npos)
      << e_knee;
  // A stamp that goes back: JointState message id 10 one second earlier.
  const std::string back = copy("back.db3");
  std::string js = db3_message(10);
  std::int32_t sec = 0;
  std::memcpy(&sec, js.data() + 4, 4);
  sec -= 1;
  std::memcpy(js.data() + 4, &sec, 4);
  db3_exec(back, "UPDATE messages SET data = ? WHERE id = 10", js);
  const std::string e_back = error_of([&] { read_all(back, map); });
  EXPECT_NE(e_back.find("back.db3: topic /joint_states, message 9 (stamp 16631567"), std::string::npos) << e_back;
  EXPECT_NE(e_back.find("timestamps must increase"), std::string::npos) << e_back;
  // Arrays shorter than the names: position with 2 values for 3 names (the count and one double cut).
  const std::string shorter = copy("short.db3");
  std::string js2 = db3_message(2);
  // The layout (offsets from the message's start; alignment counts from byte 4): stamp 4-12,
  // frame_id 12-17, name count 20, "elbow" 24-34, "shoulder" 36-49, "wrist" 52-62, position's count
  // at 64, its doubles from 68 (68 - 4 = 64 is 8-aligned).
  const std::size_t names_end = 64, first_double = 68;
  std::uint32_t count = 0;
  std::memcpy(&count, js2.data() + names_end, 4);
  ASSERT_EQ(count, 3u);
  count = 2;
  std::memcpy(js2.data() + names_end, &count, 4);
  js2.erase(first_double + 16, 8);  // drop the third position
  db3_exec(shorter, "UPDATE messages SET data = ? WHERE id = 2", js2);
  const std::string e_short = error_of([&] { read_all(shorter, map); });
  EXPECT_NE(e_short.find("short.db3: topic /joint_states, message 1 (stamp 1663156800000000000 ns): position = 2 values: expected 3 (one per name)"),
            std::string::npos)
      << e_short;
  // Mapping files: located errors.
  const std::string bad_time = mapping("bad_time.toml", "[bag]\njoints = [\"a\"]\ntime = \"wall\"\n");
  EXPECT_NE(error_of([&] { load_bag_mapping(bad_time); }).find("bad_time.toml:3: bag.time = \"wall\": expected \"header\""),
            std::string::npos);
  const std::string unknown = mapping("unknown.toml", "[bag]\njoints = [\"a\"]\n[state]\ntopik = \"/x\"\n");
  EXPECT_NE(error_of([&] { load_bag_mapping(unknown); }).find("unknown.toml:4: state.topik = \"/x\": expected one of the keys of [state]"),
            std::string::npos)
      << error_of([&] { load_bag_mapping(unknown); });
}

// -- the definition-driven decoder (any message type, by its ros2msg text) ----------------------------

namespace {

// base64 (RFC 4648) of cdr/cases.json, decoded here.
std::string unbase64(const std::string& in) {
  const std::string a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned v = 0;
  int bits = 0;
  for (char c : in) {
    if (c == '=') break;
    v = (v << 6) | static_cast<unsigned>(a.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((v >> bits) & 0xFF));
    }
  }
  return out;
}

}  // namespace

// Messages written by @foxglove/rosmsg2-serialization from their definitions (generate.mjs): the
// pre-Iron controller state (desired/actual/error) and a type with every primitive, fixed and bounded
// arrays, constants, defaults and nested message arrays. The fields at the paths are the values written.
TEST(Cdr, DefinitionDrivenDecoderReadsMessagesOfOtherWriters) {
  const auto cases = nlohmann::json::parse(slurp(bags + "/cdr/cases.json"));
  ASSERT_EQ(cases.size(), 2u);
  for (const auto& c : cases) {
    const std::string type = c["type"];
    std::vector<std::string> dp, sp;
    for (const auto& [k, v] : c["doubles"].items()) dp.push_back(k);
    for (const auto& [k, v] : c["strings"].items()) sp.push_back(k);
    cdr::FieldReader r(cdr::MessageType(type, c["definition"].get<std::string>(), "cases.json"), dp, sp);
    const std::string bytes = unbase64(c["cdr"]);
    r.decode(bytes);
    for (std::size_t i = 0; i < dp.size(); ++i) EXPECT_EQ(r.doubles(i), c["doubles"][dp[i]].get<std::vector<double>>()) << type << " " << dp[i];
    for (std::size_t i = 0; i < sp.size(); ++i) EXPECT_EQ(r.strings(i), c["strings"][sp[i]].get<std::vector<std::string>>()) << type << " " << sp[i];
    // Truncated anywhere: a located error, never a read past the end.
    for (std::size_t n = 4; n < bytes.size() - 3; n += 7)
      EXPECT_THROW(r.decode(std::string_view(bytes).substr(0, n)), cdr::CdrError) << type << " cut at " << n;
  }
  // The walker reads every field by its type: one field of a different width in the definition and
  // the message no longer fits (the bytes run out or are left over).
  const auto& every = cases[1];
  std::string def = every["definition"];
  def.replace(def.find("float64[3] fixed"), 16, "float64[2] fixed");
  cdr::FieldReader wrong(cdr::MessageType("pkg/msg/Every", def, "cases.json"), {"tail"}, {});
  EXPECT_THROW(wrong.decode(unbase64(every["cdr"])), cdr::CdrError);
}

TEST(Cdr, BadDefinitionsAndPathsAreLocatedErrors) {
  auto err = [](const std::string& def, const std::vector<std::string>& doubles = {}, const std::vector<std::string>& strings = {}) {
    return error_of([&] { cdr::FieldReader r(cdr::MessageType("pkg/msg/T", def, "T.msg"), doubles, strings); });
  };
  EXPECT_NE(err("float64 x\nMissing y\n").find("T.msg: line 1 of the definition of pkg/T: field y of pkg/T: type pkg/Missing has no definition"),
            std::string::npos)
      << err("float64 x\nMissing y\n");
  EXPECT_NE(err("wstring w\n").find("line 1 of the definition of pkg/T: field w: wstring is not supported"), std::string::npos);
  EXPECT_NE(err("float64[x] a\n").find("line 1 of the definition of pkg/T: array size \"x\""), std::string::npos);
  EXPECT_NE(err("U u\n===\nMSG: pkg/U\nT t\n").find("contains itself"), std::string::npos) << err("U u\n===\nMSG: pkg/U\nT t\n");
  const std::string point = "P reference\n===\nMSG: pkg/P\nfloat64[] positions\nint32[] counts\nP2[] more\n===\nMSG: pkg/P2\nfloat64 x\n";
  EXPECT_NE(err(point, {"reference.velocities"}).find("field \"reference.velocities\": pkg/T has no field \"velocities\" at reference "
                                                      "(its fields: positions, counts, more)"),
            std::string::npos)
      << err(point, {"reference.velocities"});
  EXPECT_NE(err(point, {"reference.counts"}).find("field \"reference.counts\": a int32[], expected a float64[]"), std::string::npos)
      << err(point, {"reference.counts"});
  EXPECT_NE(err(point, {"reference.more.x"}).find("reference.more is an array, not a message to look into"), std::string::npos)
      << err(point, {"reference.more.x"});
  EXPECT_NE(err(point, {}, {"reference.positions"}).find("expected a string[] (the joint names)"), std::string::npos);
  // A bounded sequence longer than its bound, in the bytes.
  cdr::FieldReader b(cdr::MessageType("pkg/msg/B", "float64[<=1] v\n", "B.msg"), {"v"}, {});
  std::string two(4, '\0');
  two[1] = 1;  // 00 01 00 00: little-endian CDR
  const std::uint32_t n = 2;
  two.append(reinterpret_cast<const char*>(&n), 4);
  const double x[2] = {1.0, 2.0};
  two.append(reinterpret_cast<const char*>(x), 16);
  EXPECT_NE(error_of([&] { b.decode(two); }).find("v: 2 elements in a sequence bounded by 1"), std::string::npos) << error_of([&] { b.decode(two); });
}

// q_d from a controller state and split bags: their mistakes, each located.
TEST(Bags, ReferenceAndSplitBagErrorsAreLocated) {
  const fs::path d = temp("reference");
  auto mapping = [&](const std::string& name, const std::string& text) {
    const std::string p = (d / name).string();
    spit(p, text);
    return p;
  };
  // Both split bags give the same 1743 rows; schema 3 only with the definition from a file.
  EXPECT_EQ(read_all(bags + "/dfki_00_split", bags + "/dfki_ref.toml"), 1743);
  EXPECT_EQ(read_all(bags + "/dfki_00_split_db3", bags + "/dfki_ref_def.toml"), 1743);
  const std::string no_def = error_of([&] { read_all(bags + "/dfki_00_split_db3", bags + "/dfki_ref.toml"); });
  EXPECT_NE(no_def.find("dfki_00_split_db3_0.db3: topic /joint_trajectory_controller/controller_state = type "
                        "control_msgs/msg/JointTrajectoryControllerState without a ros2msg definition: expected"),
            std::string::npos)
      << no_def;
  const std::string head = "[bag]\njoints = [\"shoulder\", \"elbow\"]\n[reference]\ntopic = \"/joint_trajectory_controller/controller_state\"\n";
  // A path the type has not, naming the mapping, the topic and the type's fields.
  const std::string bad_path = mapping("bad_path.toml", head + "velocities = \"reference.speeds\"\n");
  const std::string e_path = error_of([&] { read_all(bags + "/dfki_00_split", bad_path); });
  EXPECT_NE(e_path.find("bad_path.toml: [reference] of topic /joint_trajectory_controller/controller_state "
                        "(control_msgs/msg/JointTrajectoryControllerState)"),
            std::string::npos)
      << e_path;
  EXPECT_NE(e_path.find("has no field \"speeds\" at reference (its fields: positions, velocities, accelerations, effort, time_from_start)"),
            std::string::npos)
      << e_path;
  // accelerations are empty in these messages: fewer values than names, at the message.
  const std::string acc = mapping("acc.toml", head + "accelerations = \"reference.accelerations\"\n");
  const std::string e_acc = error_of([&] { read_all(bags + "/dfki_00_split", acc); });
  EXPECT_NE(e_acc.find("dfki_00_split_0.mcap: topic /joint_trajectory_controller/controller_state, message 1 (received "
                       "1663156800000100000 ns): reference.accelerations = 0 values: expected 2 (one per name)"),
            std::string::npos)
      << e_acc;
  // A joint the controller state does not name.
  const std::string knee = mapping("knee.toml", "[bag]\njoints = [\"shoulder\", \"knee\"]\n[reference]\n"
                                                "topic = \"/joint_trajectory_controller/controller_state\"\nnames = \"multi_dof_joint_names\"\n");
  const std::string e_knee = error_of([&] { read_all(bags + "/dfki_00_split", knee); });
  EXPECT_NE(e_knee.find("multi_dof_joint_names = [base]: expected names that include joint \"shoulder\""), std::string::npos) << e_knee;
  // Mapping keys.
  const std::string same = mapping("same.toml", "[bag]\njoints = [\"a\"]\n[reference]\ntopic = \"/joint_states\"\n");
  EXPECT_NE(error_of([&] { load_bag_mapping(same); }).find("same.toml:4: reference.topic = \"/joint_states\": expected a topic other than"),
            std::string::npos);
  const std::string missing_def = mapping("missing_def.toml", head + "definition = \"nowhere.msg\"\n");
  EXPECT_NE(error_of([&] { load_bag_mapping(missing_def); }).find("missing_def.toml:5: reference.definition = \"nowhere.msg\": expected an existing ros2msg file"),
            std::string::npos)
      << error_of([&] { load_bag_mapping(missing_def); });
  const std::string bad_field = mapping("bad_field.toml", head + "positions = \"reference positions\"\n");
  EXPECT_NE(error_of([&] { load_bag_mapping(bad_field); }).find("bad_field.toml:5: reference.positions = \"reference positions\": expected a field path"),
            std::string::npos);
  // A split bag whose metadata.yaml names a file that is not there, or none.
  const fs::path split = d / "split";
  fs::create_directories(split);
  fs::copy_file(bags + "/dfki_00_split/dfki_00_split_0.mcap", split / "a_0.mcap");
  spit((split / "metadata.yaml").string(), "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths:\n    - a_0.mcap\n    - a_1.mcap\n");
  const std::string e_split = error_of([&] { read_all(split.string(), bags + "/dfki_ref.toml"); });
  EXPECT_NE(e_split.find("metadata.yaml:5: relative_file_paths[1] = \"a_1.mcap\": expected a file of the bag folder"), std::string::npos) << e_split;
  spit((split / "metadata.yaml").string(), "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths: []\n");
  EXPECT_NE(error_of([&] { read_all(split.string(), bags + "/dfki_ref.toml"); }).find("relative_file_paths = []: expected the bag's files"),
            std::string::npos);
  // Two files in the wrong order: time goes back at the first message of the second file.
  fs::copy_file(bags + "/dfki_00_split/dfki_00_split_1.mcap", split / "a_1.mcap");
  spit((split / "metadata.yaml").string(), "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths:\n    - a_1.mcap\n    - a_0.mcap\n");
  const std::string e_order = error_of([&] { read_all(split.string(), bags + "/dfki_ref.toml"); });
  EXPECT_NE(e_order.find("a_0.mcap: topic /joint_states"), std::string::npos) << e_order;
  EXPECT_NE(e_order.find("timestamps must increase"), std::string::npos) << e_order;
}

// -- hostile or broken bags ---------------------------------------------------------------------------

namespace {

// A CDR message: the little-endian encapsulation header, then `body`.
std::string cdr_message(const std::string& body) { return std::string("\0\1\0\0", 4) + body; }

std::string u32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

// The kind of error f throws: "InputError: what", "other: what" or "(no error)".
std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return std::string("InputError: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("other: ") + e.what();
  }
  return "(no error)";
}

// dfki_00.mcap without its summary (cut after the DataEnd record: no footer, so the channels are
// known only as they come) and with every chunk's CRC zeroed (not checked), so that records inside
// the chunks can be edited in place.
std::string mcap_without_summary() {
  std::string b = slurp(bags + "/dfki_00.mcap");
  std::size_t p = 8;
  while (p + 9 <= b.size()) {
    std::uint64_t n = 0;
    std::memcpy(&n, b.data() + p + 1, 8);
    if (static_cast<unsigned char>(b[p]) == 0x06) std::memset(b.data() + p + 9 + 24, 0, 4);
    if (static_cast<unsigned char>(b[p]) == 0x0F) return b.substr(0, p + 9 + n);
    p += 9 + n;
  }
  ADD_FAILURE() << "no DataEnd record";
  return b;
}

void replace_first(std::string& b, const std::string& from, const std::string& to, std::size_t after = 0) {
  const auto at = b.find(from, after);
  ASSERT_NE(at, std::string::npos) << from;
  ASSERT_EQ(from.size(), to.size());
  b.replace(at, from.size(), to);
}

// A chain of n message types, each holding the next: T0 { T1 next } ... T(n-1) { float64 x }.
std::string type_chain(std::size_t n) {
  std::string d = "T1 next\n";
  for (std::size_t i = 1; i < n; ++i) {
    d += "===\nMSG: pkg/T" + std::to_string(i) + "\n";
    d += i + 1 < n ? "T" + std::to_string(i + 1) + " next\n" : "float64 x\n";
  }
  return d;
}

}  // namespace

// string[999999999] was resized before any check: std::bad_alloc ("internal error") from an 8-byte message.
TEST(Cdr, FixedStringArrayLongerThanMessageIsRefusedBeforeAllocating) {
  cdr::FieldReader r(cdr::MessageType("pkg/msg/Huge", "string[999999999] joint_names\nfloat64[] positions\n", "Huge.msg"), {"positions"},
                     {"joint_names"});
  const std::string e = input_error_of([&] { r.decode(cdr_message(u32(2) + std::string("a\0\0\0", 4))); });
  EXPECT_NE(e.find("InputError: CDR offset 4: joint_names: fixed array of 999999999 elements of at least 5 bytes each in the 8 bytes left"),
            std::string::npos)
      << e;
  // A fixed array of messages: each takes at least its type's minimum size (here 4 + 8 + 5 = 17).
  cdr::FieldReader m(cdr::MessageType("pkg/msg/M", "Item[999999999] items\nfloat64[] tail\n===\nMSG: pkg/Item\nuint32 a\nfloat64 b\nstring c\n", "M.msg"),
                     {"tail"}, {});
  const std::string em = input_error_of([&] { m.decode(cdr_message(std::string(64, '\0'))); });
  EXPECT_NE(em.find("items: fixed array of 999999999 elements of at least 17 bytes each in the 64 bytes left"), std::string::npos) << em;
}

// A .db3 whose [reference] type is such a definition (from the mapping's file): a located InputError.
TEST(Bags, ReferenceTypeWithHugeFixedArrayIsALocatedInputError) {
  const fs::path d = temp("huge_ref");
  spit((d / "Huge.msg").string(), "string[999999999] joint_names\npkg/Huge2 reference\n===\nMSG: pkg/Huge2\nfloat64[] positions\n");
  spit((d / "huge.toml").string(), "[bag]\njoints = [\"shoulder\", \"elbow\"]\n[reference]\n"
                                   "topic = \"/joint_trajectory_controller/controller_state\"\ndefinition = \"Huge.msg\"\n");
  const std::string e = input_error_of([&] { read_all(bags + "/dfki_00_split_db3", (d / "huge.toml").string()); });
  EXPECT_NE(e.find("InputError: "), std::string::npos) << e;
  EXPECT_NE(e.find("dfki_00_split_db3_0.db3: topic /joint_trajectory_controller/controller_state, message "), std::string::npos) << e;
  EXPECT_NE(e.find("joint_names: fixed array of 999999999 elements"), std::string::npos) << e;
}

// Arrays of [0] made element types of no bytes: Z[999999999] of Z { uint8[0] none }, nested twice, looped
// ~1e18 times without consuming a byte. [0] is refused, so every type takes at least one byte.
TEST(Cdr, ZeroLengthArraysAreRefusedSoNoArrayLoopsWithoutConsumingBytes) {
  const std::string def = "Z[999999999] zs\n===\nMSG: pkg/Z\nY[999999999] ys\n===\nMSG: pkg/Y\nuint8[0] none\n";
  const std::string e = input_error_of([&] { cdr::MessageType("pkg/msg/T", def, "T.msg"); });
  EXPECT_NE(e.find("InputError: T.msg: line 7 of the definition of pkg/T: array size \"0\": expected a positive integer"), std::string::npos) << e;
  const std::string b = input_error_of([&] { cdr::MessageType("pkg/msg/T", "float64[<=0] v\n", "T.msg"); });
  EXPECT_NE(b.find("array size \"0\""), std::string::npos) << b;
  // An empty message counts as its one uint8 (ROS 2): an array of them is checked against the bytes.
  cdr::FieldReader r(cdr::MessageType("pkg/msg/T", "E[999999999] es\nfloat64[] v\n===\nMSG: pkg/E\n", "T.msg"), {"v"}, {});
  const std::string er = input_error_of([&] { r.decode(cdr_message(std::string(16, '\0'))); });
  EXPECT_NE(er.find("es: fixed array of 999999999 elements of at least 1 bytes each in the 16 bytes left"), std::string::npos) << er;
}

// A chain of 100,000 types overflowed the stack (the cycle check recursed once per type); types nested
// deeper than kMaxDepth, more than kMaxTypes types and a tree of more than kMaxFields nodes are refused.
TEST(Cdr, DefinitionsBeyondTheDepthTypeAndFieldLimitsAreRefused) {
  static_assert(cdr::kMaxDepth == 32 && cdr::kMaxTypes == 1000 && cdr::kMaxFields == 100000);
  EXPECT_NO_THROW(cdr::MessageType("pkg/msg/T0", type_chain(32), "chain.msg"));
  const std::string deep = input_error_of([&] { cdr::MessageType("pkg/msg/T0", type_chain(33), "chain.msg"); });
  EXPECT_NE(deep.find("InputError: chain.msg: line 94 of the definition of pkg/T0: field next of pkg/T31: message types nested deeper than 32 levels"),
            std::string::npos)
      << deep;
  const std::string many = input_error_of([&] { cdr::MessageType("pkg/msg/T0", type_chain(100000), "chain.msg"); });
  EXPECT_NE(many.find("InputError: chain.msg: line 3000 of the definition of pkg/T0: MSG: pkg/T1000: more than 1000 message types"),
            std::string::npos)
      << many;
  // W0 { W1 a; W1 b } ... W16 { W17 a; W17 b }, W17 { float64 x }: 3 x 2^17 - 2 nodes once expanded (the reader's tree).
  std::string wide;
  for (int i = 0; i < 17; ++i) {
    if (i) wide += "===\nMSG: pkg/W" + std::to_string(i) + "\n";
    wide += "W" + std::to_string(i + 1) + " a\nW" + std::to_string(i + 1) + " b\n";
  }
  wide += "===\nMSG: pkg/W17\nfloat64 x\n";
  const std::string e = input_error_of([&] { cdr::FieldReader r(cdr::MessageType("pkg/msg/W0", wide, "wide.msg"), {}, {}); });
  EXPECT_NE(e.find("InputError: wide.msg: line 1 of the definition of pkg/W0: type pkg/W0 expands to 393214 fields through its nested "
                   "message fields: more than 100000"),
            std::string::npos)
      << e;
}

// Trailing bytes after a JointState or a Float64MultiArray were ignored (a message of another type
// read as one): more than XCDR1's 3 bytes of padding are refused.
TEST(Cdr, TrailingBytesAfterJointStateAndCommandAreRefused) {
  cdr::JointState js;
  const std::string e = input_error_of([&] { cdr::decode(db3_message(2) + std::string(8, '\0'), js); });
  EXPECT_NE(e.find("bytes after the end of a sensor_msgs/msg/JointState"), std::string::npos) << e;
  std::vector<double> v;
  const std::string c = input_error_of([&] { cdr::decode_float64_multi_array(db3_message(1) + std::string(8, '\0'), v); });
  EXPECT_NE(c.find("bytes after the end of a std_msgs/msg/Float64MultiArray"), std::string::npos) << c;
}

// A summary whose Schema record is cut (its name's length past the record) threw an McapError that
// was no InputError ("internal error" at the CLI): now a located InputError.
TEST(Mcap, MalformedSummaryIsALocatedInputError) {
  const fs::path d = temp("summary");
  std::string b = slurp(bags + "/dfki_00.mcap");
  const std::size_t data_end = first_record(b, 0x0F);
  ASSERT_NE(data_end, std::string::npos);
  const std::size_t schema = data_end + 9 + 4;  // the summary's first record: a Schema
  ASSERT_EQ(static_cast<unsigned char>(b[schema]), 0x03);
  const std::uint32_t huge = 0xFFFFFF00u;
  std::memcpy(b.data() + schema + 9 + 2, &huge, 4);  // schema.name's length
  const std::string p = (d / "summary.mcap").string();
  spit(p, b);
  const std::string e = input_error_of([&] { read_all(p, bags + "/dfki.toml"); });
  EXPECT_NE(e.find("InputError: " + p + ": offset " + std::to_string(schema) + ": field schema.name needs 4294967040 bytes"), std::string::npos) << e;
}

// A Channel record with an id seen before but another topic kept the old role (its messages still
// read as the JointStates): a redefined channel, or a summary that disagrees with the data, is refused.
TEST(Mcap, RedefinedChannelIsRefused) {
  const fs::path d = temp("redefined");
  const std::string good = slurp(bags + "/dfki_00.mcap");
  // The summary's Channel record of /joint_states, renamed and put after the first chunk.
  const std::size_t summary = first_record(good, 0x0F) + 9 + 4;
  const std::size_t at = good.find("/joint_states", summary);
  ASSERT_NE(at, std::string::npos);
  const std::size_t rec = at - 4 - 4 - 9;  // opcode, length, id, schema id, topic length
  ASSERT_EQ(static_cast<unsigned char>(good[rec]), 0x04);
  std::uint64_t n = 0;
  std::memcpy(&n, good.data() + rec + 1, 8);
  std::string channel = good.substr(rec, 9 + n);
  replace_first(channel, "/joint_states", "/joint_statez");
  const std::size_t chunk = first_record(good, 0x06);
  std::uint64_t chunk_len = 0;
  std::memcpy(&chunk_len, good.data() + chunk + 1, 8);
  std::string b = good;
  b.insert(chunk + 9 + chunk_len, channel);
  // The footer's summary_start moves with the insert.
  std::uint64_t summary_start = 0;
  std::memcpy(&summary_start, b.data() + b.size() - 8 - 4 - 8 - 8, 8);
  summary_start += channel.size();
  std::memcpy(b.data() + b.size() - 8 - 4 - 8 - 8, &summary_start, 8);
  const std::string p = (d / "redefined.mcap").string();
  spit(p, b);
  const std::string e = input_error_of([&] { read_all(p, bags + "/dfki.toml"); });
  EXPECT_NE(e.find("InputError: " + p + ": offset " + std::to_string(chunk + 9 + chunk_len) + ": channel "), std::string::npos) << e;
  EXPECT_NE(e.find("redefined as topic /joint_statez (sensor_msgs/msg/JointState), it was topic /joint_states"), std::string::npos) << e;
  // The summary says /effort_controller/commandz for the channel the data section defines as
  // /effort_controller/commands (read with a mapping of the state alone, which the summary has).
  std::string s = good;
  replace_first(s, "/effort_controller/commands", "/effort_controller/commandz", summary);
  const std::string ps = (d / "summary.mcap").string(), state_only = (d / "state.toml").string();
  spit(ps, s);
  spit(state_only, "[bag]\njoints = [\"shoulder\", \"elbow\"]\n");
  const std::string es = input_error_of([&] { read_all(ps, state_only); });
  EXPECT_NE(es.find("redefined as topic /effort_controller/commands (std_msgs/msg/Float64MultiArray), it was topic /effort_controller/commandz"),
            std::string::npos)
      << es;
}

// Without a summary the topics' types were never checked: any message on /joint_states was decoded as
// a JointState. Now each channel's schema is checked when its first message comes.
TEST(Mcap, WithoutSummaryTheStateTopicsTypeIsChecked) {
  const fs::path d = temp("nosummary");
  const std::string plain = mcap_without_summary();
  const std::string pp = (d / "plain.mcap").string();
  spit(pp, plain);
  EXPECT_FALSE(mcap::Reader(pp).has_summary());
  EXPECT_EQ(read_all(pp, bags + "/dfki.toml"), 1743);
  std::string b = plain;
  replace_first(b, "sensor_msgs/msg/JointState", "sensor_msgs/msg/PointCloud");  // the Schema record in the first chunk
  const std::string p = (d / "other_type.mcap").string();
  spit(p, b);
  const std::string e = input_error_of([&] { read_all(p, bags + "/dfki.toml"); });
  EXPECT_NE(e.find("InputError: " + p + ": topic /joint_states = type sensor_msgs/msg/PointCloud: expected sensor_msgs/msg/JointState"),
            std::string::npos)
      << e;
}

// Topic ids were read with sqlite3_column_int: ids 1 and 2^32 + 1 both became 1 and the two topics merged.
TEST(Db3, TopicIdsAbove32BitsStayDistinct) {
  const fs::path d = temp("ids");
  const std::string p = (d / "ids.db3").string();
  fs::copy_file(bags + "/dfki_00_v4.db3", p);
  db3_exec(p, "UPDATE topics SET id = 4294967297 WHERE name = '/effort_controller/commands'");
  db3_exec(p, "UPDATE messages SET topic_id = 4294967297 WHERE topic_id = 2");
  EXPECT_EQ(input_error_of([&] { EXPECT_EQ(read_all(p, bags + "/dfki.toml"), 1743); }), "(no error)");
  ColumnMap m;
  m.bag = std::make_shared<const BagMapping>(load_bag_mapping(bags + "/dfki.toml"));
  LogReader a(p, m.bag->columns(), m), b(bags + "/dfki_00_v4.db3", m.bag->columns(), m);
  double ta = 0, tb = 0;
  std::vector<double> va, vb;
  while (b.next(tb, vb)) {
    ASSERT_TRUE(a.next(ta, va));
    ASSERT_EQ(ta, tb);
    ASSERT_EQ(va, vb);
  }
}

// A .db3 is opened as SQLite advises for untrusted files (it was opened with mmap_size 1 GiB and
// the schema trusted).
TEST(Db3, OpenedWithSqlitesSettingsForUntrustedFiles) {
  const auto s = db3_open_settings(bags + "/dfki_00_v4.db3");
  EXPECT_EQ(s.at("defensive"), 1);
  EXPECT_EQ(s.at("trusted_schema (db_config)"), 0);
  EXPECT_EQ(s.at("trusted_schema"), 0);
  EXPECT_EQ(s.at("cell_size_check"), 1);
  EXPECT_EQ(s.at("mmap_size"), 0);
  const std::string e = input_error_of([&] { db3_open_settings(bags + "/nowhere.db3"); });
  EXPECT_NE(e.find("InputError: " + bags + "/nowhere.db3 = (a .db3 file): expected a rosbag2 sqlite3 bag: it cannot be opened"), std::string::npos) << e;
}

// The file was mapped (mmap_size 1 GiB): truncated while read, the next page was a SIGBUS. Read
// page by page, it is an error.
TEST(Db3, FileTruncatedWhileReadIsAnErrorNotASignal) {
  const fs::path d = temp("truncated");
  const std::string p = (d / "cut.db3").string();
  fs::copy_file(bags + "/dfki_00_v4.db3", p);
  EXPECT_EXIT(
      {
        ColumnMap m;
        m.bag = std::make_shared<const BagMapping>(load_bag_mapping(bags + "/dfki.toml"));
        LogReader r(p, m.bag->columns(), m);
        double t = 0;
        std::vector<double> v;
        r.next(t, v);
        fs::resize_file(p, 16384);
        try {
          while (r.next(t, v)) {
          }
        } catch (const InputError&) {
          std::exit(7);
        }
        std::exit(0);
      },
      ::testing::ExitedWithCode(7), "");
}

// receive time - t0 could overflow (undefined behaviour) with time = "receive": a located error.
TEST(Bags, ReceiveTimeDifferenceBeyondInt64IsALocatedInputError) {
  const fs::path d = temp("receive");
  const std::string p = (d / "far.db3").string();
  fs::copy_file(bags + "/dfki_00_v4.db3", p);
  db3_exec(p, "UPDATE messages SET timestamp = -9223372036854775807 WHERE id = 2");  // the first JointState
  spit((d / "receive.toml").string(), "[bag]\njoints = [\"shoulder\", \"elbow\"]\ntime = \"receive\"\n");
  const std::string e = input_error_of([&] { read_all(p, (d / "receive.toml").string()); });
  EXPECT_NE(e.find("InputError: " + p + ": topic /joint_states, message 1 (stamp "), std::string::npos) << e;
  EXPECT_NE(e.find("receive time = 1663156800003598248 ns: expected a time within 2^63 ns of the first state message's -9223372036854775807 ns"),
            std::string::npos)
      << e;
}

// metadata.yaml named files anywhere: "/abs/path", "../x" and a symbolic link out of the folder were
// opened. Each is refused, located.
TEST(Bags, SplitBagFilesOutsideTheFolderAreRefused) {
  const fs::path d = temp("confined");
  const fs::path split = d / "bag";
  fs::create_directories(split);
  fs::copy_file(bags + "/dfki_00_split/dfki_00_split_0.mcap", d / "outside.mcap");
  fs::create_symlink(d / "outside.mcap", split / "link.mcap");
  auto err = [&](const std::string& file) {
    spit((split / "metadata.yaml").string(),
         "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths:\n    - " + file + "\n");
    return input_error_of([&] { read_all(split.string(), bags + "/dfki.toml"); });
  };
  const std::string abs = err((d / "outside.mcap").string());
  EXPECT_NE(abs.find("InputError: " + (split / "metadata.yaml").string() + ":4: relative_file_paths[0] = \"" + (d / "outside.mcap").string() +
                     "\": expected a file name relative to the bag folder"),
            std::string::npos)
      << abs;
  EXPECT_NE(err("../outside.mcap").find("relative_file_paths[0] = \"../outside.mcap\": expected a file inside the bag folder (no .. out of it)"),
            std::string::npos);
  EXPECT_NE(err("sub/../../outside.mcap").find("expected a file inside the bag folder (no .. out of it)"), std::string::npos);
  EXPECT_NE(err("link.mcap").find("relative_file_paths[0] = \"link.mcap\": expected a file inside the bag folder (it resolves to "),
            std::string::npos)
      << err("link.mcap");
  fs::copy_file(d / "outside.mcap", split / "inside.mcap");
  EXPECT_EQ(err("./sub/../inside.mcap"), "(no error)");
}

// Found by fuzz_yaml in CI: a listed name longer than the file system takes (ENAMETOOLONG) made
// std::filesystem::is_regular_file throw filesystem_error, which ended the program. Now it is this
// entry's located error, with the system's reason.
TEST(Bags, SplitBagFileNameTheFileSystemRefusesIsALocatedInputError) {
  const fs::path d = temp("long_name");
  const std::string name(300, 'n');
  spit((d / "metadata.yaml").string(), "rosbag2_bagfile_information:\n  storage_identifier: mcap\n  relative_file_paths:\n    - " + name + "\n");
  const std::string e = input_error_of([&] { read_all(d.string(), bags + "/dfki.toml"); });
  EXPECT_NE(e.find("InputError: " + (d / "metadata.yaml").string() + ":4: relative_file_paths[0] = \"" + name + "\": expected a file of the bag folder ("),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("File name too long"), std::string::npos) << e;
}

// metadata.yaml's values were converted outside the YAML try (a map where a name belongs: a
// YAML::TypedBadConversion, "internal error"): each is a located InputError.
TEST(Bags, MetadataYamlOfTheWrongShapeIsALocatedInputError) {
  const fs::path d = temp("yaml_shape");
  auto err = [&](const std::string& yaml) {
    spit((d / "metadata.yaml").string(), yaml);
    return input_error_of([&] { read_all(d.string(), bags + "/dfki.toml"); });
  };
  const std::string meta = (d / "metadata.yaml").string();
  EXPECT_NE(err("rosbag2_bagfile_information:\n  storage_identifier: {a: 1}\n").find("InputError: " + meta + ":2: storage_identifier = (not a scalar)"),
            std::string::npos)
      << err("rosbag2_bagfile_information:\n  storage_identifier: {a: 1}\n");
  EXPECT_NE(err("rosbag2_bagfile_information: 5\n").find("InputError: " + meta + ":1: rosbag2_bagfile_information = (not a mapping)"),
            std::string::npos)
      << err("rosbag2_bagfile_information: 5\n");
  EXPECT_NE(err("- a\n- b\n").find("InputError: " + meta + " = (not a mapping)"), std::string::npos) << err("- a\n- b\n");
  EXPECT_NE(err("rosbag2_bagfile_information: [").find("InputError: " + meta + ":"), std::string::npos);
}

// model_parameters.yml: a key that is a mapping was converted outside the YAML try.
TEST(Bags, DfkiParameterYamlWithAMappingAsKeyIsALocatedInputError) {
  const fs::path d = temp("dfki_yaml");
  spit((d / "p.yml").string(), "? {a: 1}\n: 2\n");
  const std::string e = input_error_of([&] { load_dfki_parameters((d / "p.yml").string()); });
  EXPECT_NE(e.find("InputError: " + (d / "p.yml").string() + ":1 = (a key that is not a name)"), std::string::npos) << e;
}

// Found by fuzz_bag: a first JointState without names kept the (empty) index of joints, which was
// then read past its end (a null reference). Now the names are matched at the first message too.
TEST(Bags, FirstJointStateWithoutNamesIsALocatedInputError) {
  const fs::path d = temp("no_names");
  const std::string p = (d / "no_names.db3").string();
  fs::copy_file(bags + "/dfki_00_v4.db3", p);
  // stamp (sec, nanosec), frame_id "" (length 1, its NUL, padding), name, position, velocity, effort: no elements.
  const std::int32_t sec = 1663156800;
  std::string body(reinterpret_cast<const char*>(&sec), 4);
  body += u32(0) + u32(1) + std::string("\0\0\0\0", 4) + u32(0) + u32(0) + u32(0) + u32(0);
  db3_exec(p, "UPDATE messages SET data = ? WHERE id = 2", cdr_message(body));
  const std::string e = input_error_of([&] { read_all(p, bags + "/dfki.toml"); });
  EXPECT_NE(e.find("InputError: " + p + ": topic /joint_states, message 1 (stamp 1663156800000000000 ns): name = []: expected names that include joint \"shoulder\""),
            std::string::npos)
      << e;
}
