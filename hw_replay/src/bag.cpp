// ROS 2 bags as robot logs (bag.hpp): the mapping file, the two storage formats behind one message
// stream, and the rows (JointState by joint name, the command held).
#include "sasmc/hw_replay/bag.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cctype>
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
#include "sasmc/scenarios/toml_read.hpp"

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
  if (!reference_topic.empty()) {
    for (std::size_t i = 1; i <= n; ++i) c.push_back("q_d" + std::to_string(i));
    if (!reference_velocities.empty())
      for (std::size_t i = 1; i <= n; ++i) c.push_back("q_d_dot" + std::to_string(i));
    if (!reference_accelerations.empty())
      for (std::size_t i = 1; i <= n; ++i) c.push_back("q_d_ddot" + std::to_string(i));
  }
  return c;
}

namespace {

using toml_read::line_of;
// A value for a message: strings in quotes, any other value as toml++ prints it.
std::string show(const toml::node& n) { return toml_read::show(n, toml_read::Shown::toml); }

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
    throw InputError(path + ":" + std::to_string(line_of(e)) + ": TOML syntax", "(invalid)",
                     "valid TOML: " + std::string(e.description()));
  }
  auto fail = [&](const toml::node* n, const std::string& key, const std::string& value, const std::string& expected) {
    throw toml_read::located(path, n ? line_of(*n) : 1, key, value, expected);
  };
  BagMapping m;
  m.path = path;
  const std::vector<std::string> tables = {"bag", "state", "command", "reference"};
  for (const auto& [k, v] : root)
    if (std::find(tables.begin(), tables.end(), std::string(k.str())) == tables.end() || !v.is_table())
      fail(&v, std::string(k.str()), show(v), "one of the tables [bag], [state], [command], [reference]");
  auto keys = [&](const char* table, std::initializer_list<std::string_view> allowed) -> const toml::table* {
    const auto* t = root[table].as_table();
    if (!t) return nullptr;
    toml_read::check_keys(path, *t, std::string(table) + ".", allowed,
                          {toml_read::Pick::first_name, toml_read::Shown::toml, "one of the keys of [" + std::string(table) + "]: "});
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
  if (const toml::table* rt = keys("reference", {"topic", "names", "positions", "velocities", "accelerations", "definition"})) {
    const toml::node* t = rt->get("topic");
    if (!t) throw InputError(path + ":1: reference.topic", "(missing)", "the topic of the controller's state (q_d)");
    if (!t->is_string() || t->as_string()->get().empty()) fail(t, "reference.topic", show(*t), "a topic name");
    m.reference_topic = t->as_string()->get();
    if (m.reference_topic == m.state_topic || m.reference_topic == m.command_topic)
      fail(t, "reference.topic", show(*t), "a topic other than state.topic and command.topic");
    auto field = [&](const char* key, std::string& out) {
      if (const toml::node* f = rt->get(key)) {
        const auto* v = f->as_string();
        bool ok = v && !v->get().empty();
        if (ok)
          for (char c : v->get()) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.');
        if (!ok) fail(f, std::string("reference.") + key, show(*f), "a field path of the message, e.g. \"reference.positions\"");
        out = v->get();
      }
    };
    field("names", m.reference_names);
    field("positions", m.reference_positions);
    field("velocities", m.reference_velocities);
    field("accelerations", m.reference_accelerations);
    if (const toml::node* f = rt->get("definition")) {
      if (!f->is_string() || f->as_string()->get().empty()) fail(f, "reference.definition", show(*f), "a ros2msg file name");
      const fs::path d(f->as_string()->get());
      m.reference_definition = d.is_absolute() ? d.string() : (fs::path(path).parent_path() / d).string();
      std::error_code ec;
      if (!fs::is_regular_file(m.reference_definition, ec))
        fail(f, "reference.definition", show(*f),
             "an existing ros2msg file (" + m.reference_definition + (ec ? ": " + ec.message() : std::string(" is missing")) + ")");
    }
  }
  return m;
}

bool is_bag(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) return fs::exists(p / "metadata.yaml", ec);
  const auto ext = p.extension().string();
  return ext == ".mcap" || ext == ".db3";
}

// -- the messages of a bag, whatever its storage ----------------------------------------------------

