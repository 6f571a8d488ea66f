// Google Benchmark of core's rigid-body calls for the QP's 19 joints against MuJoCo's calls for the
// same quantities on the same robot and state (the figures of `duet bench rbd`, which alternates
// the two in blocks and is the one to quote).

#include <benchmark/benchmark.h>

#include <memory>

#include "model_check.hpp"

namespace {

duet::app::RbdCalls& calls() {
  static const std::unique_ptr<duet::app::RbdCalls> instance = std::make_unique<duet::app::RbdCalls>(
      "models/duet.urdf", "models/duet_scene.xml", "models/home_pose.yaml");
  return *instance;
}

// forward_kinematics + crba + nonlinear_effects + both hands' frame_pose, frame_jacobian, J̇q̇
void BM_RbdCore(benchmark::State& state) {
  auto& c = calls();
  for (auto _ : state) c.core();
  if (!c.results_finite()) state.SkipWithError("non-finite results");
}
BENCHMARK(BM_RbdCore);

// mj_kinematics, mj_comPos, mj_crb + mj_fullM, mj_comVel + mj_rne, mj_jacSite for both sites
void BM_RbdMujoco(benchmark::State& state) {
  auto& c = calls();
  for (auto _ : state) c.mujoco();
  if (!c.results_finite()) state.SkipWithError("non-finite results");
}
BENCHMARK(BM_RbdMujoco);

void BM_RbdCoreForwardKinematics(benchmark::State& state) {
  auto& c = calls();
  for (auto _ : state) c.core_forward_kinematics();
}
BENCHMARK(BM_RbdCoreForwardKinematics);

// crba alone (the position pass is reused: the q of the last forward_kinematics)
void BM_RbdCoreCrba(benchmark::State& state) {
  auto& c = calls();
  c.core_forward_kinematics();
  for (auto _ : state) c.core_crba();
}
BENCHMARK(BM_RbdCoreCrba);

void BM_RbdCoreNonlinearEffects(benchmark::State& state) {
  auto& c = calls();
  c.core_forward_kinematics();
  for (auto _ : state) c.core_nonlinear_effects();
}
BENCHMARK(BM_RbdCoreNonlinearEffects);

void BM_RbdCoreFrames(benchmark::State& state) {
  auto& c = calls();
  c.core_forward_kinematics();
  for (auto _ : state) c.core_frames();
}
BENCHMARK(BM_RbdCoreFrames);

}  // namespace
