#pragma once
// The `duet` command's subcommands. Each area of the program adds its own in its own file
// (app/cli/cmd_<area>.cpp) through one add_*_commands function, called from main.cpp.
//
// Exit codes: app/runtime/exit_codes.hpp (a run's summary records its own). A subcommand's
// callback stores its code in Commands::exit_code; exceptions thrown from a callback are mapped by
// main(): duet::InputError -> 2, anything else -> 3.

#include <CLI/CLI.hpp>

#include "exit_codes.hpp"

namespace duet::app {

struct Commands {
  CLI::App& root;   // `duet`
  CLI::App& bench;  // `duet bench`: one subcommand per benchmark (rbd, qp, cycle, e1, render)
  int& exit_code;
};

void add_run_commands(Commands& c);           // duet run
void add_render_commands(Commands& c);        // duet render
void add_validate_commands(Commands& c);      // duet validate
void add_bench_e1_commands(Commands& c);      // duet bench e1
void add_qp_commands(Commands& c);            // duet qp solve; duet bench qp
void add_model_commands(Commands& c);         // duet model check; duet bench rbd
void add_bench_render_commands(Commands& c);  // duet bench render
void add_bench_cycle_commands(Commands& c);   // duet bench cycle
void add_compare_commands(Commands& c);       // duet compare
void add_sweep_commands(Commands& c);         // duet sweep plan, run-one, parallel, slurm, status, collect
void add_report_commands(Commands& c);        // duet report

}  // namespace duet::app
