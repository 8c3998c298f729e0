#include "sasmc/core/names.hpp"

#include <cctype>
#include <map>

#include "sasmc/core/errors.hpp"

namespace sasmc {

namespace {
bool is_control(char c) noexcept {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}
constexpr char kHex[] = "0123456789ABCDEF";
void put_hex(std::string& o, char c) {
  const auto u = static_cast<unsigned char>(c);
  o += kHex[u >> 4];
  o += kHex[u & 15];
}
}  // namespace

std::size_t control_char_at(std::string_view name) noexcept {
  for (std::size_t i = 0; i < name.size(); ++i)
    if (is_control(name[i])) return i;
  return std::string_view::npos;
}

std::string show_escaped(std::string_view s) {
  std::string o;
  for (char c : s) {
    if (c == '\n') o += "\\n";
    else if (c == '\t') o += "\\t";
    else if (c == '\r') o += "\\r";
    else if (is_control(c)) {
      o += "\\x";
      put_hex(o, c);
    } else {
      o += c;
    }
  }
  return o;
}

void require_name(const std::string& field, std::string_view name) {
  if (name.empty()) throw InputError(field, "\"\"", "a non-empty name");
  if (const auto at = control_char_at(name); at != std::string_view::npos)
    throw InputError(field, "\"" + show_escaped(name) + "\"",
                     "a name without control characters (character " + std::to_string(at + 1) +
                         " is one; names are shown in reports, figures and file names)");
}

std::string file_stem(std::string_view name) {
  std::string s;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    const bool keep = (u < 0x80 && std::isalnum(u)) || c == '-' || c == '_' || c == '+' || c == '=' || c == ',';
    if (keep) {
      s += c;
    } else if (c == '.' && !s.empty()) {
      s += c;
    } else if (c == ' ' || c == '(') {
      if (!s.empty() && s.back() != '_') s += '_';
    } else if (c == ')') {
      continue;
    } else {
      s += '~';
      put_hex(s, c);
    }
  }
  while (!s.empty() && s.back() == '_' && s.size() > 1) s.pop_back();
  return s.empty() ? std::string("_") : s;
}

std::vector<std::string> file_stems(const std::vector<std::string>& names, const std::string& field) {
  std::vector<std::string> out;
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    out.push_back(file_stem(names[i]));
    const auto [it, fresh] = seen.emplace(out.back(), i);
    if (!fresh && names[it->second] != names[i])
      throw InputError(field, "\"" + show_escaped(names[it->second]) + "\" and \"" + show_escaped(names[i]) + "\"",
                       "names whose file names differ (both become \"" + out.back() + "\")");
  }
  return out;
}

std::string strip_control(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s)
    if (!is_control(c)) o += c;
  return o;
}

std::string gp_quote(std::string_view s) {
  std::string o = "'";
  for (char c : s) {
    if (is_control(c)) continue;
    if (c == '\'') o += '\'';
    o += c;
  }
  return o + "'";
}

}  // namespace sasmc
