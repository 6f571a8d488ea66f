// duet bench e1: the closed loop of E1 against its limit, MuJoCo stepping the same model alone
// (same timestep, zero controls), both measured in one run.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "paths.hpp"
#include "robot_setup.hpp"
#include "run.hpp"
#include "scenario.hpp"

namespace duet::app {

void add_bench_e1_commands(Commands& c) {
  struct Args {
    std::string scenario = "scenarios/e1_tracking_constrained.yaml";
    double duration = 0.0;
    bool json = false;
    std::vector<std::string> sets;
  };
  auto args = std::make_shared<Args>();
  CLI::App* b = c.bench.add_subcommand("e1", "E1 closed loop (controller, plant, log) against bare MuJoCo stepping");
  b->add_option("--scenario", args->scenario, "Scenario to run")->capture_default_str();
  b->add_option("--duration", args->duration, "Simulated seconds (default: the scenario's)")->check(CLI::PositiveNumber);
  b->add_flag("--json", args->json, "One JSON object of named figures");
  b->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE (e.g. plant.self_contacts=true)");
  b->callback([args, &c] {
    namespace fs = std::filesystem;
    std::vector<std::string> sets = args->sets;
    if (args->duration > 0) sets.push_back("duration=" + std::to_string(args->duration));
    const Scenario s = load_scenario(data_path(args->scenario).string(), sets);

    // bare MuJoCo: the same scene at home, zero controls, the scenario's duration
    RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
    robot.plant.set_timestep(s.ik.dt / s.substeps);  // the closed loop's physics step
    robot.plant.set_self_contacts(s.plant_self_contacts);  // and its contact pairs
    const mjModel& m = robot.plant.model();
    mjData* d = &robot.plant.mutable_data();
    mju_zero(d->ctrl, m.nu);
    const auto steps = static_cast<long>(std::llround(s.duration / m.opt.timestep));
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < steps; ++i) mj_step(&m, d);
    const double bare_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double bare_rtf = s.duration / bare_wall;

    // duet's closed loop, logging included, into a scratch folder
    RunOptions opt;
    opt.quiet = true;
    opt.out_dir = (fs::temp_directory_path() / ("duet-bench-e1-" + std::to_string(::getpid()))).string();
    const RunResult r = run_scenario(s, opt);
    fs::remove_all(opt.out_dir);
    const double loop_rtf = r.summary["realtime_factor"].get<double>();
    // the CPU time of both of the loop's threads (control, log writer): the work, wherever it ran
    const double loop_cpu_rtf = s.duration / r.summary["cpu_s"].get<double>();

    const nlohmann::json out{{"scenario", s.name},
                             {"duration_s", s.duration},
                             {"timestep_s", m.opt.timestep},
                             {"control_dt_s", s.ik.dt},
                             {"self_contacts", s.plant_self_contacts},
                             {"bare_mujoco_realtime_factor", bare_rtf},
                             {"closed_loop_realtime_factor", loop_rtf},
                             {"ratio", loop_rtf / bare_rtf},
                             {"closed_loop_cpu_realtime_factor", loop_cpu_rtf},
                             {"cpu_ratio", loop_cpu_rtf / bare_rtf},
                             {"cycle_us_median", r.summary["qp"]["cycle_us"]["median"]},
                             {"qp_solve_us_median", r.summary["qp"]["solve_us"]["median"]}};
    if (args->json) {
      std::printf("%s\n", out.dump().c_str());
    } else {
      std::printf("E1 closed loop vs bare MuJoCo (%s, %.1f s simulated, timestep %.4f s)\n", s.name.c_str(), s.duration,
                  m.opt.timestep);
      std::printf("  bare MuJoCo (mj_step, zero controls)  %8.2f x real time\n", bare_rtf);
      std::printf("  duet closed loop (IK, stabilizer, log) %8.2f x real time\n", loop_rtf);
      std::printf("  ratio                                  %8.3f   (goal >= 0.8)\n", loop_rtf / bare_rtf);
      std::printf("  closed loop in CPU time (both threads) %8.2f x real time, ratio %.3f\n", loop_cpu_rtf,
                  loop_cpu_rtf / bare_rtf);
    }
    c.exit_code = r.exit_code == kExitOk || r.exit_code == kExitExpectFailed ? kExitOk : r.exit_code;
  });
}

}  // namespace duet::app
