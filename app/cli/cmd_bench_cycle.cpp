// `duet bench cycle`: the time of one full control cycle (model update, QP build, solve,
// integration, stabilizer) of the 19-DoF IK with one bimanual method (--method, an ik.method value;
// default constrained) on a recorded trajectory
// (app/runtime/cycle_workload.hpp). Goal: median ≤ 20 µs, p99 ≤ 50 µs. A reference measured in the
// same run, in alternating blocks (the model update alone: FK + crba + nle at the same states),
// shows how much of the cycle the rigid-body algorithms take and makes machine noise visible.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "build_info.hpp"
#include "collision_spec.hpp"
#include "duet/ik/balance.hpp"
#include "duet/ik/self_collision.hpp"
#include "commands.hpp"
#include "cycle_workload.hpp"
#include "paths.hpp"
#include "duet/error.hpp"
#include "robot_setup.hpp"
#include "settings_table.hpp"

namespace duet::app {
namespace {

struct CycleBenchOptions {
  bool json = false;
  int passes = 3;  // passes over the recorded trajectory
  std::string urdf = "models/duet.urdf", home = "models/home_pose.yaml";
  bool self_collision = false;  // with the self-collision rows (models/self_collision.yaml, defaults)
  std::string collision = "models/self_collision.yaml";
  bool balance = false;  // with the balance rows (defaults of ik.balance)
  std::string method = "constrained";
};

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<size_t>(k)];
}

// core's IK defaults with --method, --self-collision and --balance
ik::IKSettings bench_settings(const CycleBenchOptions& o) {
  ik::IKSettings settings;
  settings.mode = ik::Mode::Constrained;
  bool known = false;
  for (const auto& [name, mode] : method_names()) {
    if (o.method != name) continue;
    settings.mode = mode;
    known = true;
  }
  if (!known) throw InputError("--method " + o.method, "", "'" + o.method + "' is not an ik.method");
  settings.self_collision.enabled = o.self_collision;
  settings.balance.enabled = o.balance;
  return settings;
}

