// sasmc reproduce paper-sim | paper-experiment and sasmc run FILE (the commands over reproduce.hpp),
// and the same reproductions for the Python module: one function computes the runs, the claims,
// the printed text and the report; the CLI prints the text, Python returns the whole.
#pragma once

#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "sasmc/analysis/run/claims.hpp"
#include "sasmc/analysis/run/reproduce.hpp"

namespace sasmc {

// What a reproduction found. `code` is the command's exit code (0 ok; 1 a claim or the accuracy
// contract failed, or a run did not reach T_f, which also skips the claims of 6-4).
struct Reproduction {
  int code = 0;
  std::vector<NamedRun> runs;       // the cases, as --json writes them (series when recorded)
  std::vector<ClaimResult> claims;  // 6-4: claims 1-4; 6-5: claim 5; empty when not checked
  std::string text;                 // what the command prints (the report's text too)
  std::string report;               // the report's index.html when OutputOptions::report_dir was given
};

Reproduction reproduce_paper_sim(const ReproduceOptions& o);
Reproduction reproduce_paper_experiment(const std::string& scenario_path, const OutputOptions& o);

// Each prints the reproduction's text to `out` and returns its exit code.
int reproduce_paper_sim(const ReproduceOptions& o, std::ostream& out);
int reproduce_paper_experiment(const std::string& scenario_path, const OutputOptions& o, std::ostream& out);
int run_scenario_file(const std::string& path, const OutputOptions& o, std::ostream& out);

// A convention of 6-4 that `reproduce paper-sim` can change, one at a time: the CLI's options
// (`flag`) and the Python reproduce()'s keyword arguments (`key`) are both made from this list, so a
// new convention is one row of reproduce_conventions(). Exactly one of the accessors is set.
struct Convention {
  const char* key;   // Python keyword
  const char* flag;  // CLI option
  const char* help;
  double& (*real)(ReproduceOptions&) = nullptr;
  int& (*integer)(ReproduceOptions&) = nullptr;
  long& (*long_integer)(ReproduceOptions&) = nullptr;
  // A named choice: parses `value` into the options (InputError naming `flag` and the choices).
  void (*set_text)(ReproduceOptions&, const std::string& value) = nullptr;
  std::string (*get_text)(const ReproduceOptions&) = nullptr;
};
std::span<const Convention> reproduce_conventions();

}  // namespace sasmc
