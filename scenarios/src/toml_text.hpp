// Internal to scenarios/: the scan that rejects the text toml++ 3.3 mishandles (non-ASCII characters
// outside strings and comments), before toml++ sees it (scenario files, sweep files through
// check_toml_text()).
#pragma once

#include <string_view>

namespace sasmc::detail {

// toml++ 3.3 (Debian 12) reaches TOML_UNREACHABLE (undefined behaviour) when it classifies
// some non-ASCII code points as whitespace or not (is_non_ascii_horizontal_whitespace, e.g.
// U+00A1..U+0499: `a = β`, `[β]`, `a = 1"β"`; upstream marzer/tomlplusplus#295, fixed by #305).
// Outside strings and comments a non-ASCII character is never valid TOML, so this scan rejects
// it before toml++ sees the text; inside strings and comments toml++ handles it. A quote
// inside a bare value (`1."β"`) does not open a string: toml++ scans a bare value up to the
// next whitespace, `,`, `]`, `}` or `#` to find its type. In a multi-line basic string the
// same classification runs on the character after a backslash and on the first one after a
// line-ending backslash, so a non-ASCII character there is rejected too (valid TOML in the second
// case, marzer/tomlplusplus#190; `\uXXXX` writes it).
struct AsciiProblem {
  int line = 0;  // 0: none
  const char* what = "";
};

AsciiProblem non_ascii_outside_strings(std::string_view s);

}  // namespace sasmc::detail
