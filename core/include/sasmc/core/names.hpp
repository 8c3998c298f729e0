// Names that come from files (controllers, metrics, parameters, sweeps) are data, wherever they are
// shown. The parsers refuse control characters in a name (require_name); every sink encodes all the
// same, because a store or a report may come from elsewhere: gnuplot gets names through gp_quote,
// HTML through html_escape (analysis/report.hpp), and a file name through file_stem.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sasmc {

// The offset of the first control character (U+0000-U+001F, U+007F: newline, tab, escape, ...) of
// `name`, or std::string_view::npos.
std::size_t control_char_at(std::string_view name) noexcept;

// Throws InputError(field, the name with its control characters shown as \xHH, what is expected)
// when `name` is empty or holds a control character.
void require_name(const std::string& field, std::string_view name);

// `s` with control characters shown as \n, \t, \r or \xHH (for messages).
std::string show_escaped(std::string_view s);

// A file-name stem for a name: ASCII letters, digits and - _ + = , kept, '.' kept but not first,
// spaces and '(' become one '_', ')' is dropped, and every other byte ('/', '\\', control characters,
// quotes, non-ASCII) is written as ~HH (hex), so that a stem never leaves its folder, never starts
// with '.', and two names that differ only in such bytes keep apart. "SSMC I(ii)" -> "SSMC_I_ii".
std::string file_stem(std::string_view name);

// file_stem of each name; throws InputError(field, both names, ...) when two different names map to
// one stem (their files would overwrite each other).
std::vector<std::string> file_stems(const std::vector<std::string>& names, const std::string& field);

// A gnuplot string literal that shows `s` as written: single-quoted (gnuplot expands neither
// backquotes nor macros there; a ' is doubled), control characters removed (a newline would end the
// command). Use with `noenhanced` where the text is a name.
std::string gp_quote(std::string_view s);

// `s` without control characters (for gnuplot comment lines and data-file headers).
std::string strip_control(std::string_view s);

}  // namespace sasmc
