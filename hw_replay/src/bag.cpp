// ROS 2 bags as robot logs (bag.hpp): the rows (JointState by joint name, the command and the
// reference held), the alignment they follow, and convert_bag. The mapping file is read in
// bag_mapping.cpp, the two storage formats and a bag folder in bag_storage.cpp.
#include "sasmc/hw_replay/bag.hpp"

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>

#include "bag_storage.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/cdr.hpp"
#include "sasmc/hw_replay/log_csv.hpp"

namespace sasmc {
using namespace bag_detail;

namespace {

std::string stamp_text(std::int64_t ns) { return std::to_string(ns) + " ns"; }

}  // namespace

// -- the rows ---------------------------------------------------------------------------------------

struct BagRows::Impl {
  BagMapping map;
  Wanted wanted;
  std::vector<std::string> files;          // a split bag's, in order
  std::size_t file = 0;                    // the one being read
  bool is_mcap = false;
  std::unique_ptr<Storage> storage;
  std::vector<std::string> columns;
  cdr::JointState js;
  std::optional<std::vector<std::string>> cached_names;  // the names the index below is for (none yet: not
                                                         // empty, or a first message without names kept no index)
  std::vector<std::size_t> slot;           // model joint i -> index in the message's arrays
  std::vector<double> command;
  bool have_command = false;
  // [reference]: its reader (made at the first message, from the type's definition), the held values
  std::optional<cdr::FieldReader> ref_reader;
  std::string ref_type, ref_text;          // what it was built from
  std::size_t ref_file = 0;                // the file whose definition it was checked against
  std::optional<std::vector<std::string>> ref_cached_names;
  std::vector<std::size_t> ref_slot;
  std::vector<double> reference;           // q_d, then q_d_dot, q_d_ddot as mapped, per model joint
  bool have_reference = false;
  bool have_t0 = false;
  std::int64_t t0 = 0;
  long skipped = 0, state_messages = 0, last_index = -1;
  std::int64_t last_stamp = 0;

  std::string where() const {
    return storage->file() + ": topic " + map.state_topic + ", message " + std::to_string(last_index) + " (stamp " +
           stamp_text(last_stamp) + ")";
  }

  void open(std::size_t i) {
    storage.reset();
    storage = open_storage(files[i], is_mcap, wanted);
    file = i;
    if (!storage->topics_complete()) return;
    const auto topics = storage->topics();
    std::string all;
    for (const auto& [t, type] : topics) all += (all.empty() ? "" : ", ") + t + " (" + type + ")";
    auto expect = [&](const std::string& topic, const std::string& type, const char* key) {
      const auto it = topics.find(topic);
      if (it == topics.end())
        throw InputError(map.path + ": " + key, "\"" + topic + "\"", "a topic of " + files[i] + ": " + all);
      if (!type.empty() && !it->second.empty() && it->second != type)
        throw InputError(files[i] + ": topic " + topic, "type " + it->second, type);
    };
    expect(map.state_topic, "sensor_msgs/msg/JointState", "state.topic");
    if (!map.command_topic.empty()) expect(map.command_topic, "std_msgs/msg/Float64MultiArray", "command.topic");
    if (!map.reference_topic.empty()) expect(map.reference_topic, "", "reference.topic");
  }

  // The reference's reader, from the definition the bag carries or the mapping's file.
  void make_reference_reader() {
    const auto topics = storage->topics();
    const auto t = topics.find(map.reference_topic);
    const std::string type = t == topics.end() ? std::string() : t->second;
    std::string text, source;
    if (!map.reference_definition.empty()) {
      std::ifstream in(map.reference_definition, std::ios::binary);
      std::ostringstream os;
      os << in.rdbuf();
      if (!in) throw InputError(map.path + ": reference.definition", map.reference_definition, "a readable ros2msg file");
      text = os.str();
      source = map.reference_definition;
    } else {
      text = storage->definition(map.reference_topic);
      source = storage->file() + ": the definition of " + type;
      if (text.empty())
        throw InputError(storage->file() + ": topic " + map.reference_topic, "type " + (type.empty() ? "(unknown)" : type) + " without a ros2msg definition",
                         "a bag that carries its types' definitions (MCAP, rosbag2 sqlite3 schema 4), or reference.definition = "
                         "\"FILE.msg\" in " + map.path + " with the type's ros2msg text");
    }
    if (type.empty())
      throw InputError(storage->file() + ": topic " + map.reference_topic, "(no type)", "a topic with a message type");
    ref_file = file;
    // A split bag's next file with the same type and definition keeps the reader; another is read by its own.
    if (ref_reader && type == ref_type && text == ref_text) return;
    ref_reader.reset();
    ref_type = type;
    ref_text = text;
    try {
      cdr::MessageType mt(type, text, source);
      std::string positions = map.reference_positions;
      if (positions.empty()) positions = mt.has("reference.positions") || !mt.has("desired.positions") ? "reference.positions" : "desired.positions";
      std::vector<std::string> paths = {positions};
      if (!map.reference_velocities.empty()) paths.push_back(map.reference_velocities);
      if (!map.reference_accelerations.empty()) paths.push_back(map.reference_accelerations);
      ref_reader.emplace(std::move(mt), paths, std::vector<std::string>{map.reference_names});
    } catch (const cdr::CdrError& e) {
      throw InputError(map.path + ": [reference] of topic " + map.reference_topic + " (" + type + ")", "(does not fit the type)", e.what());
    }
  }

