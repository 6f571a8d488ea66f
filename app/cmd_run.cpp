// duet run SCENARIO, duet validate FILE...

#include <cstdio>

#include "commands.hpp"
#include "duet/error.hpp"
#include "run.hpp"
#include "scenario.hpp"

namespace duet::app {

void add_run_commands(Commands& c) {
  struct Args {
    std::string scenario, out;
    std::vector<std::string> sets;
    bool quiet = false;
    std::vector<std::string> files;
  };
  auto args = std::make_shared<Args>();

  CLI::App* run = c.root.add_subcommand("run", "Run a scenario: closed loop of controller and MuJoCo plant");
  run->add_option("scenario", args->scenario, "Scenario file (YAML)")->required();
  run->add_option("--out", args->out, "Results folder (default runs/<name>-<time>)");
  run->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE (VALUE read as YAML); repeatable")
      ->allow_extra_args(false);
  run->add_flag("--quiet", args->quiet, "No progress line");
  run->callback([args, &c] {
    const Scenario s = load_scenario(args->scenario, args->sets);
    RunOptions opt;
    opt.out_dir = args->out;
    opt.quiet = args->quiet;
    const RunResult r = run_scenario(s, opt);
    const auto& sm = r.summary;
    if (!args->quiet) {
      std::fprintf(stderr, "%s: %s in %s\n", s.name.c_str(),
                   r.exit_code == 0 ? "pass" : r.exit_code == 1 ? "FAIL" : "stopped", r.out_dir.c_str());
      for (const auto& v : sm["verdict"])
        std::fprintf(stderr, "  [%s] %s\n", v["pass"].get<bool>() ? "pass" : "FAIL", v["expect"].get<std::string>().c_str());
      if (!sm["failure"].is_null()) std::fprintf(stderr, "  failure: %s\n", sm["failure"].get<std::string>().c_str());
    }
    c.exit_code = r.exit_code;
  });

  CLI::App* validate = c.root.add_subcommand("validate", "Check scenario files without running them");
  validate->add_option("files", args->files, "Scenario files")->required();
  validate->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE");
  validate->callback([args, &c] {
    int bad = 0;
    for (const std::string& f : args->files) {
      try {
        load_scenario(f, args->sets);
        std::printf("%s: ok\n", f.c_str());
      } catch (const InputError& e) {
        std::fprintf(stderr, "duet: error: %s\n", e.what());
        ++bad;
      }
    }
    c.exit_code = bad ? kExitBadInput : kExitOk;
  });
}

}  // namespace duet::app
