// The TOML readers' helpers (toml_read.hpp).
#include "sasmc/scenarios/toml_read.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

namespace sasmc::toml_read {

int line_of(const toml::source_region& r) {
  const auto l = r.begin.line;
  if (l == 0) return 1;
  return static_cast<int>(std::min<std::uint64_t>(l, static_cast<std::uint64_t>(std::numeric_limits<int>::max())));
}

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char hex[] = "0123456789ABCDEF";
      out += "\\u00";
      out += hex[u >> 4];
      out += hex[u & 0xF];
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

std::string format_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

namespace {

constexpr std::size_t max_shown = 200;  // characters of a value shown as_written

std::string as_written(const toml::node& n) {
  std::string s;
  switch (n.type()) {
    case toml::node_type::string: s = quote(n.as_string()->get()); break;
    case toml::node_type::integer: s = std::to_string(n.as_integer()->get()); break;
    case toml::node_type::floating_point: s = format_real(n.as_floating_point()->get()); break;
    case toml::node_type::boolean: s = n.as_boolean()->get() ? "true" : "false"; break;
    case toml::node_type::date: {
      std::ostringstream os;
      os << n.as_date()->get();
      s = os.str();
      break;
    }
    case toml::node_type::time: {
      std::ostringstream os;
      os << n.as_time()->get();
      s = os.str();
      break;
    }
    case toml::node_type::date_time: {
      std::ostringstream os;
      os << n.as_date_time()->get();
      s = os.str();
      break;
    }
    case toml::node_type::array: {
      s = "[";
      bool first = true;
      for (const auto& e : *n.as_array()) {
        if (!first) s += ", ";
        first = false;
        s += as_written(e);
        if (s.size() > max_shown) break;
      }
      s += "]";
      break;
    }
    case toml::node_type::table: {
      const auto& t = *n.as_table();
      if (!t.is_inline()) return "(table)";
      s = "{";
      bool first = true;
      for (const auto& [k, v] : t) {
        if (!first) s += ", ";
        first = false;
        s += std::string(k.str()) + " = " + as_written(v);
        if (s.size() > max_shown) break;
      }
      s += "}";
      break;
    }
    case toml::node_type::none: s = "(none)"; break;
  }
  if (s.size() > max_shown) s = s.substr(0, max_shown) + "...";
  return s;
}

std::string brief(const toml::node& n) {
  std::ostringstream os;
  if (auto s = n.as_string()) os << '"' << s->get() << '"';
  else if (n.is_table()) os << "(a table)";
  else if (n.is_array()) os << "(an array)";
  else if (auto i = n.as_integer()) os << i->get();
  else if (auto d = n.as_floating_point()) {
    os.precision(17);
    os << d->get();
    if (d->get() == std::floor(d->get()) && std::abs(d->get()) < 1e15) os << ".0";
  } else if (auto b = n.as_boolean()) os << (b->get() ? "true" : "false");
  else os << "(a value)";
  return os.str();
}

std::string toml_printed(const toml::node& n) {
  std::ostringstream os;
  if (const auto* s = n.as_string()) os << '"' << s->get() << '"';
  else os << toml::node_view<const toml::node>(n);
  return os.str();
}

}  // namespace

std::string show(const toml::node& n, Shown how) {
  switch (how) {
    case Shown::as_written: return as_written(n);
    case Shown::brief: return brief(n);
    case Shown::toml: return toml_printed(n);
  }
  return as_written(n);
}

std::optional<double> as_number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

}  // namespace sasmc::toml_read
