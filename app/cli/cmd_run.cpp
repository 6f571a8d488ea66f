// duet run SCENARIO

#include <cstdio>

#include "commands.hpp"
#include "report_writer.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "view_options.hpp"

namespace duet::app {

void add_run_commands(Commands& c) {
  struct Args {
    std::string scenario, out;
    std::vector<std::string> sets;
    bool quiet = false, no_timing = false, report = false;
    RenderSettings render;
  };
  auto args = std::make_shared<Args>();

  CLI::App* run = c.root.add_subcommand("run", "Run a scenario: closed loop of controller and MuJoCo plant");
  run->add_option("scenario", args->scenario, "Scenario file (YAML)")->required();
  run->add_option("--out", args->out, "Results folder (default runs/<name>-<time>)");
  run->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE (VALUE read as YAML); repeatable")
      ->allow_extra_args(false);
  run->add_flag("--quiet", args->quiet, "No progress line");
  run->add_flag("--no-timing", args->no_timing,
                "Leave the wall-clock columns (qp_solve_us, cycle_us) out of log.csv: the same scenario, seed and "
                "build then give the same log byte for byte");
  run->add_flag("--video", args->render.video, "Write video.mp4 (H.264, fragmented MP4) through ffmpeg");
  run->add_flag("--frames", args->render.frames, "Write every frame as frames/frame_NNNNNN.png");
  run->add_option("--fps", args->render.fps, "Frames per second of simulated time")
      ->check(CLI::Range(0.1, 240.0))->capture_default_str();
  run->add_flag("--report", args->report, "Write report.html in the results folder after the run (duet report)");
  add_view_options(*run, args->render);
  run->callback([args, &c] {
    const Scenario s = load_scenario(args->scenario, args->sets);
    RunOptions opt;
    opt.out_dir = args->out;
    opt.quiet = args->quiet;
    opt.timing = !args->no_timing;
    opt.render = args->render;
    const RunResult r = run_scenario(s, opt);
    const auto& sm = r.summary;
    if (!args->quiet) {
      std::fprintf(stderr, "%s: %s in %s\n", s.name.c_str(),
                   r.exit_code == 0 ? "pass" : r.exit_code == 1 ? "FAIL" : "stopped", r.out_dir.c_str());
      for (const auto& v : sm["verdict"]) {
        std::fprintf(stderr, "  [%s] %s\n", v["pass"].get<bool>() ? "pass" : "FAIL", v["expect"].get<std::string>().c_str());
        if (v.contains("note")) std::fprintf(stderr, "         %s\n", v["note"].get<std::string>().c_str());
      }
      if (!sm["failure"].is_null()) std::fprintf(stderr, "  failure: %s\n", sm["failure"].get<std::string>().c_str());
    }
    c.exit_code = r.exit_code;
    if (args->report) {
      // the run's outputs are written: a report that cannot be is a run-time failure of its own
      try {
        const auto page = write_report(r.out_dir);
        if (!args->quiet) std::fprintf(stderr, "  report: %s\n", page.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "duet: report: %s\n", e.what());
        c.exit_code = kExitRuntimeFailure;
      }
    }
  });
}

}  // namespace duet::app
