// `sasmc summary DB` and `sasmc compare OLD.db NEW.db`: statistics of a sweep's store (stats.hpp).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace sasmc {

struct SummaryOptions {
  std::vector<std::string> metrics = {"L2_e", "eM[1]", "eM[2]", "Lef[1]", "Lef[2]", "Ldu[1]", "Ldu[2]"};
  double chatter_threshold = 1.0;  // N·m: a run chatters when max_i L[Δu_i] exceeds it
  double level = 0.95;
  int bootstrap = 2000;
};

struct CompareOptions {
  std::vector<std::string> metrics = {"L2_e", "eM[1]", "eM[2]", "Lef[1]", "Lef[2]", "Ldu[1]", "Ldu[2]"};
  double alpha = 0.01;      // significance of the two-sample test
  double threshold = 0.10;  // a regression: the median grows by more than this fraction, significantly
};

// Each prints to out and returns the exit code (0 ok; compare: 1 when a regression passes the
// threshold).
int summary_command(const std::string& db, const SummaryOptions& o, std::ostream& out);
int compare_command(const std::string& old_db, const std::string& new_db, const CompareOptions& o, std::ostream& out);

}  // namespace sasmc
