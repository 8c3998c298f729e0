// ROS 2 bags: the storage behind one message stream (bag_storage.hpp): MCAP files, rosbag2 sqlite3
// files (.db3, opened as SQLite advises for files from elsewhere), and a bag folder's metadata.yaml
// with its split bag's files; db3_open_settings (bag.hpp) for the tests.
#include "bag_storage.hpp"

#include <sqlite3.h>

#include <deque>
#include <filesystem>
#include <map>

#include <yaml-cpp/yaml.h>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/bag.hpp"
#include "sasmc/hw_replay/mcap.hpp"

namespace sasmc {
namespace fs = std::filesystem;
using namespace bag_detail;

namespace {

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

}  // namespace

namespace bag_detail {

std::unique_ptr<Storage> open_storage(const std::string& file, bool is_mcap, const Wanted& wanted) {
  if (is_mcap) return std::make_unique<McapStorage>(file, wanted);
  return std::make_unique<Db3Storage>(file, wanted);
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

}  // namespace bag_detail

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