  void take_reference(const BagMessage& m) {
    if (!ref_reader || ref_file != file) make_reference_reader();
    const std::string at = storage->file() + ": topic " + map.reference_topic + ", message " + std::to_string(m.index) +
                           " (received " + stamp_text(m.receive_ns) + ")";
    try {
      ref_reader->decode(m.data);
    } catch (const cdr::CdrError& e) {
      throw InputError(at, "(malformed)", std::string("a message of its type: ") + e.what());
    }
    const auto& names = ref_reader->strings(0);
    const std::size_t n = map.joints.size();
    if (!ref_cached_names || names != *ref_cached_names) {
      ref_slot.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const auto it = std::find(names.begin(), names.end(), map.joints[i]);
        if (it == names.end()) {
          std::string all;
          for (const auto& x : names) all += (all.empty() ? "" : ", ") + x;
          throw InputError(at + ": " + map.reference_names, "[" + all + "]", "names that include joint \"" + map.joints[i] + "\" of bag.joints");
        }
        ref_slot[i] = static_cast<std::size_t>(it - names.begin());
      }
      ref_cached_names = names;
    }
    const std::size_t fields = 1 + !map.reference_velocities.empty() + !map.reference_accelerations.empty();
    reference.resize(fields * n);
    for (std::size_t k = 0; k < fields; ++k) {
      const auto& v = ref_reader->doubles(k);
      if (v.size() < names.size()) {
        const std::string key = k == 0 ? (map.reference_positions.empty() ? std::string("positions") : map.reference_positions)
                                       : k == 1 && !map.reference_velocities.empty() ? map.reference_velocities : map.reference_accelerations;
        throw InputError(at + ": " + key, std::to_string(v.size()) + " values", std::to_string(names.size()) + " (one per name)");
      }
      for (std::size_t i = 0; i < n; ++i) reference[k * n + i] = v[ref_slot[i]];
    }
    have_reference = true;
  }
};

BagRows::BagRows(const std::string& bag, const BagMapping& map) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.map = map;
  d.wanted = {map.state_topic, map.command_topic, map.reference_topic};
  d.columns = map.columns();
  d.files = bag_files(bag, d.is_mcap);
  d.open(0);
}

BagRows::~BagRows() = default;
std::string BagRows::where() const { return impl_->where(); }
long BagRows::skipped_before_command() const noexcept { return impl_->skipped; }
std::string BagRows::format() const { return impl_->storage->format(); }
std::string bag_alignment(const BagMapping& m) {
  std::string s = std::string("time from ") + (m.header_time ? "the JointState header stamps" : "the bag's receive times") +
                  ", seconds from the first state message; joints " ;
  for (std::size_t i = 0; i < m.joints.size(); ++i) s += (i ? ", " : "") + m.joints[i];
  s += " matched by name in " + m.state_topic;
  if (!m.command_topic.empty())
    s += "; tau = the latest " + m.command_topic + " received at or before each " + m.state_topic +
         " message (sample-and-hold)";
  if (!m.reference_topic.empty()) {
    s += "; q_d";
    if (!m.reference_velocities.empty()) s += ", q_d_dot";
    if (!m.reference_accelerations.empty()) s += ", q_d_ddot";
    s += " = " + (m.reference_positions.empty() ? std::string("reference.positions (or desired.positions)") : m.reference_positions);
    if (!m.reference_velocities.empty()) s += ", " + m.reference_velocities;
    if (!m.reference_accelerations.empty()) s += ", " + m.reference_accelerations;
    s += " of the latest " + m.reference_topic + " (sample-and-hold, joints by " + m.reference_names + ")";
  }
  return s;
}

std::string BagRows::alignment() const {
  std::string s = bag_alignment(impl_->map);
  if (!impl_->map.command_topic.empty() || !impl_->map.reference_topic.empty())
    s += ", " + std::to_string(impl_->skipped) + " state messages before the first command/reference skipped";
  return s;
}

long convert_bag(const std::string& bag, const BagMapping& map, const std::string& out_csv) {
  const auto cols = map.columns();
  ColumnMap cm;
  cm.bag = std::make_shared<const BagMapping>(map);
  LogReader r(bag, cols, cm);
  // LogWriter writes whole or not at all: a failed conversion leaves no half-written log.
  long rows = 0;
  LogWriter w(out_csv, cols);
  double t = 0.0;
  std::vector<double> v;
  while (r.next(t, v)) {
    w.row(t, v);
    ++rows;
  }
  w.close();
  return rows;
}

