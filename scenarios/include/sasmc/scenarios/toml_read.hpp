// The helpers of sasmc's TOML readers (the scenario parser, sweep files, bag mappings, column maps):
// a node's line, a value shown in a message, the check of a table's keys and numbers. Each reader's
// messages keep their own form, chosen here by a parameter (Shown, KeyCheck), since tests and users
// match them byte for byte.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "sasmc/core/errors.hpp"

namespace sasmc::toml_read {

// The line of a node: its source's, 1 for a node without one (a value set on a parsed tree), at most
// INT_MAX. toml++ gives every parsed node and parse error a line >= 1.
int line_of(const toml::source_region& r);
inline int line_of(const toml::node& n) { return line_of(n.source()); }
inline int line_of(const toml::parse_error& e) { return line_of(e.source()); }

// How a value is shown in a message.
enum class Shown {
  as_written,  // the scenario parser: as TOML writes it (strings quoted with escapes, reals in their
               // shortest round-trip form with ".0" when integral, arrays and inline tables element by
               // element, at most 200 characters and "...", "(table)")
  brief,       // sweep files: strings in quotes as they are, integers, reals with 17 digits (".0" when
               // integral below 1e15), true/false, else "(a table)", "(an array)", "(a value)"
  toml,        // bag mappings: strings in quotes as they are, any other value as toml++ prints it
};
std::string show(const toml::node& n, Shown how);

// A string in TOML's basic-string quotes, with TOML's escapes.
std::string quote(std::string_view s);
// A real as Shown::as_written shows it.
std::string format_real(double v);

// The items joined with `sep`.
template <typename Range>
std::string join(const Range& items, std::string_view sep = ", ") {
  std::string s;
  bool first = true;
  for (const auto& i : items) {
    if (!first) s += sep;
    first = false;
    s += std::string_view(i);
  }
  return s;
}

// An integer or a floating-point value as a double; nullopt for any other node.
std::optional<double> as_number(const toml::node& n);

// "PATH:LINE: KEY = VALUE: expected WHAT", the form of every located message.
inline InputError located(const std::string& path, int line, const std::string& key, const std::string& value,
                          const std::string& expected) {
  return InputError(path + ":" + std::to_string(line) + ": " + key, value, expected);
}

// Which key of a table not in the allowed set is reported.
enum class Pick {
  first_line,  // the first in the file (of two on one line, the first in toml++'s order)
  first_name,  // the first in toml++'s order (by name)
};

struct UnknownKey {
  std::string_view key;
  const toml::node* node = nullptr;  // nullptr: every key is allowed
  explicit operator bool() const noexcept { return node != nullptr; }
};

// The key of t that is not in `allowed` (any range of strings) and that `pick` reports.
template <typename Allowed>
UnknownKey unknown_key(const toml::table& t, const Allowed& allowed, Pick pick) {
  UnknownKey worst;
  for (const auto& [k, v] : t) {
    const std::string_view ks = k.str();
    bool known = false;
    for (const auto& a : allowed) known = known || std::string_view(a) == ks;
    if (known) continue;
    if (!worst || (pick == Pick::first_line && line_of(v) < line_of(*worst.node))) worst = {ks, &v};
    if (pick == Pick::first_name) break;
  }
  return worst;
}

// The form of check_keys' message: "PATH:LINE: PREFIX+KEY = VALUE: expected LIST+ALLOWED".
struct KeyCheck {
  Pick pick = Pick::first_line;
  std::optional<Shown> value;  // how the key's value is shown; nullopt: "(unknown key)"
  std::string list;            // before the allowed keys: "one of ", "one of the keys of [bag]: "
};

// Throws, located in `path`, for the key of t that is not in `allowed` (`prefix`: the table's keys'
// prefix in the message, "sweep.", "controller[1].").
template <typename Allowed>
void check_keys(const std::string& path, const toml::table& t, const std::string& prefix, const Allowed& allowed,
                const KeyCheck& form) {
  if (const UnknownKey u = unknown_key(t, allowed, form.pick))
    throw located(path, line_of(*u.node), prefix + std::string(u.key),
                  form.value ? show(*u.node, *form.value) : "(unknown key)", form.list + join(allowed));
}

}  // namespace sasmc::toml_read
