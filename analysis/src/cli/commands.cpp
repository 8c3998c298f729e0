// The command table: one row per command, in the order `sasmc help` lists them.
#include "command.hpp"

namespace sasmc::cli {

namespace {
constexpr Command kCommands[] = {
    {"reproduce", "Reproduce a case of the paper and check its claims", setup_reproduce},
    {"run", "Run every controller of a scenario file and print the indices", setup_run},
    {"sweep", "Run a Monte Carlo sweep into a SQLite results store", setup_sweep},
    {"merge", "Merge the shard stores of one sweep (sweep --shard i/N) into one store", setup_merge},
    {"summary", "Statistics of a sweep's results store", setup_summary},
    {"report", "A report (index.html, PNG/SVG figures by gnuplot) of sweep stores, newest first", setup_report},
    {"compare", "Compare two sweeps' stores; exit 1 on a regression", setup_compare},
    {"estimate",
     "Estimate the probability that a sample fails ([[failure]] in the sweep file): Monte Carlo with a sequential stop, "
     "subset simulation or cross-entropy importance sampling",
     setup_estimate},
    {"sample", "Write one sample of a sweep's store as a standalone scenario file (sasmc run reproduces its rows)", setup_sample},
    {"export", "Export a results store as CSV or JSON", setup_export},
    {"check", "Run every theorem check on a scenario; exit 1 when one that applies is violated", setup_check},
    {"falsify", "Search for the smallest margin of one check (NLopt vs random sampling)", setup_falsify},
    {"convert", "Write a ROS 2 bag as a CSV log (the columns of its mapping file), for other tools", setup_convert},
    {"replay",
     "Replay a robot log through the same kernels: controller, indices, model residual, open-loop re-simulation",
     setup_replay},
    {"latency", "Time every control step of a preset (percentiles, histogram, heap allocations)", setup_latency},
    {"help", "Print the help of sasmc or of one command: sasmc help [COMMAND]; sasmc help sweep-file: the keys of a sweep file", setup_help},
};
}  // namespace

std::span<const Command> commands() { return kCommands; }

}  // namespace sasmc::cli