bool BagRows::next(double& time, std::vector<double>& values) {
  auto& d = *impl_;
  const std::size_t n = d.map.joints.size();
  values.resize(d.columns.size());
  BagMessage m;
  while (true) {
    if (!d.storage->next(m)) {
      if (d.file + 1 >= d.files.size()) break;
      d.open(d.file + 1);  // a split bag: its next file
      continue;
    }
    if (m.which == Topic::reference) {
      d.take_reference(m);
      continue;
    }
    if (m.which == Topic::command) {
      try {
        cdr::decode_float64_multi_array(m.data, d.command);
      } catch (const cdr::CdrError& e) {
        throw InputError(d.storage->file() + ": topic " + d.map.command_topic + ", message " + std::to_string(m.index) +
                             " (received " + stamp_text(m.receive_ns) + ")",
                         "(malformed)", std::string("a std_msgs/msg/Float64MultiArray: ") + e.what());
      }
      if (d.command.size() != n)
        throw InputError(d.storage->file() + ": topic " + d.map.command_topic + ", message " + std::to_string(m.index) +
                             " (received " + stamp_text(m.receive_ns) + "): data",
                         std::to_string(d.command.size()) + " values", std::to_string(n) + " (one per joint of bag.joints, in its order)");
      d.have_command = true;
      continue;
    }
    if (m.which != Topic::state) continue;
    d.last_index = m.index;
    d.last_stamp = m.receive_ns;
    try {
      cdr::decode(m.data, d.js);
    } catch (const cdr::CdrError& e) {
      throw InputError(d.where(), "(malformed)", std::string("a sensor_msgs/msg/JointState: ") + e.what());
    }
    const std::int64_t stamp = d.map.header_time ? d.js.stamp.ns() : m.receive_ns;
    d.last_stamp = stamp;
    ++d.state_messages;
    const std::size_t k = d.js.name.size();
    auto short_array = [&](const char* what, std::size_t size) {
      throw InputError(d.where() + ": " + what, std::to_string(size) + " values", std::to_string(k) + " (one per name)");
    };
    if (d.js.position.size() < k) short_array("position", d.js.position.size());
    if (d.map.velocity && d.js.velocity.size() < k) short_array("velocity", d.js.velocity.size());
    if (d.map.effort && d.js.effort.size() < k) short_array("effort", d.js.effort.size());
    if (!d.cached_names || d.js.name != *d.cached_names) {
      d.slot.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const auto it = std::find(d.js.name.begin(), d.js.name.end(), d.map.joints[i]);
        if (it == d.js.name.end()) {
          std::string names;
          for (const auto& s : d.js.name) names += (names.empty() ? "" : ", ") + s;
          throw InputError(d.where() + ": name", "[" + names + "]", "names that include joint \"" + d.map.joints[i] + "\" of bag.joints");
        }
        d.slot[i] = static_cast<std::size_t>(it - d.js.name.begin());
      }
      d.cached_names = d.js.name;
    }
    if ((!d.map.command_topic.empty() && !d.have_command) || (!d.map.reference_topic.empty() && !d.have_reference)) {
      ++d.skipped;
      continue;
    }
    if (!d.have_t0) {
      d.t0 = stamp;
      d.have_t0 = true;
    }
    std::int64_t since = 0;
    if (__builtin_sub_overflow(stamp, d.t0, &since))
      throw InputError(d.where() + ": " + (d.map.header_time ? "header.stamp" : "receive time"), stamp_text(stamp),
                       "a time within 2^63 ns of the first state message's " + stamp_text(d.t0));
    time = static_cast<double>(since) / 1e9;
    std::size_t c = 0;
    for (std::size_t i = 0; i < n; ++i) values[c++] = d.js.position[d.slot[i]];
    if (d.map.velocity)
      for (std::size_t i = 0; i < n; ++i) values[c++] = d.js.velocity[d.slot[i]];
    if (d.map.effort)
      for (std::size_t i = 0; i < n; ++i) values[c++] = d.js.effort[d.slot[i]];
    if (!d.map.command_topic.empty())
      for (std::size_t i = 0; i < n; ++i) values[c++] = d.command[i];
    for (double v : d.reference) values[c++] = v;
    return true;
  }
  if (!d.map.command_topic.empty() && !d.have_command)
    throw InputError(d.map.path + ": command.topic", "\"" + d.map.command_topic + "\"",
                     "a topic with messages in " + d.storage->file() + " (none came; sample-and-hold has nothing to hold)");
  if (!d.map.reference_topic.empty() && !d.have_reference)
    throw InputError(d.map.path + ": reference.topic", "\"" + d.map.reference_topic + "\"",
                     "a topic with messages in " + d.storage->file() + " (none came; sample-and-hold has nothing to hold)");
  if (!d.storage->topics_complete() && d.state_messages == 0) {
    std::string all;
    for (const auto& [t, type] : d.storage->topics()) all += (all.empty() ? "" : ", ") + t;
    throw InputError(d.map.path + ": state.topic", "\"" + d.map.state_topic + "\"", "a topic of " + d.storage->file() + ": " + all);
  }
  return false;
}

}  // namespace sasmc
