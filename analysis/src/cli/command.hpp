// The command table of `sasmc` (main.cpp builds the CLI11 app from it). A command is one file in
// commands/: its options struct, bound to CLI11 options in its set-up function, and an action that
// calls the library (which never prints to the terminal itself, or writes to the stream it is
// given) and formats the result. Adding a command: a file commands/NAME.cpp defining
// `Action setup_NAME(CLI::App&)`, its declaration below, and one row of the table in commands.cpp.
#pragma once

#include <functional>
#include <span>
#include <string>

namespace CLI {
class App;
}

namespace sasmc {
struct OutputOptions;
}

namespace sasmc::cli {

// The exit codes of every command (README: exit codes), and only here.
enum ExitCode : int {
  exit_ok = 0,
  exit_failed = 1,       // a claim, check or comparison failed (the command ran)
  exit_bad_input = 2,    // usage or input error: a located message on stderr
  exit_internal = 3,     // a bug or an environment failure: "internal error" on stderr
  exit_interrupted = 130 // Ctrl-C during a sweep (the store is consistent and can be resumed)
};

// What a command's set-up returns: run once the command line is parsed; returns the exit code.
using Action = std::function<int()>;

struct Command {
  const char* name;
  const char* summary;               // one line of `sasmc help`
  Action (*setup)(CLI::App& command);  // declares the command's options on its CLI11 subcommand
};

// Every command in the order of `sasmc help` (commands.cpp).
std::span<const Command> commands();

Action setup_reproduce(CLI::App&);
Action setup_run(CLI::App&);
Action setup_sweep(CLI::App&);
Action setup_merge(CLI::App&);
Action setup_summary(CLI::App&);
Action setup_report(CLI::App&);
Action setup_compare(CLI::App&);
Action setup_estimate(CLI::App&);
Action setup_sample(CLI::App&);
Action setup_export(CLI::App&);
Action setup_check(CLI::App&);
Action setup_falsify(CLI::App&);
Action setup_convert(CLI::App&);
Action setup_replay(CLI::App&);
Action setup_latency(CLI::App&);
Action setup_help(CLI::App&);

// --json, --csv, --report, --verify-convergence of reproduce and run (commands/run.cpp).
void add_output_options(CLI::App& app, OutputOptions& o);

}  // namespace sasmc::cli
