// The non-ASCII scan of toml_text.hpp.
#include "toml_text.hpp"

#include <cstddef>
#include <vector>

namespace sasmc::detail {

AsciiProblem non_ascii_outside_strings(std::string_view s) {
  constexpr const char* outside = "a non-ASCII character outside a string or comment (TOML allows them only there)";
  constexpr const char* escaped =
      "a non-ASCII character after a backslash in a multi-line string: an unknown escape, or the first "
      "character after a line-ending backslash (toml++ 3.3 mishandles it: write it as \\uXXXX)";
  enum class St { normal, bare_value, comment, basic, literal, ml_basic, ml_literal };
  St st = St::normal;
  std::vector<char> nesting;  // '[' an array value, '{' an inline table
  bool value_next = false;    // a value (not a key) starts at the next token
  int line = 1;
  std::size_t i = 0;
  if (s.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // UTF-8 byte order mark
  auto at = [&](std::size_t k, std::string_view w) { return s.substr(k, w.size()) == w; };
  while (i < s.size()) {
    const char c = s[i];
    const bool ascii = static_cast<unsigned char>(c) < 0x80;
    switch (st) {
      case St::bare_value:
        if (!ascii) return {line, outside};
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',' || c == ']' || c == '}' || c == '#') {
          st = St::normal;
          continue;  // the terminator is read again as structure
        }
        break;
      case St::normal:
        if (!ascii) return {line, outside};
        if (c == '#') {
          st = St::comment;
        } else if (c == '\n') {
          if (nesting.empty()) value_next = false;  // the next line starts with a key
        } else if (c == ' ' || c == '\t' || c == '\r') {
        } else if (c == '=') {
          value_next = true;
        } else if (c == '[') {
          if (value_next) nesting.push_back('[');  // else a table header: keys follow
        } else if (c == ']' || c == '}') {
          if (!nesting.empty() && nesting.back() == (c == ']' ? '[' : '{')) nesting.pop_back();
          value_next = !nesting.empty() && nesting.back() == '[';
        } else if (c == '{') {
          nesting.push_back('{');
          value_next = false;
        } else if (c == ',') {
          value_next = !nesting.empty() && nesting.back() == '[';
        } else if (at(i, "\"\"\"")) {
          st = St::ml_basic;
          i += 2;
        } else if (at(i, "\'\'\'")) {
          st = St::ml_literal;
          i += 2;
        } else if (c == '"') {
          st = St::basic;
        } else if (c == '\'') {
          st = St::literal;
        } else if (value_next) {
          st = St::bare_value;
        }
        break;
      case St::comment:
        if (c == '\n') {
          st = St::normal;
          continue;
        }
        break;
      case St::basic:  // a single-line string ends at its quote, or (an error) at the line's end
        if (c == '\\' && i + 1 < s.size() && s[i + 1] != '\n') ++i;
        else if (c == '"') st = St::normal;
        else if (c == '\n') {
          st = St::normal;
          continue;
        }
        break;
      case St::literal:
        if (c == '\'') st = St::normal;
        else if (c == '\n') {
          st = St::normal;
          continue;
        }
        break;
      case St::ml_basic:
        if (c == '\\' && i + 1 < s.size()) {
          const char e = s[i + 1];
          if (static_cast<unsigned char>(e) >= 0x80) return {line, escaped};
          if (e == ' ' || e == '\t' || e == '\r' || e == '\n') {
            // A line-ending backslash: toml++ skips the whitespace and line breaks that follow and
            // classifies the next character.
            std::size_t j = i + 1;
            for (; j < s.size() && (s[j] == ' ' || s[j] == '\t' || s[j] == '\r' || s[j] == '\n'); ++j)
              if (s[j] == '\n') ++line;
            if (j < s.size() && static_cast<unsigned char>(s[j]) >= 0x80) return {line, escaped};
            i = j;
            continue;
          }
          ++i;  // the escaped character
        } else if (at(i, "\"\"\"")) {
          i += 2;
          for (int extra = 0; extra < 2 && i + 1 < s.size() && s[i + 1] == '"'; ++extra) ++i;  // up to 5 quotes
          st = St::normal;
        }
        break;
      case St::ml_literal:
        if (at(i, "\'\'\'")) {
          i += 2;
          for (int extra = 0; extra < 2 && i + 1 < s.size() && s[i + 1] == '\''; ++extra) ++i;
          st = St::normal;
        }
        break;
    }
    if (s[i] == '\n') ++line;
    ++i;
  }
  return {};
}

}  // namespace sasmc::detail
