#include "sasmc/analysis/report/mutation_table.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/run/source_paths.hpp"

namespace sasmc {

MutationTable load_mutation_table() {
  MutationTable m;
  m.path = default_scenario_dir() + "/../tests/mutation/kills.json";
  std::ifstream f(m.path);
  if (!f) return m;
  try {
    const auto j = nlohmann::json::parse(f);
    m.generated = j.value("generated", std::string());
    m.table = j.value("table", std::string());
    m.score = j.value("score", 0.0);
    for (const auto& [check, mutants] : j.at("kills").items()) m.kills[check] = mutants.get<std::vector<std::string>>();
    m.found = true;
  } catch (const nlohmann::json::exception&) {
    const std::string path = m.path;
    m = MutationTable{};
    m.path = path;
  }
  return m;
}

}  // namespace sasmc
