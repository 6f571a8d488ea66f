// duet: the command-line program. See `duet --help` and README.md.

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "duet/error.hpp"

int main(int argc, char** argv) {
  using namespace duet::app;
  CLI::App root{"duet: QP inverse kinematics for precise bimanual manipulation, in MuJoCo", "duet"};
  root.require_subcommand(1);
  root.set_help_all_flag("--help-all", "Print help for every subcommand");
  CLI::App& bench = *root.add_subcommand("bench", "Measure speed against a reference measured in the same run");
  bench.require_subcommand(1);

  int exit_code = kExitOk;
  Commands commands{root, bench, exit_code};
  add_run_commands(commands);
  add_render_commands(commands);
  add_validate_commands(commands);
  add_bench_e1_commands(commands);
  add_qp_commands(commands);
  add_model_commands(commands);
  add_bench_render_commands(commands);
  add_bench_cycle_commands(commands);
  add_compare_commands(commands);
  add_sweep_commands(commands);
  add_report_commands(commands);

  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = root.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  } catch (const duet::InputError& e) {
    std::fprintf(stderr, "duet: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet: failure: %s\n", e.what());
    return kExitRuntimeFailure;
  }
  return exit_code;
}
