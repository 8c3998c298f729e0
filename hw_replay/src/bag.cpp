// ROS 2 bags as robot logs (bag.hpp): the mapping file, the two storage formats behind one message
// stream, and the rows (JointState by joint name, the command held).
#include "sasmc/hw_replay/bag.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <deque>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>

#include <toml++/toml.h>
#include <yaml-cpp/yaml.h>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/cdr.hpp"
#include "sasmc/hw_replay/log_csv.hpp"
#include "sasmc/hw_replay/mcap.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc {
namespace fs = std::filesystem;

// -- the mapping ------------------------------------------------------------------------------------

std::vector<std::string> BagMapping::columns() const {
  std::vector<std::string> c;
  const auto n = joints.size();
  for (std::size_t i = 1; i <= n; ++i) c.push_back("q" + std::to_string(i));
  if (velocity)
    for (std::size_t i = 1; i <= n; ++i) c.push_back("q_dot" + std::to_string(i));
  if (effort)
    for (std::size_t i = 1; i <= n; ++i) c.push_back("tau_meas" + std::to_string(i));
  if (!command_topic.empty())
    for (std::size_t i = 1; i <= n; ++i) c.push_back("tau" + std::to_string(i));
  return c;
}

namespace {

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string show(const toml::node& n) {
  std::ostringstream os;
  if (const auto* s = n.as_string()) os << '"' << s->get() << '"';
  else os << toml::node_view<const toml::node>(n);
  return os.str();
}

}  // namespace

BagMapping load_bag_mapping(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "(cannot open)", "a readable bag mapping file (TOML)");
  std::ostringstream text;
  text << in.rdbuf();
  check_toml_text(text.str(), path);
  toml::table root;
  try {
    root = toml::parse(text.str(), path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": TOML syntax", "(invalid)",
                     "valid TOML: " + std::string(e.description()));
  }
  auto fail = [&](const toml::node* n, const std::string& key, const std::string& value, const std::string& expected) {
    throw InputError(path + ":" + std::to_string(n ? line_of(*n) : 1) + ": " + key, value, expected);
  };
  BagMapping m;
  m.path = path;
  const std::vector<std::string> tables = {"bag", "state", "command"};
  for (const auto& [k, v] : root)
    if (std::find(tables.begin(), tables.end(), std::string(k.str())) == tables.end() || !v.is_table())
      fail(&v, std::string(k.str()), show(v), "one of the tables [bag], [state], [command]");
  auto keys = [&](const char* table, std::initializer_list<std::string_view> allowed) -> const toml::table* {
    const auto* t = root[table].as_table();
    if (!t) return nullptr;
    for (const auto& [k, v] : *t)
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
        std::string all;
        for (const auto a : allowed) all += (all.empty() ? "" : ", ") + std::string(a);
        fail(&v, std::string(table) + "." + std::string(k.str()), show(v), "one of the keys of [" + std::string(table) + "]: " + all);
      }
    return t;
  };
  const toml::table* bag = keys("bag", {"joints", "time"});
  if (!bag) throw InputError(path + ":1: bag", "(missing)", "a [bag] table with joints = [...] (the model's joints, in its order)");
  const toml::node* j = bag->get("joints");
  if (!j) throw InputError(path + ":1: bag.joints", "(missing)", "the model's joint names, in its order");
  const auto* ja = j->as_array();
  if (!ja || ja->empty()) fail(j, "bag.joints", show(*j), "a non-empty array of joint names");
  for (const auto& e : *ja) {
    if (!e.is_string() || e.as_string()->get().empty()) fail(j, "bag.joints", show(*j), "an array of non-empty strings");
    if (std::find(m.joints.begin(), m.joints.end(), e.as_string()->get()) != m.joints.end())
      fail(j, "bag.joints", show(*j), "each joint once");
    m.joints.push_back(e.as_string()->get());
  }
  if (const toml::node* t = bag->get("time")) {
    const auto* s = t->as_string();
    if (!s || (s->get() != "header" && s->get() != "receive"))
      fail(t, "bag.time", show(*t), "\"header\" (the JointState's header.stamp) or \"receive\" (the bag's receive time)");
    m.header_time = s->get() == "header";
  }
  const toml::table* st = keys("state", {"topic", "velocity", "effort"});
  if (st) {
    if (const toml::node* t = st->get("topic")) {
      if (!t->is_string() || t->as_string()->get().empty()) fail(t, "state.topic", show(*t), "a topic name");
      m.state_topic = t->as_string()->get();
    }
    for (const char* k : {"velocity", "effort"})
      if (const toml::node* t = st->get(k)) {
        if (!t->is_boolean()) fail(t, std::string("state.") + k, show(*t), "true or false");
        (std::string_view(k) == "velocity" ? m.velocity : m.effort) = t->as_boolean()->get();
      }
  }
  if (const toml::table* ct = keys("command", {"topic"})) {
    const toml::node* t = ct->get("topic");
    if (!t) throw InputError(path + ":1: command.topic", "(missing)", "the command topic (std_msgs/msg/Float64MultiArray)");
    if (!t->is_string() || t->as_string()->get().empty()) fail(t, "command.topic", show(*t), "a topic name");
    m.command_topic = t->as_string()->get();
    if (m.command_topic == m.state_topic) fail(t, "command.topic", show(*t), "a topic other than state.topic");
  }
  return m;
}

