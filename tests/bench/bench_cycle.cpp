// One full control cycle (IK step + stabilizer) of the 19-DoF QP in `constrained` mode on the recorded
// Table I trajectory (app/runtime/cycle_workload.hpp), next to its reference in the same binary: the model
// update alone (FK + 2 Jacobians + crba + nle). `duet bench cycle` prints median and p99.

#include <benchmark/benchmark.h>

#include <memory>

#include "collision_spec.hpp"
#include <string>

#include "cycle_workload.hpp"
#include "duet/ik/self_collision.hpp"
#include "paths.hpp"
#include "robot_setup.hpp"

namespace {

using namespace duet;

const RobotModel& bench_model(VectorXd& q_home) {
  static const auto home = app::read_home_pose(app::data_path("models/home_pose.yaml").string());
  static const RobotModel model = [] {
    std::map<std::string, double> held = home;
    for (const auto& name : app::qp_joint_names()) held.erase(name);
    return RobotModel::from_urdf(app::data_path("models/duet.urdf").string(), app::qp_joint_names(), held);
  }();
  q_home.resize(model.nv());
  for (int i = 0; i < model.nv(); ++i) q_home[i] = home.at(app::qp_joint_names()[static_cast<size_t>(i)]);
  return model;
}

// the recorded cycles, over and over
void run_cycles(benchmark::State& state, const ik::IKSettings& settings) {
  VectorXd q_home;
  const RobotModel& model = bench_model(q_home);
  app::CycleWorkload work(model, q_home, settings);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(work.cycle(k).iterations);
    if (++k == work.size()) {
      k = 0;
      work.restart();
    }
  }
}

void BM_CycleConstrained(benchmark::State& state) { run_cycles(state, ik::IKSettings{}); }
BENCHMARK(BM_CycleConstrained)->MinTime(0.5);

const collision::CollisionModel& bench_collision_model(const RobotModel& model) {
  static const collision::CollisionModel cm = collision::CollisionModel::from_urdf(
      model, app::read_collision_spec(app::data_path("models/self_collision.yaml").string()));
  return cm;
}

// the same cycle with the self-collision rows (docs/self_collision.md)
void BM_CycleConstrainedSelfCollision(benchmark::State& state) {
  VectorXd q_home;
  const RobotModel& model = bench_model(q_home);
  ik::IKSettings s;
  s.self_collision.enabled = true;
  ik::ConstraintBlocks blocks;
  blocks.push_back(std::make_unique<ik::SelfCollisionBlock>(model, bench_collision_model(model)));
  app::CycleWorkload work(model, q_home, s, 20.0, std::move(blocks));
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(work.cycle(k).iterations);
    if (++k == work.size()) {
      k = 0;
      work.restart();
    }
  }
}
BENCHMARK(BM_CycleConstrainedSelfCollision)->MinTime(0.5);

// the 82 pair distances alone (FK included) at the home pose
void BM_SelfCollisionDistances(benchmark::State& state) {
  VectorXd q_home;
  const RobotModel& model = bench_model(q_home);
  const collision::CollisionModel& cm = bench_collision_model(model);
  RobotData data(model);
  collision::CollisionData cd(cm, model.nv());
  const VectorXd qd = VectorXd::Zero(model.nv());
  for (auto _ : state) {
    forward_kinematics(model, data, q_home, qd);
    collision::compute(cm, model, data, cd);
    benchmark::DoNotOptimize(cd.closest);
  }
}
BENCHMARK(BM_SelfCollisionDistances)->MinTime(0.5);
// the same cycle with each bimanual method (ik.method; docs/comparison.md), the argument a Mode
void BM_CycleMethod(benchmark::State& state) {
  ik::IKSettings settings;
  settings.mode = static_cast<ik::Mode>(state.range(0));
  state.SetLabel(std::string(ik::method_name(settings.mode)));
  run_cycles(state, settings);
}
BENCHMARK(BM_CycleMethod)
    ->Arg(static_cast<int>(ik::Mode::Task))
    ->Arg(static_cast<int>(ik::Mode::Nullspace))
    ->Arg(static_cast<int>(ik::Mode::VelocityBox))
    ->Arg(static_cast<int>(ik::Mode::Hierarchical))
    ->MinTime(0.5);

void BM_CycleReferenceModelUpdate(benchmark::State& state) {
  VectorXd q_home;
  const RobotModel& model = bench_model(q_home);
  RobotData data(model);
  Matrix6Xd J(6, model.nv());
  const VectorXd qd = VectorXd::Constant(model.nv(), 0.3);
  const int fA = model.frame_id("r_ee"), fB = model.frame_id("l_ee");
  for (auto _ : state) {
    forward_kinematics(model, data, q_home, qd);
    frame_jacobian(model, data, fA, J);
    frame_jacobian(model, data, fB, J);
    crba(model, data, q_home);
    nonlinear_effects(model, data, q_home, qd);
    benchmark::DoNotOptimize(data.h.data());
  }
}
BENCHMARK(BM_CycleReferenceModelUpdate)->MinTime(0.5);

}  // namespace
