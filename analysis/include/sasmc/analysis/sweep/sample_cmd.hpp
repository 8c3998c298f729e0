// sasmc sample DB INDEX --out FILE.toml: one sample of a sweep's store as a
// standalone scenario file whose `sasmc run` reproduces that sample's rows bit for bit.
#pragma once

#include <string>

namespace sasmc {

struct SampleCommandOptions {
  std::string db;
  long index = 0;
  std::string out;     // the scenario file to write; an existing file is refused unless force
  bool force = false;
};

// Writes the file (whole, or not at all); prints nothing. Throws
// InputError for a store that cannot be read, a sample not in it (naming the store's range) or an
// output that exists or cannot be written.
void write_sample(const SampleCommandOptions& o);

}  // namespace sasmc