namespace {

enum class Topic : std::uint8_t { other, state, command, reference };

// The mapping's topics and their roles.
struct Wanted {
  std::string state, command, reference;
  Topic role(std::string_view topic) const {
    if (topic == state) return Topic::state;
    if (!command.empty() && topic == command) return Topic::command;
    if (!reference.empty() && topic == reference) return Topic::reference;
    return Topic::other;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> v = {state};
    if (!command.empty()) v.push_back(command);
    if (!reference.empty()) v.push_back(reference);
    return v;
  }
  // The type a role's messages are decoded as ("" for the reference: any type, by its definition).
  static const char* type_of(Topic t) {
    return t == Topic::state ? "sensor_msgs/msg/JointState" : t == Topic::command ? "std_msgs/msg/Float64MultiArray" : "";
  }
  // A topic of the mapping must carry its role's type: the decoders would otherwise read the bytes
  // of another type as theirs. Checked once per topic (db3) or channel (MCAP), whether or not the
  // bag announces its topics up front.
  static void check_type(const std::string& file, std::string_view topic, Topic role, const std::string& type) {
    const std::string expected = type_of(role);
    if (!expected.empty() && type != expected)
      throw InputError(file + ": topic " + std::string(topic), type.empty() ? std::string("(no type)") : "type " + type, expected);
  }
};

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
  // The ros2msg definition of a topic's type as the bag carries it ("" when it has none).
  virtual std::string definition(const std::string& topic) const = 0;
};

class McapStorage : public Storage {
 public:
  McapStorage(const std::string& path, Wanted wanted) : r_(path), wanted_(std::move(wanted)) {}
  bool next(BagMessage& m) override {
    mcap::Message msg;
    try {
      if (!r_.next(msg)) return false;
    } catch (const mcap::McapError& e) {
      throw InputError(e.what(), "(malformed)", "a valid MCAP file (https://mcap.dev/spec)");
    }
    // Per channel once: its topic's role and type (the reader refuses a channel redefined otherwise).
    if (msg.channel >= role_.size()) role_.resize(msg.channel + 1u, nullptr);
    const Role* role = role_[msg.channel];
    if (!role) {
      const auto& ch = r_.channels().at(msg.channel);
      const Topic which = wanted_.role(ch.topic);
      if (which != Topic::other) {
        if (ch.message_encoding != "cdr")
          throw InputError(r_.path() + ": topic " + ch.topic, "message encoding \"" + ch.message_encoding + "\"", "\"cdr\" (ROS 2)");
        Wanted::check_type(r_.path(), ch.topic, which, ch.schema_name());
        // Channels of one topic with different schemas: one definition could not read both.
        const auto [seen, added] = schema_of_.try_emplace(ch.topic, ch.schema);
        if (!added && seen->second != ch.schema &&
            (!seen->second || !ch.schema || seen->second->name != ch.schema->name || seen->second->data != ch.schema->data))
          throw InputError(r_.path() + ": channel " + std::to_string(ch.id) + " of topic " + ch.topic,
                           "schema " + (ch.schema ? ch.schema->name : std::string("(none)")),
                           "the schema of the topic's other channels (" + (seen->second ? seen->second->name : std::string("none")) + ")");
      }
      roles_.push_back({which, &ch});
      role = role_[msg.channel] = &roles_.back();
    }
    const auto& c = *role->channel;
    if (msg.log_time > static_cast<std::uint64_t>(INT64_MAX))
      throw InputError(r_.path() + ": message " + std::to_string(msg.index) + " on topic " + c.topic + ": log_time",
                       std::to_string(msg.log_time) + " ns", "at most 2^63 - 1 ns (a receive time this reader can subtract)");
    m.which = role->which;
    m.topic = c.topic;
    m.data = msg.data;
    m.receive_ns = static_cast<std::int64_t>(msg.log_time);
    m.index = msg.index;
    return true;
  }
  std::map<std::string, std::string> topics() const override {
    std::map<std::string, std::string> t;
    for (const auto& [id, c] : r_.channels()) t[c.topic] = c.schema_name();
    for (const auto& [topic, schema] : schema_of_) t[topic] = schema ? schema->name : std::string();
    return t;
  }
  bool topics_complete() const override { return r_.has_summary(); }
  std::string format() const override { return "MCAP"; }
  std::string file() const override { return r_.path(); }
  std::string definition(const std::string& topic) const override {
    // The schema of the topic's channels that carry messages (checked alike), else of any channel.
    if (const auto it = schema_of_.find(topic); it != schema_of_.end())
      return it->second && it->second->encoding == "ros2msg" ? it->second->data : "";
    for (const auto& [id, c] : r_.channels())
      if (c.topic == topic && c.schema_encoding() == "ros2msg") return c.schema_data();
    return "";
  }

