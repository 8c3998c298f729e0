// sasmc convert BAG --map MAP --out FILE.csv: a ROS 2 bag as a CSV log (hw_replay/bag.hpp), with the
// column map that replays it beside it (FILE.map.toml: the CSV's headers are the logical names).
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/core/atomic_file.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/bag.hpp"
#include "sasmc/hw_replay/column_map_toml.hpp"

namespace sasmc::cli {

namespace {

struct Options {
  std::string bag, map, out;
  bool force = false;
};

// FILE.csv -> FILE.map.toml (any other name: NAME.map.toml).
std::string map_path(const std::string& out) {
  std::filesystem::path p(out);
  return p.replace_extension(".map.toml").string();
}

void refuse_existing(const std::string& field, const std::string& path, bool force) {
  std::error_code ec;
  if (!force && std::filesystem::exists(path, ec))
    throw InputError(field, "\"" + path + "\" (exists)", "a path where no file exists yet (or --force to replace it)");
}

int run(const Options& p) {
  if (!is_bag(p.bag))
    throw InputError("bag", "\"" + p.bag + "\"", "a ROS 2 bag: a .mcap or .db3 file, or a bag folder with metadata.yaml");
  const std::string map_file = map_path(p.out);
  if (map_file == p.out) throw InputError("--out", "\"" + p.out + "\"", "a CSV file name other than its column map's (.map.toml)");
  refuse_existing("--out", p.out, p.force);
  refuse_existing("--out (its column map)", map_file, p.force);
  const BagMapping map = load_bag_mapping(p.map);
  const std::string text = identity_column_map(map.columns(), "The column map of " + p.out + ", written by sasmc convert " + p.bag +
                                                                 " --map " + p.map + ".\nReplay the CSV with: sasmc replay " + p.out +
                                                                 " --map " + map_file + " (and the options of the bag's replay)");
  const long rows = convert_bag(p.bag, map, p.out);
  write_file_atomic(map_file, text, "--out (its column map)");
  std::cout << "convert " << p.bag << " -> " << p.out << ": " << rows << " rows (" << bag_alignment(map) << ")\n"
            << "column map " << map_file << ": sasmc replay " << p.out << " --map " << map_file << "\n";
  return exit_ok;
}

}  // namespace

Action setup_convert(CLI::App& cnv) {
  auto p = std::make_shared<Options>();
  cnv.add_option("bag", p->bag, "The bag: .mcap, .db3, or a bag folder with metadata.yaml")->required();
  cnv.add_option("--map", p->map, "The bag mapping file (README: ROS 2 bags)")->required();
  cnv.add_option("--out", p->out,
                 "The CSV log to write (must not exist); its column map is written beside it as FILE.map.toml, "
                 "for sasmc replay FILE.csv --map FILE.map.toml")
      ->required();
  cnv.add_flag("--force", p->force, "Replace --out and its column map if they exist");
  return [p] { return run(*p); };
}

}  // namespace sasmc::cli