void run_cycle_bench(const CycleBenchOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto home = read_home_pose(data_path(o.home).string());
  std::map<std::string, double> held = home;
  for (const auto& name : qp_joint_names()) held.erase(name);
  const RobotModel model = RobotModel::from_urdf(data_path(o.urdf).string(), qp_joint_names(), held);
  VectorXd q_home(model.nv());
  for (int i = 0; i < model.nv(); ++i) q_home[i] = home.at(qp_joint_names()[static_cast<size_t>(i)]);

  const ik::IKSettings settings = bench_settings(o);
  std::unique_ptr<collision::CollisionModel> cm;
  ik::ConstraintBlocks blocks;
  if (o.self_collision) {
    cm = std::make_unique<collision::CollisionModel>(
        collision::CollisionModel::from_urdf(model, read_collision_spec(data_path(o.collision).string())));
    blocks.push_back(std::make_unique<ik::SelfCollisionBlock>(model, *cm));
  }
  if (o.balance) blocks.push_back(std::make_unique<ik::BalanceBlock>(model));
  CycleWorkload work(model, q_home, settings, 20.0, std::move(blocks));
  RobotData ref_data(model);
  const int fA = model.frame_id("r_ee"), fB = model.frame_id("l_ee");
  Matrix6Xd J(6, model.nv());

  const int n = work.size(), block = 100;
  std::vector<double> cycle_us, solve_us, ref_us;
  cycle_us.reserve(static_cast<size_t>(n * o.passes));
  solve_us.reserve(cycle_us.capacity());
  ref_us.reserve(cycle_us.capacity());
  int active_cycles = 0, relaxed = 0, held_cycles = 0, max_iterations = 0, sc_rows_max = 0, sc_row_cycles = 0;
  for (int pass = 0; pass < o.passes; ++pass) {
    work.restart();
    for (int k0 = 0; k0 < n; k0 += block) {
      const int k1 = std::min(n, k0 + block);
      // a block of full cycles
      for (int k = k0; k < k1; ++k) {
        const auto t0 = Clock::now();
        const ik::CycleReport& r = work.cycle(k);
        cycle_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        solve_us.push_back(r.solve_time_us);
        active_cycles += r.active_rows > 0 ? 1 : 0;
        relaxed += r.outcome == ik::CycleOutcome::Relaxed;
        held_cycles += r.outcome == ik::CycleOutcome::Held;
        max_iterations = std::max(max_iterations, r.iterations);
        sc_rows_max = std::max(sc_rows_max, r.self_collision_rows);
        sc_row_cycles += r.self_collision_rows > 0;
      }
      // the reference block: the model update alone at the state the cycles reached
      const VectorXd q = work.ik().q_ref(), qd = work.ik().qd_ref();
      for (int k = k0; k < k1; ++k) {
        const auto t0 = Clock::now();
        forward_kinematics(model, ref_data, q, qd);
        frame_jacobian(model, ref_data, fA, J);
        frame_jacobian(model, ref_data, fB, J);
        crba(model, ref_data, q);
        nonlinear_effects(model, ref_data, q, qd);
        ref_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      }
    }
  }
  const double cyc_med = quantile(cycle_us, 0.5), cyc_p99 = quantile(cycle_us, 0.99);
  const double sol_med = quantile(solve_us, 0.5), sol_p99 = quantile(solve_us, 0.99);
  const double ref_med = quantile(ref_us, 0.5);
  const int cycles = static_cast<int>(cycle_us.size());
  if (o.json) {
    const nlohmann::json j = {{"cycles", cycles},
                              {"mode", std::string(ik::to_string(settings.mode))},
                              {"method", o.method},
                              {"nv", model.nv()},
                              {"cycle_median_us", cyc_med},
                              {"cycle_p99_us", cyc_p99},
                              {"solve_median_us", sol_med},
                              {"solve_p99_us", sol_p99},
                              {"reference_model_update_median_us", ref_med},
                              {"ratio_cycle_to_reference", ref_med > 0 ? cyc_med / ref_med : 0.0},
                              {"cycles_with_active_rows", active_cycles},
                              {"relaxed", relaxed},
                              {"held", held_cycles},
                              {"max_iterations", max_iterations},
                              {"self_collision", o.self_collision},
                              {"balance", o.balance},
                              {"self_collision_row_cycles", sc_row_cycles},
                              {"self_collision_max_rows", sc_rows_max},
                              {"goal_median_us", 20.0},
                              {"goal_p99_us", 50.0},
                              {"build_isa", build_isa()}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("cycle: %d cycles of the 19-DoF IK, method %s, Table I sine at 0.05 Hz (recorded)\n", cycles,
              o.method.c_str());
  std::printf("  full cycle (IK step + stabilizer)  median %7.2f us   p99 %7.2f us   (goal <= 20 / <= 50)\n", cyc_med,
              cyc_p99);
  std::printf("  QP solve(s)                        median %7.2f us   p99 %7.2f us\n", sol_med, sol_p99);
  std::printf("  reference: FK + 2 J + crba + nle   median %7.2f us   (ratio cycle/reference %.2f)\n", ref_med,
              ref_med > 0 ? cyc_med / ref_med : 0.0);
  std::printf("  cycles with active rows %d, relaxed %d, held %d, max iterations %d; built for %s\n", active_cycles,
              relaxed, held_cycles, max_iterations, build_isa());
  if (o.self_collision)
    std::printf("  self-collision rows: in %d cycles, at most %d at once\n", sc_row_cycles, sc_rows_max);
}

}  // namespace

void add_bench_cycle_commands(Commands& c) {
  auto o = std::make_shared<CycleBenchOptions>();
  CLI::App& cmd = *c.bench.add_subcommand("cycle", "Time one full control cycle (IK + stabilizer) of one ik.method");
  cmd.add_option("--method", o->method, "ik.method: constrained, weighted, nullspace, velocity_box, hierarchical")
      ->capture_default_str();
  cmd.add_flag("--json", o->json, "print one JSON object of named figures");
  cmd.add_option("--passes", o->passes, "passes over the recorded trajectory")->capture_default_str()->check(CLI::PositiveNumber);
  cmd.add_option("--urdf", o->urdf)->capture_default_str();
  cmd.add_option("--home", o->home, "home pose (YAML)")->capture_default_str();
  cmd.add_flag("--self-collision", o->self_collision, "with the self-collision rows (defaults of ik.self_collision)");
  cmd.add_option("--collision", o->collision, "self-collision model (YAML)")->capture_default_str();
  cmd.add_flag("--balance", o->balance, "with the balance rows (defaults of ik.balance)");
  cmd.callback([o] { run_cycle_bench(*o); });
}

}  // namespace duet::app
