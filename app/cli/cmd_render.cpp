// duet render SCENARIO --at T,...: the run up to the last still, PNG stills at the chosen times

#include <cstdio>

#include "commands.hpp"
#include "duet/error.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "view_options.hpp"

namespace duet::app {

void add_render_commands(Commands& c) {
  struct Args {
    std::string scenario, out;
    std::vector<std::string> sets;
    bool quiet = false;
    RenderSettings render;
    std::vector<double> at;
  };
  auto args = std::make_shared<Args>();

  CLI::App* render = c.root.add_subcommand("render", "Run a scenario up to chosen times and write PNG stills there");
  render->add_option("scenario", args->scenario, "Scenario file (YAML)")->required();
  render->add_option("--at", args->at, "Simulated times of the stills, s (comma-separated)")
      ->required()->delimiter(',')->check(CLI::NonNegativeNumber);
  render->add_option("--out", args->out, "Results folder (default runs/<name>-<time>)");
  render->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE");
  render->add_flag("--quiet", args->quiet, "No progress line");
  add_view_options(*render, args->render);
  render->callback([args, &c] {
    const Scenario s = load_scenario(args->scenario, args->sets);
    for (double t : args->at)
      if (t > s.duration) throw InputError("--at", "", "time " + std::to_string(t) + " s is past the scenario's duration");
    RunOptions opt;
    opt.out_dir = args->out;
    opt.quiet = args->quiet;
    opt.render = args->render;
    opt.render.stills = args->at;
    const RunResult r = run_scenario(s, opt);
    if (!args->quiet) std::fprintf(stderr, "%s: stills in %s\n", s.name.c_str(), r.out_dir.c_str());
    const auto& err = r.summary["render"]["error"];
    c.exit_code = !err.is_null() ? kExitRuntimeFailure : r.exit_code == kExitExpectFailed ? kExitOk : r.exit_code;
  });
}

}  // namespace duet::app