 private:
  struct Role {
    Topic which;
    const mcap::Channel* channel;
  };
  mcap::Reader r_;
  Wanted wanted_;
  std::deque<Role> roles_;              // stable addresses
  std::vector<const Role*> role_;      // channel id -> its role (null: not seen yet)
  std::map<std::string, std::shared_ptr<const mcap::Schema>> schema_of_;  // a mapped topic -> its channels' schema
};

// SQLite handles owned, so that a constructor that throws half-way closes what it opened.
struct DbCloser {
  void operator()(sqlite3* d) const noexcept { sqlite3_close(d); }
};
struct StmtFinalizer {
  void operator()(sqlite3_stmt* s) const noexcept { sqlite3_finalize(s); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalizer>;
using Db = std::unique_ptr<sqlite3, DbCloser>;

// A bag comes from elsewhere: opened read-only as SQLite advises for untrusted database files
// (https://www.sqlite.org/security.html). Defensive mode (no writes to the schema or pages even
// through pragmas), no functions or virtual tables from the schema (views, triggers, generated
// columns) unless innocuous (trusted_schema off), each b-tree cell's size checked as it is read (a
// corrupt page is an error, not a read out of bounds), and no memory map: a mapped file that is
// truncated while read is a SIGBUS, a read() past its end a short read, an error. PRAGMA
// quick_check is not run: it reads the whole file before the first message (a second pass over a
// bag of gigabytes), and the checks above catch the corruption the reader would meet.
Db open_untrusted(const std::string& path) {
  sqlite3* raw = nullptr;
  // One thread per connection (no mutexes).
  const int rc_open = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr);
  Db db(raw);  // closed on every path, also when the open failed
  auto fail = [&](const std::string& why) {
    throw InputError(path, "(a .db3 file)", "a rosbag2 sqlite3 bag: it " + why + " (" + (raw ? sqlite3_errmsg(raw) : "out of memory") + ")");
  };
  if (rc_open != SQLITE_OK) fail("cannot be opened");
  if (sqlite3_db_config(raw, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr) != SQLITE_OK ||
      sqlite3_db_config(raw, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr) != SQLITE_OK)
    fail("cannot be opened defensively");
  for (const char* pragma : {"PRAGMA trusted_schema = OFF", "PRAGMA cell_size_check = ON", "PRAGMA mmap_size = 0"})
    if (sqlite3_exec(raw, pragma, nullptr, nullptr, nullptr) != SQLITE_OK) fail(std::string("refuses \"") + pragma + "\"");
  return db;
}

class Db3Storage : public Storage {
 public:
  Db3Storage(const std::string& path, const Wanted& wanted) : path_(path) {
    db_ = open_untrusted(path);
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
      version_ = sqlite3_step(s.get()) == SQLITE_ROW ? sqlite3_column_int64(s.get(), 0) : -1;
      if (version_ < 3 || version_ > 4)
        throw InputError(path + ": schema.schema_version", std::to_string(version_),
                         "3 or 4 (rosbag2's sqlite3 schemas read here: 2 without a schema table, 3 Humble, 4 Iron on)");
    } else {
      version_ = 2;
    }
    const Stmt s = prepare("SELECT id, name, type, serialization_format FROM topics");
    int rc = 0;
    while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
      // Ids are SQLite integers (64-bit): read as such, or two topics whose ids differ above bit 31 merge.
      const std::int64_t id = sqlite3_column_int64(s.get(), 0);
      const std::string name = text(s.get(), 1), type = text(s.get(), 2), format = text(s.get(), 3);
      const Topic role = wanted.role(name);
      if (!names_.emplace(id, std::pair{name, role}).second)
        throw InputError(path + ": topics.id", std::to_string(id), "each topic id once");
      const auto [t, added] = topics_.emplace(name, type);
      if (role != Topic::other) {
        if (!added && t->second != type)
          throw InputError(path + ": topic " + name, "types " + t->second + " and " + type, "one type per topic");
        if (format != "cdr")
          throw InputError(path + ": topic " + name, "serialization format \"" + format + "\"", "\"cdr\" (ROS 2)");
        Wanted::check_type(path, name, role, type);
        ids_ += (ids_.empty() ? "" : ",") + std::to_string(id);
      }
    }
    if (rc != SQLITE_DONE) fail("topics: " + err());
    if (version_ >= 4 && has_table("message_definitions")) {  // schema 4: the types' definitions
      const Stmt d = prepare("SELECT topic_type, encoding, encoded_message_definition FROM message_definitions");
      while (sqlite3_step(d.get()) == SQLITE_ROW)
        if (text(d.get(), 1) == "ros2msg") definitions_[text(d.get(), 0)] = text(d.get(), 2);
    }
    msgs_ = prepare(("SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN (" + (ids_.empty() ? "-1" : ids_) +
                     ") ORDER BY timestamp, id").c_str());
  }
  bool next(BagMessage& m) override {
    sqlite3_stmt* const q = msgs_.get();
    const int rc = sqlite3_step(q);
    if (rc == SQLITE_DONE) return false;
    if (rc != SQLITE_ROW) fail("messages: " + err());
    const auto it = names_.find(sqlite3_column_int64(q, 0));
    if (it == names_.end()) fail("messages: a topic_id the query did not ask for");  // the query selects by id
    const auto& [name, which] = it->second;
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
  std::string definition(const std::string& topic) const override {
    const auto t = topics_.find(topic);
    if (t == topics_.end()) return "";
    const auto d = definitions_.find(t->second);
    return d == definitions_.end() ? "" : d->second;
  }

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
  Db db_;  // declared before the statement: finalized first
  Stmt msgs_;
  std::int64_t version_ = 0;
  long index_ = 0;
  std::string ids_;
  std::map<std::string, std::string> topics_;
  std::map<std::string, std::string> definitions_;  // type -> ros2msg text (schema 4)
  std::map<std::int64_t, std::pair<std::string, Topic>> names_;
};

