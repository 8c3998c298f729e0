// write_toml (toml_write.hpp).
#include "sasmc/scenarios/toml_write.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace sasmc {
namespace {

std::string key_text(std::string_view k) {
  bool bare = !k.empty();
  for (char c : k) bare = bare && ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-');
  if (bare) return std::string(k);
  std::string q = "\"";
  for (char c : k) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string string_text(const std::string& s) {
  std::string q = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': q += "\\\""; break;
      case '\\': q += "\\\\"; break;
      case '\n': q += "\\n"; break;
      case '\t': q += "\\t"; break;
      case '\r': q += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          q += b;
        } else {
          q += static_cast<char>(c);
        }
    }
  }
  return q + "\"";
}

std::string double_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string t = b;
  if (t.find_first_of(".eE") == std::string::npos) t += ".0";
  return t;
}

void value(std::ostream& os, const toml::node& n);

void inline_table(std::ostream& os, const toml::table& t) {
  os << "{ ";
  bool first = true;
  for (const auto& [k, v] : t) {
    os << (first ? "" : ", ") << key_text(k.str()) << " = ";
    value(os, v);
    first = false;
  }
  os << (first ? "}" : " }");
}

void value(std::ostream& os, const toml::node& n) {
  if (const auto* s = n.as_string()) os << string_text(s->get());
  else if (const auto* i = n.as_integer()) os << i->get();
  else if (const auto* d = n.as_floating_point()) os << double_text(d->get());
  else if (const auto* b = n.as_boolean()) os << (b->get() ? "true" : "false");
  else if (const auto* a = n.as_array()) {
    os << "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      os << (k ? ", " : "");
      value(os, *a->get(k));
    }
    os << "]";
  } else if (const auto* t = n.as_table()) inline_table(os, *t);
  else throw std::invalid_argument("write_toml: a date or time value (not used by scenario files)");
}

bool is_table_array(const toml::node& n) {
  const auto* a = n.as_array();
  return a && !a->empty() && a->is_array_of_tables();
}

void table(std::ostream& os, const toml::table& t, const std::string& path) {
  for (const auto& [k, v] : t)
    if (!v.is_table() && !is_table_array(v)) {
      os << key_text(k.str()) << " = ";
      value(os, v);
      os << "\n";
    }
  for (const auto& [k, v] : t) {
    const std::string sub = path.empty() ? key_text(k.str()) : path + "." + key_text(k.str());
    if (const auto* st = v.as_table()) {
      os << "\n[" << sub << "]\n";
      table(os, *st, sub);
    } else if (is_table_array(v)) {
      for (const auto& e : *v.as_array()) {
        os << "\n[[" << sub << "]]\n";
        table(os, *e.as_table(), sub);
      }
    }
  }
}

}  // namespace

std::string write_toml(const toml::table& root) {
  std::ostringstream os;
  table(os, root, "");
  return os.str();
}

}  // namespace sasmc
