#include "sasmc/hw_replay/column_map_toml.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "sasmc/core/errors.hpp"
#include "sasmc/scenarios/scenario.hpp"
#include "sasmc/scenarios/toml_read.hpp"

namespace sasmc {

namespace {

bool logical_name(const std::string& k) {
  if (k == "dt_ctrl") return true;
  for (const char* base : {"q_dot", "q_d_ddot", "q_d_dot", "q_d", "q", "tau_meas", "tau", "u", "xi", "beta_hat_E", "z"}) {
    const std::string b = base;
    if (k.size() > b.size() && k.compare(0, b.size(), b) == 0) {
      const std::string idx = k.substr(b.size());
      if (idx[0] != '0' && std::all_of(idx.begin(), idx.end(), [](unsigned char c) { return std::isdigit(c); }))
        return true;
    }
  }
  return false;
}

// "PATH:LINE: KEY", the field of a located message.
std::string at(const std::string& path, const toml::node& n, const std::string& key) {
  return path + ":" + std::to_string(toml_read::line_of(n)) + ": " + key;
}

}  // namespace

ColumnMap load_column_map(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "(cannot open)", "a readable column map file (TOML)");
  std::ostringstream text;
  text << in.rdbuf();
  // A column map comes from elsewhere: the text check every TOML reader makes before toml++ reads
  // it (non-ASCII bytes outside strings, scenario.hpp), as the scenario, sweep and bag readers do.
  check_toml_text(text.str(), path);
  toml::table root;
  try {
    root = toml::parse(text.str(), path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(toml_read::line_of(e)), "(invalid TOML)",
                     "a column map in TOML: " + std::string(e.description()));
  }
  static constexpr std::string_view only[] = {"columns"};
  if (const auto other = toml_read::unknown_key(root, only, toml_read::Pick::first_name))
    throw InputError(at(path, *other.node, std::string(other.key)), "(a key)", "only a [columns] table in a column map");
  const toml::table* cols = root["columns"].as_table();
  if (!cols) throw InputError(path + ":1: columns", "(none)", "a [columns] table: logical name = \"header in the log\"");
  ColumnMap m;
  std::set<std::string> headers;
  for (const auto& [k, v] : *cols) {
    const std::string key(k.str());
    if (key == "ignored") {
      const toml::array* a = v.as_array();
      if (!a) throw InputError(at(path, v, "columns.ignored"), "(not an array)", "an array of column names");
      for (const auto& e : *a) {
        const auto s = e.value<std::string>();
        if (!s || s->empty()) throw InputError(at(path, e, "columns.ignored"), "(not a name)", "non-empty strings");
        if (*s == "time") throw InputError(at(path, e, "columns.ignored"), "\"time\"", "a header other than time (the timestamps are always read)");
        if (!headers.insert(*s).second)
          throw InputError(at(path, e, "columns.ignored"), "\"" + *s + "\"", "each header once in the map");
        m.ignored.push_back(*s);
      }
      continue;
    }
    if (!logical_name(key))
      throw InputError(at(path, v, "columns." + key), "(unknown logical name)",
                       "one of q, q_dot, tau, u, tau_meas, q_d, q_d_dot, q_d_ddot, xi, beta_hat_E, z followed by 1, 2, ... or dt_ctrl, or ignored");
    const auto s = v.value<std::string>();
    if (!s || s->empty()) throw InputError(at(path, v, "columns." + key), "(not a string)", "the log's header name as a string");
    if (*s == "time")
      throw InputError(at(path, v, "columns." + key), "\"time\"", "a header other than time (the timestamps are read from it; it is no logical column)");
    if (!headers.insert(*s).second) throw InputError(at(path, v, "columns." + key), "\"" + *s + "\"", "each header once in the map");
    m.source[key] = *s;
  }
  return m;
}

std::string identity_column_map(const std::vector<std::string>& columns, const std::string& comment) {
  std::string text;
  std::size_t from = 0;
  while (from <= comment.size() && !comment.empty()) {
    const std::size_t nl = std::min(comment.find('\n', from), comment.size());
    std::string line = comment.substr(from, nl - from);
    for (char& ch : line)  // TOML comments take no control characters but tab
      if ((static_cast<unsigned char>(ch) < 0x20 && ch != '\t') || ch == 0x7f) ch = '?';
    text += "# " + line + "\n";
    from = nl + 1;
  }
  text += "[columns]\n";
  for (const auto& c : columns) {
    if (!logical_name(c)) throw InputError("column map", "\"" + c + "\"", "a logical column name (q1, q_dot1, tau1, ...)");
    text += c + " = \"" + c + "\"\n";
  }
  return text;
}

}  // namespace sasmc
