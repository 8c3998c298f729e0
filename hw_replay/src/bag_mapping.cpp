// ROS 2 bags (bag.hpp): the mapping file (TOML, read with toml++) that names the model's joints and
// the bag's topics, the columns it gives, and is_bag. The storage is in bag_storage.cpp, the rows in
// bag.cpp.
#include "sasmc/hw_replay/bag.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include <toml++/toml.h>

#include "sasmc/core/errors.hpp"
#include "sasmc/scenarios/scenario.hpp"
#include "sasmc/scenarios/toml_read.hpp"

namespace sasmc {
namespace fs = std::filesystem;

// -- the mapping ------------------------------------------------------------------------------------

// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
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
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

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

}  // namespace sasmc