bool is_bag(const std::string& path) {
  const fs::path p(path);
  if (fs::is_directory(p)) return fs::exists(p / "metadata.yaml");
  const auto ext = p.extension().string();
  return ext == ".mcap" || ext == ".db3";
}

// -- the messages of a bag, whatever its storage ----------------------------------------------------

namespace {

enum class Topic : std::uint8_t { other, state, command };

struct BagMessage {
  Topic which = Topic::other;  // the mapping's state or command topic
  std::string_view topic;
  std::string_view data;
  std::int64_t receive_ns = 0;
  long index = 0;  // in the bag's order
};

class Storage {
 public:
  virtual ~Storage() = default;
  virtual bool next(BagMessage& m) = 0;
  // topic -> type, as far as the bag says before the messages (all for .db3; MCAP: its summary).
  virtual std::map<std::string, std::string> topics() const = 0;
  virtual bool topics_complete() const = 0;
  virtual std::string format() const = 0;
  virtual std::string file() const = 0;
};

class McapStorage : public Storage {
 public:
  McapStorage(const std::string& path, std::string state, std::string command)
      : r_(path), state_(std::move(state)), command_(std::move(command)) {}
  bool next(BagMessage& m) override {
    mcap::Message msg;
    try {
      if (!r_.next(msg)) return false;
    } catch (const mcap::McapError& e) {
      throw InputError(e.what(), "(malformed)", "a valid MCAP file (https://mcap.dev/spec)");
    }
    // Per channel once: its topic's role (a channel's record does not change once defined).
    if (msg.channel >= role_.size()) role_.resize(msg.channel + 1u, nullptr);
    const Role* role = role_[msg.channel];
    if (!role) {
      const auto& c = r_.channels().at(msg.channel);
      roles_.push_back({c.topic == state_ ? Topic::state : c.topic == command_ && !command_.empty() ? Topic::command : Topic::other, &c});
      role = role_[msg.channel] = &roles_.back();
    }
    const auto& c = *role->channel;
    if (role->which != Topic::other && c.message_encoding != "cdr")
      throw InputError(r_.path() + ": topic " + c.topic, "message encoding \"" + c.message_encoding + "\"", "\"cdr\" (ROS 2)");
    m.which = role->which;
    m.topic = c.topic;
    m.data = msg.data;
    m.receive_ns = static_cast<std::int64_t>(msg.log_time);
    m.index = msg.index;
    return true;
  }
  std::map<std::string, std::string> topics() const override {
    std::map<std::string, std::string> t;
    for (const auto& [id, c] : r_.channels()) t[c.topic] = c.schema_name;
    return t;
  }
  bool topics_complete() const override { return r_.has_summary(); }
  std::string format() const override { return "MCAP"; }
  std::string file() const override { return r_.path(); }

