// sasmc export DB --csv FILE --json FILE: a results store as CSV or JSON (store.hpp).
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string db, csv, json;
};
}  // namespace

Action setup_export(CLI::App& exp) {
  auto p = std::make_shared<Options>();
  exp.add_option("db", p->db, "Results store")->required();
  exp.add_option("--csv", p->csv, "CSV file to write (- for standard output)");
  exp.add_option("--json", p->json, "JSON file to write (- for standard output)");
  return [p] {
    if (p->csv.empty() && p->json.empty()) throw InputError("export", "(no output)", "--csv FILE and/or --json FILE");
    const auto store = ResultStore::open(p->db);
    if (!p->csv.empty()) store.export_csv(p->csv);
    if (!p->json.empty()) store.export_json(p->json);
    return exit_ok;
  };
}

}  // namespace sasmc::cli
