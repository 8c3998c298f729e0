// Key paths into a scenario's TOML tree (sasmc/scenarios/key_path.hpp): resolved against the keys
// the scenario parser itself records (scenario_tree.hpp), set on a copy of the tree, and validated
// by parsing that copy.
#include "sasmc/scenarios/key_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <filesystem>
#include <sstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sasmc/scenarios/toml_write.hpp"
#include "scenario_tree.hpp"

namespace sasmc {
namespace {

struct Segment {
  std::string name;
  bool quoted = false, star = false;
  std::vector<long> index;  // [i][j]...
};

[[noreturn]] void bad(const std::string& path, const std::string& why) {
  throw std::invalid_argument("key path \"" + path + "\": " + why);
}

bool bare_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

std::vector<Segment> tokenize(const std::string& p) {
  std::vector<Segment> out;
  std::size_t i = 0;
  if (p.empty()) bad(p, "empty (expected keys separated by '.', e.g. simulation.dt)");
  while (true) {
    Segment s;
    if (i < p.size() && p[i] == '"') {
      const auto close = p.find('"', i + 1);
      if (close == std::string::npos) bad(p, "a quoted key without its closing quote");
      s.name = p.substr(i + 1, close - i - 1);
      s.quoted = true;
      i = close + 1;
    } else if (i < p.size() && p[i] == '*') {
      s.star = true;
      s.name = "*";
      ++i;
    } else {
      const std::size_t b = i;
      while (i < p.size() && bare_char(p[i])) ++i;
      if (i == b) bad(p, "an empty or invalid key at character " + std::to_string(b + 1) +
                             " (keys are letters, digits, '_' and '-', or \"quoted\")");
      s.name = p.substr(b, i - b);
    }
    while (i < p.size() && p[i] == '[') {
      const auto close = p.find(']', i);
      if (close == std::string::npos) bad(p, "a '[' without its ']'");
      const std::string num = p.substr(i + 1, close - i - 1);
      if (num.empty() || num.size() > 9 || !std::all_of(num.begin(), num.end(), [](char c) { return c >= '0' && c <= '9'; }))
        bad(p, "index [" + num + "]: expected an integer >= 0");
      s.index.push_back(std::stol(num));
      i = close + 1;
    }
    out.push_back(std::move(s));
    if (i == p.size()) break;
    if (p[i] != '.') bad(p, std::string("unexpected '") + p[i] + "' at character " + std::to_string(i + 1));
    ++i;
    if (i == p.size()) bad(p, "ends with '.'");
  }
  return out;
}

std::string quote_key(const std::string& k) {
  const bool plain = !k.empty() && std::all_of(k.begin(), k.end(), bare_char);
  return plain ? k : "\"" + k + "\"";
}

// "PATH:LINE: key" -> "key" (the parser's located field, without the file it parsed).
std::string strip_location(const std::string& field, const std::string& path) {
  if (field.compare(0, path.size() + 1, path + ":") != 0) return field;
  const auto colon = field.find(": ", path.size() + 1);
  return colon == std::string::npos ? field : field.substr(colon + 2);
}

toml::table* child_table(toml::table& t, const std::string& name) {
  toml::node* n = t.get(name);
  if (!n) {
    t.insert(name, toml::table{});
    n = t.get(name);
  }
  return n->as_table();
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

struct ScenarioTree::Impl {
  std::string path;
  toml::table root;
  detail::KeySchema schema;
  Scenario base;
  std::vector<std::string> file_names;  // every controller of the file, in its order (before pruning)

  // The tree with the values set (tables created as needed; see key_path.hpp).
  toml::table tree_with(const std::vector<const KeyTarget*>& targets, const std::vector<double>& values) const;

  // "controller[1].K_xi" -> "controller.\"SASMC II\".K_xi", as a user writes it.
  std::string user_spelling(const std::string& key) const {
    const std::string c = "controller[";
    if (key.compare(0, c.size(), c) != 0) return key;
    const auto close = key.find(']');
    const auto i = static_cast<std::size_t>(std::stoul(key.substr(c.size(), close - c.size())));
    if (i >= base.controllers.size()) return key;
    return "controller." + quote_key(base.controllers[i].name) + key.substr(close + 1);
  }

  std::string nearest(const std::string& wanted, const std::vector<std::string>& all) const {
    std::vector<std::pair<std::size_t, std::string>> d;
    for (const auto& a : all) d.emplace_back(edit_distance(wanted, a), a);
    std::stable_sort(d.begin(), d.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::string out;
    for (std::size_t k = 0; k < std::min<std::size_t>(4, d.size()); ++k) out += (k ? ", " : "") + d[k].second;
    return out;
  }

  // How many tables the array of tables at parser key `prefix` + name has in the tree (-1: none).
  long tables_at(const std::vector<Segment>& segs, std::size_t upto) const {
    const toml::table* t = &root;
    for (std::size_t k = 0; k <= upto; ++k) {
      const toml::node* n = t->get(segs[k].name);
      if (!n) return k == upto ? 0 : -1;  // no such array of tables: none
      for (std::size_t m = 0; m < segs[k].index.size(); ++m) {
        const toml::array* a = n->as_array();
        if (!a) return -1;
        if (k == upto && m + 1 == segs[k].index.size()) return static_cast<long>(a->size());
        if (segs[k].index[m] >= static_cast<long>(a->size())) return -1;
        n = a->get(static_cast<std::size_t>(segs[k].index[m]));
      }
      if (k == upto) return -1;
      t = n->as_table();
      if (!t) return -1;
    }
    return -1;
  }
};

ScenarioTree::ScenarioTree(const std::string& text, const std::string& path, const std::vector<std::string>& controllers)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->root = detail::read_scenario_tree(text, path);
  {
    const Scenario full = detail::parse_scenario_tree(impl_->root, path);
    for (const auto& c : full.controllers) impl_->file_names.push_back(c.name);
  }
  if (!controllers.empty()) {
    const auto& names = impl_->file_names;
    if (toml::array* a = impl_->root.get_as<toml::array>("controller")) {
      for (std::size_t i = names.size(); i-- > 0;)
        if (std::find(controllers.begin(), controllers.end(), names[i]) == controllers.end())
          a->erase(a->cbegin() + static_cast<long>(i));
    }
  }
  impl_->base = detail::parse_scenario_tree(impl_->root, path, &impl_->schema);
}

ScenarioTree::~ScenarioTree() = default;

std::vector<std::string> ScenarioTree::paths() const {
  std::vector<std::string> out;
  for (const auto& [key, info] : impl_->schema) {
    const std::string u = impl_->user_spelling(key);
    switch (info.kind) {
      case detail::KeyKind::vector: out.push_back(u + "[0]"); out.push_back(u + "[1]"); break;
      case detail::KeyKind::real:
      case detail::KeyKind::integer:
      case detail::KeyKind::unknown: out.push_back(u); break;
      case detail::KeyKind::matrix:
      case detail::KeyKind::text:
      case detail::KeyKind::forbidden: break;
    }
  }
  return out;
}

// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
KeyTarget ScenarioTree::resolve(const std::string& path) const {
  const Impl& I = *impl_;
  const std::vector<Segment> segs = tokenize(path);
  for (std::size_t k = 0; k < segs.size(); ++k)
    if (segs[k].star && !(k == 1 && segs[0].name == "controller"))
      bad(path, "'*' selects controllers only (controller.*.KEY)");
  // The controllers a path names, as parser-key prefixes.
  std::vector<std::string> prefixes{""};
  std::size_t start = 0;
  bool every = false;
  if (segs[0].name == "controller" && !segs[0].quoted) {
    const auto& cs = I.base.controllers;
    std::string names;
    for (const auto& c : cs) names += (names.empty() ? "" : ", ") + quote_key(c.name);
    prefixes.clear();
    if (!segs[0].index.empty()) {
      // controller[i]: the i-th [[controller]] of the file, wherever it is among the kept ones.
      const auto& fn = I.file_names;
      if (segs[0].index.size() != 1 || segs[0].index[0] >= static_cast<long>(fn.size()))
        bad(path, "the base scenario has " + std::to_string(fn.size()) + " controllers (controller[0] to controller[" +
                      std::to_string(fn.size() - 1) + "])");
      const std::string& want = fn[static_cast<std::size_t>(segs[0].index[0])];
      for (std::size_t i = 0; i < cs.size(); ++i)
        if (cs[i].name == want) prefixes.push_back("controller[" + std::to_string(i) + "]");
      if (prefixes.empty()) bad(path, "controller[" + std::to_string(segs[0].index[0]) + "] (" + quote_key(want) +
                                          ") is not among the sweep's controllers (" + names + ")");
      start = 1;
    } else {
      if (segs.size() < 3) bad(path, "expected controller.NAME.KEY, controller.*.KEY or controller[i].KEY");
      const Segment& sel = segs[1];
      if (!sel.index.empty()) bad(path, "a controller is named by controller.NAME or controller[i], not controller.NAME[i]");
      for (std::size_t i = 0; i < cs.size(); ++i)
        if (sel.star || cs[i].name == sel.name) prefixes.push_back("controller[" + std::to_string(i) + "]");
      if (prefixes.empty()) {
        if (std::find(I.file_names.begin(), I.file_names.end(), sel.name) != I.file_names.end())
          bad(path, "controller \"" + sel.name + "\" is not among the sweep's controllers (" + names + ")");
        bad(path, "the base scenario has no controller named \"" + sel.name + "\" (it has " + names + ")");
      }
      every = sel.star;
      start = 2;
    }
  }
  if (start >= segs.size()) bad(path, "names a table, not a key");
  const Segment& leaf = segs.back();
  if (leaf.index.size() > 1) bad(path, "one index per array key (e.g. friction.F_c[1])");
  KeyTarget t;
  t.path = path;
  t.element = leaf.index.empty() ? -1 : static_cast<int>(leaf.index[0]);
  std::vector<std::string> missing;
  bool any_integer = false, any_real = false;
  for (const auto& pre : prefixes) {
    std::string key = pre;
    for (std::size_t k = start; k + 1 < segs.size(); ++k) {
      key += (key.empty() ? "" : ".") + segs[k].name;
      for (long ix : segs[k].index) key += "[" + std::to_string(ix) + "]";
    }
    key += (key.empty() ? "" : ".") + leaf.name;
    const auto it = I.schema.find(key);
    if (it == I.schema.end()) {
      missing.push_back(key);
      continue;
    }
    const detail::KeyInfo& info = it->second;
    const std::string u = I.user_spelling(key);
    if (every && (info.kind == detail::KeyKind::unknown || info.kind == detail::KeyKind::forbidden)) continue;  // not this controller's key
    if (info.kind == detail::KeyKind::forbidden) bad(path, u + " does not apply: " + info.why);
    if (info.kind == detail::KeyKind::text) bad(path, u + " is a string, not a number");
    if (info.kind == detail::KeyKind::matrix) bad(path, u + " is a full matrix in the base scenario; give it as its diagonal [a, b] to set an element");
    if (info.kind == detail::KeyKind::vector && t.element < 0)
      bad(path, u + " is an array of 2: name one element, " + u + "[0] or " + u + "[1]");
    if (info.kind != detail::KeyKind::vector && info.kind != detail::KeyKind::unknown && t.element >= 0)
      bad(path, u + " is a number, not an array: no index");
    if (t.element > 1) bad(path, "index [" + std::to_string(t.element) + "] of " + u + ": expected 0 or 1 (one per joint)");
    any_integer = any_integer || info.kind == detail::KeyKind::integer;
    any_real = any_real || info.kind != detail::KeyKind::integer;
    t.keys.push_back(key);
  }
  if (t.keys.empty()) {
    // An index past an array of tables says so; anything else is an unknown key.
    for (std::size_t k = start; k + 1 < segs.size(); ++k)
      if (!segs[k].index.empty()) {
        std::vector<Segment> sub(segs.begin() + static_cast<long>(start), segs.begin() + static_cast<long>(k) + 1);
        const long n = prefixes.size() == 1 && prefixes[0].empty() ? I.tables_at(sub, sub.size() - 1) : -2;
        if (n >= 0 && sub.back().index.back() >= n)
          bad(path, segs[k].name + " has " + std::to_string(n) + " entr" + (n == 1 ? "y" : "ies") +
                        " in the base scenario" +
                        (n > 0 ? " (" + segs[k].name + "[0] to " + segs[k].name + "[" + std::to_string(n - 1) + "])" : ""));
      }
    if (every && missing.empty()) bad(path, "no controller of the base scenario uses " + leaf.name);
    bad(path, "not a key of the base scenario; the nearest are " + I.nearest(path, paths()));
  }
  if (any_integer && any_real) bad(path, "names integer and real keys at once");
  t.integer = any_integer;
  return t;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace {
// The parser's refusal of a set value, as a KeyValueError naming the target it is about.
[[noreturn]] void refused(const InputError& e, const std::string& path, const std::vector<const KeyTarget*>& targets,
                          const std::function<std::string(const std::string&)>& spell) {
  const std::string field = strip_location(e.field(), path);
  std::size_t which = static_cast<std::size_t>(-1);
  for (std::size_t j = 0; j < targets.size() && which == static_cast<std::size_t>(-1); ++j)
    for (const auto& key : targets[j]->keys)
      if (field == key || field.compare(0, key.size() + 1, key + "[") == 0) which = j;
  throw KeyValueError(InputError(spell(field), e.value(), e.expected()), which);
}
}  // namespace

toml::table ScenarioTree::Impl::tree_with(const std::vector<const KeyTarget*>& targets, const std::vector<double>& values) const {
  const Impl& I = *this;
  toml::table out = I.root;
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const KeyTarget& t = *targets[j];
    const double v = values[j];
    for (const auto& key : t.keys) {
      const std::vector<Segment> segs = tokenize(key);
      toml::table* cur = &out;
      for (std::size_t k = 0; k + 1 < segs.size(); ++k) {
        if (segs[k].index.empty()) {
          cur = child_table(*cur, segs[k].name);
        } else {  // an array of tables; resolve() found the key, so the entry exists
          toml::node* n = cur->get(segs[k].name);
          for (long ix : segs[k].index) n = n->as_array()->get(static_cast<std::size_t>(ix));
          cur = n->as_table();
        }
        if (!cur) throw KeyValueError(InputError(key, "(not a table)", "a table in the base scenario"), j);
      }
      const std::string& name = segs.back().name;
      if (t.element < 0) {
        if (t.integer) cur->insert_or_assign(name, static_cast<std::int64_t>(std::llround(v)));
        else cur->insert_or_assign(name, v);
        continue;
      }
      toml::node* n = cur->get(name);
      if (!n) {
        const auto& def = I.schema.at(key).defaults;
        if (def.size() != 2)
          throw KeyValueError(InputError(I.user_spelling(key), "(absent)", "the array in the base scenario, to set its element [" +
                                                                            std::to_string(t.element) + "]"),
                              j);
        toml::array a;
        a.push_back(def[0]);
        a.push_back(def[1]);
        cur->insert_or_assign(name, std::move(a));
        n = cur->get(name);
      }
      toml::array* a = n->as_array();
      if (!a || a->size() <= static_cast<std::size_t>(t.element) || !(*a)[static_cast<std::size_t>(t.element)].is_number())
        throw KeyValueError(InputError(I.user_spelling(key), "(not an array of numbers)", "an array of 2 numbers in the base scenario"), j);
      const auto pos = a->cbegin() + t.element;
      a->erase(pos);
      if (t.integer) a->insert(a->cbegin() + t.element, static_cast<std::int64_t>(std::llround(v)));
      else a->insert(a->cbegin() + t.element, v);
    }
  }
  return out;
}

Scenario ScenarioTree::with(const std::vector<const KeyTarget*>& targets, const std::vector<double>& values) const {
  const toml::table root = impl_->tree_with(targets, values);
  try {
    return detail::parse_scenario_tree(root, impl_->path);
  } catch (const InputError& e) {
    refused(e, impl_->path, targets, [&](const std::string& f) { return impl_->user_spelling(f); });
  }
}

std::string ScenarioTree::text_with(const std::vector<const KeyTarget*>& targets, const std::vector<double>& values,
                                    const std::vector<std::pair<std::string, std::int64_t>>& integers,
                                    const std::string& appended) const {
  toml::table tree = impl_->tree_with(targets, values);
  for (const auto& [key, v] : integers) {
    const std::vector<Segment> segs = tokenize(key);
    toml::table* cur = &tree;
    for (std::size_t k = 0; k + 1 < segs.size(); ++k) cur = child_table(*cur, segs[k].name);
    cur->insert_or_assign(segs.back().name, v);
  }
  // The text stands alone wherever it is written: a file the base names relative to its own folder
  // (robot.parameters) is named by its absolute path.
  if (auto* robot = tree["robot"].as_table())
    if (auto* file = (*robot)["parameters"].as_string(); file && !std::filesystem::path(file->get()).is_absolute()) {
      const std::filesystem::path base = std::filesystem::absolute(impl_->path).parent_path();
      file->get() = (base / file->get()).lexically_normal().string();
    }
  std::ostringstream os;
  os << write_toml(tree) << "\n" << appended;
  const std::string text = os.str();
  try {
    (void)parse_scenario(text, impl_->path);
  } catch (const InputError& e) {
    refused(e, impl_->path, targets, [&](const std::string& f) { return impl_->user_spelling(f); });
  }
  return text;
}

}  // namespace sasmc
