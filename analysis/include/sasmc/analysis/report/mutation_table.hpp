// The last mutation table kept in the repository (tests/mutation/kills.json, written by
// tests/mutation/run.sh): which seeded faults each check was seen to catch. `sasmc check`
// and the sweep report say, per check, whether a mutation test has shown it able to fail.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace sasmc {

struct MutationTable {
  bool found = false;     // false: no readable kills.json (an installed sasmc without its sources)
  std::string path;       // where it was looked for
  std::string generated;  // date of the table
  std::string table;      // the markdown table it came with
  double score = 0.0;     // killed / non-equivalent
  std::map<std::string, std::vector<std::string>> kills;  // check (or test) -> mutants it killed
  const std::vector<std::string>* killed_by(const std::string& check) const {
    const auto it = kills.find(check);
    return it == kills.end() ? nullptr : &it->second;
  }
};

// Reads the source tree's tests/mutation/kills.json (next to default_scenario_dir()).
MutationTable load_mutation_table();

}  // namespace sasmc
