// The --json files of the commands: written whole or not at all (AtomicFile, core/atomic_file.hpp).
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace sasmc {

// j.dump(2) to `path`; an InputError naming `option` and the path when it cannot be written (and no
// FILE or FILE.partial left behind by this call). NaN and infinities are written as null.
void write_json_file(const std::string& path, const nlohmann::json& j, const std::string& option = "--json");

}  // namespace sasmc
