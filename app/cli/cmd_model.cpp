// `duet model check`: core's robot model against MuJoCo's. `duet bench rbd`: their speed.

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "model_check.hpp"

namespace duet::app {

void add_model_commands(Commands& c) {
  CLI::App& model = *c.root.add_subcommand("model", "The robot model");
  model.require_subcommand(1);

  auto check = std::make_shared<ModelCheckOptions>();
  CLI::App& cmd_check = *model.add_subcommand(
      "check", "Compare core's kinematics and dynamics of the QP joints with MuJoCo's over random states");
  cmd_check.add_option("--samples", check->samples, "number of random states (at least 200 for acceptance)")
      ->capture_default_str();
  cmd_check.add_option("--seed", check->seed, "seed of the random states")->capture_default_str();
  cmd_check.add_option("--urdf", check->urdf, "robot URDF (core's model)")->capture_default_str();
  cmd_check.add_option("--mjcf", check->mjcf, "MuJoCo scene generated from it")->capture_default_str();
  cmd_check.callback([check, &exit_code = c.exit_code] {
    const ModelCheckReport report = check_model_against_mujoco(*check);
    std::fputs(report.table().c_str(), stdout);
    std::printf("%s\n", report.all_ok() ? "all within tolerance" : "DISAGREEMENT beyond tolerance");
    exit_code = report.all_ok() ? kExitOk : kExitExpectFailed;
  });

  struct BenchOptions {
    bool json = false;
    int blocks = 100, block_size = 200;
    std::string urdf = "models/duet.urdf", mjcf = "models/duet_scene.xml", home = "models/home_pose.yaml";
  };
  auto bench = std::make_shared<BenchOptions>();
  CLI::App& cmd_bench = *c.bench.add_subcommand(
      "rbd", "Time core's FK + M + h + both hands' pose, Jacobian and J̇q̇ against MuJoCo's calls, same state");
  cmd_bench.add_flag("--json", bench->json, "print one JSON object of named figures");
  cmd_bench.add_option("--blocks", bench->blocks, "alternating blocks per side")->capture_default_str();
  cmd_bench.add_option("--block-size", bench->block_size, "calls per block")->capture_default_str();
  cmd_bench.add_option("--urdf", bench->urdf)->capture_default_str();
  cmd_bench.add_option("--mjcf", bench->mjcf)->capture_default_str();
  cmd_bench.add_option("--home", bench->home, "home pose (YAML) giving the state")->capture_default_str();
  cmd_bench.callback([bench] {
    const RbdBenchResult r = bench_rbd(bench->urdf, bench->mjcf, bench->home, bench->blocks, bench->block_size);
    if (bench->json) {
      const nlohmann::json j = {{"calls_per_side", r.calls},
                                {"core_median_us", r.core_median_us},
                                {"core_p99_us", r.core_p99_us},
                                {"mujoco_median_us", r.mujoco_median_us},
                                {"mujoco_p99_us", r.mujoco_p99_us},
                                {"ratio_core_over_mujoco", r.ratio_median},
                                {"core_forward_kinematics_median_us", r.fk_median_us},
                                {"core_crba_median_us", r.crba_median_us},
                                {"core_nonlinear_effects_median_us", r.nle_median_us},
                                {"core_frames_median_us", r.frames_median_us}};
      std::printf("%s\n", j.dump(2).c_str());
      return;
    }
    std::printf("rbd: %d calls per side, alternating blocks\n", r.calls);
    std::printf("  core    FK + crba + nle + 2 x (pose, J, Jdot qdot)   median %7.3f us   p99 %7.3f us\n",
                r.core_median_us, r.core_p99_us);
    std::printf("  MuJoCo  kinematics, comPos, crb+fullM, comVel+rne, 2 x jacSite   median %7.3f us   p99 %7.3f us\n",
                r.mujoco_median_us, r.mujoco_p99_us);
    std::printf("  ratio core/MuJoCo (medians) %.3f  (goal <= 1.0)\n", r.ratio_median);
    std::printf("  core parts (medians): FK %.3f us, crba %.3f us, nle %.3f us, frames %.3f us\n", r.fk_median_us,
                r.crba_median_us, r.nle_median_us, r.frames_median_us);
  });
}

}  // namespace duet::app
