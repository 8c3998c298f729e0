// A TOML document as text, for the files sasmc writes (sasmc sample, sasmc falsify). Not toml++'s
// toml_formatter: in toml++ 3.3 (Debian 12) it converts log10 of a float below 0.1 in an inline array
// to size_t (toml_formatter.inl:94), which is undefined behaviour that UBSan reports. Doubles are
// written with 17 significant digits, so a file read back gives the same bits; keys are bare when
// they can be, else quoted; tables follow their parent's values, arrays of tables as [[...]].
#pragma once

#include <string>

#include <toml++/toml.h>

namespace sasmc {

// Throws std::invalid_argument for a date or time value (no scenario key has one).
std::string write_toml(const toml::table& root);

}  // namespace sasmc