// A metadata.yaml is a few kB (a split bag's file names, its topics); anything near this is not one.
constexpr std::uintmax_t kMaxMetadata = std::uintmax_t{16} << 20;

// A name from metadata.yaml, confined to the bag folder: relative, no ".." once normalised, and
// (through symbolic links) still inside the folder. The file comes from elsewhere and must not make
// the reader open files outside the bag.
std::string confined(const fs::path& folder, const std::string& name, const std::string& key) {
  const fs::path rel(name);
  const std::string value = "\"" + name + "\"";
  if (name.empty() || rel.is_absolute() || rel.has_root_name() || rel.has_root_directory())
    throw InputError(key, value, "a file name relative to the bag folder (not an absolute path)");
  const fs::path norm = rel.lexically_normal();
  if (norm.empty() || *norm.begin() == ".." || norm == ".")
    throw InputError(key, value, "a file inside the bag folder (no .. out of it)");
  const fs::path f = folder / norm;
  std::error_code ec1, ec2;
  const fs::path base = fs::weakly_canonical(folder, ec1), target = fs::weakly_canonical(f, ec2);
  if (!ec1 && !ec2) {
    const auto rel_to = target.lexically_relative(base);
    if (rel_to.empty() || *rel_to.begin() == ".." || rel_to == ".")
      throw InputError(key, value, "a file inside the bag folder (it resolves to " + target.string() + ", through a symbolic link)");
  }
  return f.string();
}

std::string yaml_where(const std::string& meta, const YAML::Mark& m) {
  return m.is_null() ? meta : meta + ":" + std::to_string(m.line + 1);
}

