// sasmc convert BAG --map MAP --out FILE.csv: a ROS 2 bag as a CSV log (hw_replay/bag.hpp).
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/bag.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string bag, map, out;
};
}  // namespace

Action setup_convert(CLI::App& cnv) {
  auto p = std::make_shared<Options>();
  cnv.add_option("bag", p->bag, "The bag: .mcap, .db3, or a bag folder with metadata.yaml")->required();
  cnv.add_option("--map", p->map, "The bag mapping file (README: ROS 2 bags)")->required();
  cnv.add_option("--out", p->out, "The CSV log to write (must not exist)")->required();
  return [p] {
    if (!is_bag(p->bag))
      throw InputError("bag", "\"" + p->bag + "\"", "a ROS 2 bag: a .mcap or .db3 file, or a bag folder with metadata.yaml");
    if (std::filesystem::exists(p->out))
      throw InputError("--out", "\"" + p->out + "\" (exists)", "a path where no file exists yet");
    const BagMapping map = load_bag_mapping(p->map);
    const long rows = convert_bag(p->bag, map, p->out);
    std::cout << "convert " << p->bag << " -> " << p->out << ": " << rows << " rows (" << bag_alignment(map) << ")\n";
    return exit_ok;
  };
}

}  // namespace sasmc::cli
