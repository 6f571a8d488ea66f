// duet run SCENARIO, duet validate FILE... (or --keys-markdown)

#include <cstdio>

#include "commands.hpp"
#include "duet/error.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "settings_table.hpp"

namespace duet::app {

void add_run_commands(Commands& c) {
  struct Args {
    std::string scenario, out;
    std::vector<std::string> sets;
    bool quiet = false, no_timing = false, keys_markdown = false;
    std::vector<std::string> files;
    RenderSettings render;
    std::vector<double> at;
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
  const auto add_view_options = [&](CLI::App* cmd) {
    cmd->add_option("--camera", args->render.camera, "Camera of the MJCF (front, side, head_rgb, ...)")
        ->capture_default_str();
    cmd->add_option("--width", args->render.width, "Frame width in pixels (even for video)")
        ->check(CLI::Range(16, 4096))->capture_default_str();
    cmd->add_option("--height", args->render.height, "Frame height in pixels (even for video)")
        ->check(CLI::Range(16, 4096))->capture_default_str();
    cmd->add_flag("--ghost", args->render.ghost, "Draw the IK reference posture as a translucent ghost");
  };
  run->add_flag("--video", args->render.video, "Write video.mp4 (H.264, fragmented MP4) through ffmpeg");
  run->add_flag("--frames", args->render.frames, "Write every frame as frames/frame_NNNNNN.png");
  run->add_option("--fps", args->render.fps, "Frames per second of simulated time")
      ->check(CLI::Range(0.1, 240.0))->capture_default_str();
  add_view_options(run);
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
      for (const auto& v : sm["verdict"])
        std::fprintf(stderr, "  [%s] %s\n", v["pass"].get<bool>() ? "pass" : "FAIL", v["expect"].get<std::string>().c_str());
      if (!sm["failure"].is_null()) std::fprintf(stderr, "  failure: %s\n", sm["failure"].get<std::string>().c_str());
    }
    c.exit_code = r.exit_code;
  });

  CLI::App* render = c.root.add_subcommand("render", "Run a scenario up to chosen times and write PNG stills there");
  render->add_option("scenario", args->scenario, "Scenario file (YAML)")->required();
  render->add_option("--at", args->at, "Simulated times of the stills, s (comma-separated)")
      ->required()->delimiter(',')->check(CLI::NonNegativeNumber);
  render->add_option("--out", args->out, "Results folder (default runs/<name>-<time>)");
  render->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE");
  render->add_flag("--quiet", args->quiet, "No progress line");
  add_view_options(render);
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

  CLI::App* validate = c.root.add_subcommand("validate", "Check scenario files without running them");
  validate->add_option("files", args->files, "Scenario files");
  validate->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE");
  validate->add_flag("--keys-markdown", args->keys_markdown,
                     "Print the reference of the settings keys (the table of docs/scenarios.md) and exit");
  validate->callback([args, &c] {
    if (args->keys_markdown) {
      std::fputs(settings_markdown().c_str(), stdout);
      c.exit_code = kExitOk;
      return;
    }
    if (args->files.empty()) throw CLI::RequiredError("files");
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