// A bag's files: the file itself, or a bag folder's (metadata.yaml, read with yaml-cpp), in its order.
std::vector<std::string> bag_files(const std::string& path, bool& is_mcap) {
  const fs::path p(path);
  std::error_code dir_ec;
  if (!fs::is_directory(p, dir_ec)) {
    is_mcap = p.extension() == ".mcap";
    std::error_code ec;
    if (!fs::exists(p, ec)) throw InputError(path, "(missing)", "an existing bag (.mcap, .db3, or a folder with metadata.yaml)");
    return {path};
  }
  const std::string meta = (p / "metadata.yaml").string();
  std::error_code ec;
  const auto size = fs::file_size(meta, ec);
  if (ec) throw InputError(meta, "(unreadable: " + ec.message() + ")", "rosbag2's metadata.yaml");
  if (size > kMaxMetadata)
    throw InputError(meta, std::to_string(size) + " bytes", "rosbag2's metadata.yaml (at most " + std::to_string(kMaxMetadata >> 20) + " MiB)");
  // Every access to the parsed tree can throw (a subscript of a scalar, a conversion of a map): one
  // try around all of it, each error located.
  try {
    const YAML::Node top = YAML::LoadFile(meta);
    if (!top.IsMap()) throw InputError(meta, "(not a mapping)", "rosbag2's metadata.yaml (rosbag2_bagfile_information: ...)");
    const YAML::Node y = top["rosbag2_bagfile_information"];
    if (!y) throw InputError(meta, "(no rosbag2_bagfile_information)", "rosbag2's metadata.yaml");
    if (!y.IsMap()) throw InputError(yaml_where(meta, y.Mark()) + ": rosbag2_bagfile_information", "(not a mapping)", "rosbag2's metadata.yaml");
    const YAML::Node id = y["storage_identifier"];
    if (id && !id.IsScalar()) throw InputError(yaml_where(meta, id.Mark()) + ": storage_identifier", "(not a scalar)", "sqlite3 or mcap");
    const std::string storage = id ? id.Scalar() : "";
    if (storage != "sqlite3" && storage != "mcap")
      throw InputError(meta + ": storage_identifier", "\"" + storage + "\"", "sqlite3 or mcap");
    const YAML::Node files = y["relative_file_paths"];
    if (!files || !files.IsSequence() || files.size() == 0)
      throw InputError(meta + ": relative_file_paths", files && files.IsSequence() ? "[]" : "(missing)",
                       "the bag's files, one or more (a split bag lists them in recording order)");
    is_mcap = storage == "mcap";
    std::vector<std::string> out;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::string key = yaml_where(meta, files[i].Mark()) + ": relative_file_paths[" + std::to_string(i) + "]";
      if (!files[i].IsScalar()) throw InputError(key, "(not a file name)", "a file name");
      const std::string name = files[i].Scalar();
      const std::string f = confined(p, name, key);
      std::error_code fec;  // a name the file system refuses (too long, say) is this entry's error, not a throw
      if (!fs::is_regular_file(f, fec))
        throw InputError(key, "\"" + name + "\"",
                         "a file of the bag folder (" + f + (fec ? ": " + fec.message() : std::string(" is missing")) + ")");
      out.push_back(f);
    }
    return out;
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_where(meta, e.mark), "(YAML)", "rosbag2's metadata.yaml: " + e.msg);
  }
}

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
    if (is_mcap) storage = std::make_unique<McapStorage>(files[i], wanted);
    else storage = std::make_unique<Db3Storage>(files[i], wanted);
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

std::map<std::string, long long> db3_open_settings(const std::string& db3) {
  const Db db = open_untrusted(db3);
  std::map<std::string, long long> out;
  int defensive = -1, trusted = -1;
  sqlite3_db_config(db.get(), SQLITE_DBCONFIG_DEFENSIVE, -1, &defensive);
  sqlite3_db_config(db.get(), SQLITE_DBCONFIG_TRUSTED_SCHEMA, -1, &trusted);
  out["defensive"] = defensive;
  out["trusted_schema (db_config)"] = trusted;
  for (const char* p : {"trusted_schema", "cell_size_check", "mmap_size"}) {
    sqlite3_stmt* raw = nullptr;
    sqlite3_prepare_v2(db.get(), ("PRAGMA " + std::string(p)).c_str(), -1, &raw, nullptr);
    const Stmt s(raw);
    out[p] = raw && sqlite3_step(raw) == SQLITE_ROW ? sqlite3_column_int64(raw, 0) : -1;
  }
  return out;
}

}  // namespace sasmc
