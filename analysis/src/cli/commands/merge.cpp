// sasmc merge OUT SHARD...: the shard stores of one sweep into one store (merge.hpp).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/sweep/merge.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string out;
  std::vector<std::string> in;
};
}  // namespace

Action setup_merge(CLI::App& mrg) {
  auto p = std::make_shared<Options>();
  mrg.add_option("out", p->out, "Results store to create")->required();
  mrg.add_option("shards", p->in, "Shard stores, of the same sweep file and seed, every sample once")->required();
  return [p] {
    const MergeReport m = merge_stores(p->out, p->in);
    std::cout << "merge -> " << p->out << ": " << m.samples << " samples from " << m.inputs << " shard stores, " << m.seconds
              << " s\n";
    if (!m.math_path_note.empty()) std::cerr << "sasmc merge: note: " << m.math_path_note << "\n";
    return exit_ok;
  };
}

}  // namespace sasmc::cli
