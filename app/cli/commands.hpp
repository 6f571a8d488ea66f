#pragma once
// The `duet` command's subcommands. Each area of the program adds its own in its own file
// (app/cmd_<area>.cpp) through one add_*_commands function, called from main.cpp.
//
// Exit codes (SPEC §8): 0 success, 1 an expect: line failed, 2 bad usage or bad input,
// 3 a run-time failure, 130 / 143 interrupted by SIGINT / SIGTERM after finalising outputs.
// A subcommand's callback stores its code in Commands::exit_code; exceptions thrown from a
// callback are mapped by main(): duet::InputError -> 2, anything else -> 3.

#include <CLI/CLI.hpp>

namespace duet::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitExpectFailed = 1,
  kExitBadInput = 2,
  kExitRuntimeFailure = 3,
  kExitSigint = 130,
  kExitSigterm = 143,
};

struct Commands {
  CLI::App& root;   // `duet`
  CLI::App& bench;  // `duet bench`: one subcommand per benchmark (rbd, qp, cycle, e1, render)
  int& exit_code;
};

void add_qp_commands(Commands& c);     // duet qp solve; duet bench qp
void add_model_commands(Commands& c);  // duet model check; duet bench rbd
void add_run_commands(Commands& c);    // duet run; duet render; duet validate
void add_bench_e1_commands(Commands& c);  // duet bench e1
void add_render_commands(Commands& c);  // duet bench render
void add_cycle_commands(Commands& c);   // duet bench cycle

}  // namespace duet::app