 private:
  struct Role {
    Topic which;
    const mcap::Channel* channel;
  };
  mcap::Reader r_;
  std::string state_, command_;
  std::deque<Role> roles_;              // stable addresses
  std::vector<const Role*> role_;      // channel id -> its role (null: not seen yet)
};

// SQLite handles owned, so that a constructor that throws half-way closes what it opened.
struct DbCloser {
  void operator()(sqlite3* d) const noexcept { sqlite3_close(d); }
};
struct StmtFinalizer {
  void operator()(sqlite3_stmt* s) const noexcept { sqlite3_finalize(s); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalizer>;

class Db3Storage : public Storage {
 public:
  Db3Storage(const std::string& path, const std::vector<std::string>& wanted) : path_(path) {
    sqlite3* raw = nullptr;
    const int rc_open = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
    db_.reset(raw);  // closed on every path, also when the open failed
    if (rc_open != SQLITE_OK) fail("cannot be opened: " + err());
    auto has_table = [&](const char* name) {
      const Stmt s = prepare("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
      sqlite3_bind_text(s.get(), 1, name, -1, SQLITE_STATIC);
      const int rc = sqlite3_step(s.get());
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) fail("is not a SQLite database (" + err() + ")");
      return rc == SQLITE_ROW;
    };
    if (!has_table("topics") || !has_table("messages"))
      fail("is not a rosbag2 sqlite3 bag (no topics and messages tables)");
    if (has_table("schema")) {
      const Stmt s = prepare("SELECT schema_version FROM schema");
      version_ = sqlite3_step(s.get()) == SQLITE_ROW ? sqlite3_column_int(s.get(), 0) : -1;
      if (version_ < 3 || version_ > 4)
        throw InputError(path + ": schema.schema_version", std::to_string(version_),
                         "3 or 4 (rosbag2's sqlite3 schemas read here: 2 without a schema table, 3 Humble, 4 Iron on)");
    } else {
      version_ = 2;
    }
    const Stmt s = prepare("SELECT id, name, type, serialization_format FROM topics");
    while (sqlite3_step(s.get()) == SQLITE_ROW) {
      const int id = sqlite3_column_int(s.get(), 0);
      const std::string name = text(s.get(), 1), type = text(s.get(), 2), format = text(s.get(), 3);
      topics_[name] = type;
      names_[id] = {name, !wanted.empty() && name == wanted[0] ? Topic::state : wanted.size() > 1 && name == wanted[1] ? Topic::command : Topic::other};
      if (std::find(wanted.begin(), wanted.end(), name) != wanted.end()) {
        if (format != "cdr")
          throw InputError(path + ": topic " + name, "serialization format \"" + format + "\"", "\"cdr\" (ROS 2)");
        ids_ += (ids_.empty() ? "" : ",") + std::to_string(id);
      }
    }
    msgs_ = prepare(("SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN (" + (ids_.empty() ? "-1" : ids_) +
                     ") ORDER BY timestamp, id").c_str());
  }
  bool next(BagMessage& m) override {
    sqlite3_stmt* const q = msgs_.get();
    const int rc = sqlite3_step(q);
    if (rc == SQLITE_DONE) return false;
    if (rc != SQLITE_ROW) fail("messages: " + err());
    const auto& [name, which] = names_.at(sqlite3_column_int(q, 0));
    m.topic = name;
    m.which = which;
    m.receive_ns = sqlite3_column_int64(q, 1);
    const void* blob = sqlite3_column_blob(q, 2);
    m.data = std::string_view(static_cast<const char*>(blob), static_cast<std::size_t>(sqlite3_column_bytes(q, 2)));
    m.index = index_++;
    return true;
  }
  std::map<std::string, std::string> topics() const override { return topics_; }
  bool topics_complete() const override { return true; }
  std::string format() const override { return "rosbag2 sqlite3, schema " + std::to_string(version_); }
  std::string file() const override { return path_; }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw InputError(path_, "(a .db3 file)", "a rosbag2 sqlite3 bag: it " + why); }
  std::string err() const { return db_ ? sqlite3_errmsg(db_.get()) : "out of memory"; }
  Stmt prepare(const char* sql) {
    sqlite3_stmt* s = nullptr;
    const int rc = sqlite3_prepare_v2(db_.get(), sql, -1, &s, nullptr);
    Stmt owned(s);
    if (rc != SQLITE_OK) fail("has an unexpected layout (" + err() + ")");
    return owned;
  }
  static std::string text(sqlite3_stmt* s, int c) {
    const auto* t = sqlite3_column_text(s, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::string path_;
  std::unique_ptr<sqlite3, DbCloser> db_;  // declared before the statement: finalized first
  Stmt msgs_;
  int version_ = 0;
  long index_ = 0;
  std::string ids_;
  std::map<std::string, std::string> topics_;
  std::map<int, std::pair<std::string, Topic>> names_;
};

// A bag folder (metadata.yaml): its storage and file, read with yaml-cpp.
std::string bag_file(const std::string& path, bool& is_mcap) {
  const fs::path p(path);
  if (!fs::is_directory(p)) {
    is_mcap = p.extension() == ".mcap";
    if (!fs::exists(p)) throw InputError(path, "(missing)", "an existing bag (.mcap, .db3, or a folder with metadata.yaml)");
    return path;
  }
  const std::string meta = (p / "metadata.yaml").string();
  YAML::Node y;
  try {
    y = YAML::LoadFile(meta)["rosbag2_bagfile_information"];
  } catch (const YAML::Exception& e) {
    throw InputError(meta + ":" + std::to_string(e.mark.line + 1), "(YAML syntax)", e.msg);
  }
  if (!y) throw InputError(meta, "(no rosbag2_bagfile_information)", "rosbag2's metadata.yaml");
  const std::string storage = y["storage_identifier"] ? y["storage_identifier"].as<std::string>() : "";
  if (storage != "sqlite3" && storage != "mcap")
    throw InputError(meta + ": storage_identifier", "\"" + storage + "\"", "sqlite3 or mcap");
  const auto files = y["relative_file_paths"];
  if (!files || !files.IsSequence() || files.size() != 1)
    throw InputError(meta + ": relative_file_paths", files && files.IsSequence() ? std::to_string(files.size()) + " files" : "(missing)",
                     "one file (split bags: replay each file)");
  is_mcap = storage == "mcap";
  return (p / files[0].as<std::string>()).string();
}

std::string stamp_text(std::int64_t ns) { return std::to_string(ns) + " ns"; }

}  // namespace

// -- the rows ---------------------------------------------------------------------------------------

struct BagRows::Impl {
  BagMapping map;
  std::unique_ptr<Storage> storage;
  std::vector<std::string> columns;
  cdr::JointState js;
  std::vector<std::string> cached_names;   // the names the index below is for
  std::vector<std::size_t> slot;           // model joint i -> index in the message's arrays
  std::vector<double> command;
  bool have_command = false;
  bool have_t0 = false;
  std::int64_t t0 = 0;
  long skipped = 0, state_messages = 0, last_index = -1;
  std::int64_t last_stamp = 0;

  std::string where() const {
    return storage->file() + ": topic " + map.state_topic + ", message " + std::to_string(last_index) + " (stamp " +
           stamp_text(last_stamp) + ")";
  }
};

BagRows::BagRows(const std::string& bag, const BagMapping& map) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.map = map;
  d.columns = map.columns();
  bool is_mcap = false;
  const std::string file = bag_file(bag, is_mcap);
  std::vector<std::string> wanted = {map.state_topic};
  if (!map.command_topic.empty()) wanted.push_back(map.command_topic);
  if (is_mcap) d.storage = std::make_unique<McapStorage>(file, map.state_topic, map.command_topic);
  else d.storage = std::make_unique<Db3Storage>(file, wanted);
  if (d.storage->topics_complete()) {
    const auto topics = d.storage->topics();
    std::string all;
    for (const auto& [t, type] : topics) all += (all.empty() ? "" : ", ") + t + " (" + type + ")";
    auto expect = [&](const std::string& topic, const std::string& type, const char* key) {
      const auto it = topics.find(topic);
      if (it == topics.end())
        throw InputError(map.path + ": " + key, "\"" + topic + "\"", "a topic of " + file + ": " + all);
      if (!it->second.empty() && it->second != type)
        throw InputError(file + ": topic " + topic, "type " + it->second, type);
    };
    expect(map.state_topic, "sensor_msgs/msg/JointState", "state.topic");
    if (!map.command_topic.empty()) expect(map.command_topic, "std_msgs/msg/Float64MultiArray", "command.topic");
  }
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
  return s;
}

std::string BagRows::alignment() const {
  std::string s = bag_alignment(impl_->map);
  if (!impl_->map.command_topic.empty()) s += ", " + std::to_string(impl_->skipped) + " state messages before the first command skipped";
  return s;
}

long convert_bag(const std::string& bag, const BagMapping& map, const std::string& out_csv) {
  const auto cols = map.columns();
  ColumnMap cm;
  cm.bag = std::make_shared<const BagMapping>(map);
  LogReader r(bag, cols, cm);
  // Written to a temporary name and renamed at the end: a failed conversion leaves no half-written log.
  const std::string tmp = out_csv + ".partial";
  long rows = 0;
  try {
    LogWriter w(tmp, cols);
    double t = 0.0;
    std::vector<double> v;
    while (r.next(t, v)) {
      w.row(t, v);
      ++rows;
    }
    w.close();
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, out_csv);
  return rows;
}

bool BagRows::next(double& time, std::vector<double>& values) {
  auto& d = *impl_;
  const std::size_t n = d.map.joints.size();
  values.resize(d.columns.size());
  BagMessage m;
  while (d.storage->next(m)) {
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
    if (d.js.name != d.cached_names) {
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
    if (!d.map.command_topic.empty() && !d.have_command) {
      ++d.skipped;
      continue;
    }
    if (!d.have_t0) {
      d.t0 = stamp;
      d.have_t0 = true;
    }
    time = static_cast<double>(stamp - d.t0) / 1e9;
    std::size_t c = 0;
    for (std::size_t i = 0; i < n; ++i) values[c++] = d.js.position[d.slot[i]];
    if (d.map.velocity)
      for (std::size_t i = 0; i < n; ++i) values[c++] = d.js.velocity[d.slot[i]];
    if (d.map.effort)
      for (std::size_t i = 0; i < n; ++i) values[c++] = d.js.effort[d.slot[i]];
    if (!d.map.command_topic.empty())
      for (std::size_t i = 0; i < n; ++i) values[c++] = d.command[i];
    return true;
  }
  if (!d.map.command_topic.empty() && !d.have_command)
    throw InputError(d.map.path + ": command.topic", "\"" + d.map.command_topic + "\"",
                     "a topic with messages in " + d.storage->file() + " (none came; sample-and-hold has nothing to hold)");
  if (!d.storage->topics_complete() && d.state_messages == 0) {
    std::string all;
    for (const auto& [t, type] : d.storage->topics()) all += (all.empty() ? "" : ", ") + t;
    throw InputError(d.map.path + ": state.topic", "\"" + d.map.state_topic + "\"", "a topic of " + d.storage->file() + ": " + all);
  }
  return false;
}

}  // namespace sasmc
