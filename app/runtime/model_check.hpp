#pragma once
// core's robot model against MuJoCo's (docs/robot-model.md, "Model agreement"): the same URDF
// robot, loaded by core from the URDF and by MuJoCo from the generated MJCF scene, must give the
// same hand poses, Jacobians, J̇q̇, M and h for the QP's joints. Used by `duet model check` and by
// the CTest cross-check in tests/rbd. `duet bench rbd` times the two on the same state.

#include <memory>
#include <string>
#include <vector>

#include "duet/types.hpp"

namespace duet::app {

struct ModelCheckOptions {
  std::string urdf = "models/duet.urdf";        // resolved with data_path()
  std::string mjcf = "models/duet_scene.xml";
  int samples = 200;
  unsigned seed = 1;
};

// One compared quantity: the largest discrepancy over the samples against its tolerance.
struct ModelCheckRow {
  std::string quantity;
  std::string measure;  // "abs" or "rel" (relative to the norm of MuJoCo's value)
  double worst = 0.0;
  double tolerance = 0.0;
  int worst_sample = -1;
  bool ok() const { return worst <= tolerance; }
};

struct ModelCheckReport {
  std::string urdf, mjcf;
  int samples = 0;
  std::vector<ModelCheckRow> rows;
  bool all_ok() const;
  std::string table() const;  // printable, one line per row
};

// Over `samples` random states (QP joints uniform in their limits, velocities in ±q̇_max, the
// other joints at random fixed values set in both models, free base at the identity at rest)
// compares r_ee / l_ee positions and rotations (site_xpos / site_xmat after mj_kinematics),
// Jacobians (mj_jacSite), M (mj_fullM), h (qfrc_bias from mj_rne) and J̇q̇ (against a central
// difference of MuJoCo's J q̇ along q̇). Throws InputError for a missing or bad file or name.
ModelCheckReport check_model_against_mujoco(const ModelCheckOptions& options);

// `duet bench rbd`: medians and p99 of core's {forward_kinematics, crba, nonlinear_effects, both
// hands' frame_pose + frame_jacobian + frame_acceleration_bias} against MuJoCo's {mj_kinematics,
// mj_comPos, mj_crb + mj_fullM, mj_comVel + mj_rne, mj_jacSite ×2}, at the home pose with seeded
// random velocities, timed call by call in alternating blocks.
struct RbdBenchResult {
  int calls = 0;  // per side
  double core_median_us = 0, core_p99_us = 0, mujoco_median_us = 0, mujoco_p99_us = 0;
  double ratio_median = 0;  // core / mujoco
  // core's parts, medians of a separate pass
  double fk_median_us = 0, crba_median_us = 0, nle_median_us = 0, frames_median_us = 0;
};
// The timed calls, on both models of the robot at the home pose (for bench_rbd and the Google
// Benchmark in tests/bench). Each core() / mujoco() / core_forward_kinematics() moves to a new q.
class RbdCalls {
 public:
  RbdCalls(const std::string& urdf, const std::string& mjcf, const std::string& home_pose);
  ~RbdCalls();
  RbdCalls(const RbdCalls&) = delete;
  RbdCalls& operator=(const RbdCalls&) = delete;
  void core();    // forward_kinematics, crba, nonlinear_effects, core_frames()
  void mujoco();  // mj_kinematics, mj_comPos, mj_crb, mj_fullM, mj_comVel, mj_rne, mj_jacSite ×2
  void core_forward_kinematics();
  void core_crba();               // at the q of the last core_forward_kinematics()
  void core_nonlinear_effects();  // likewise
  void core_frames();  // both hands: frame_pose, frame_jacobian, frame_acceleration_bias
  bool results_finite() const;

 private:
  const VectorXd& next_q();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

RbdBenchResult bench_rbd(const std::string& urdf, const std::string& mjcf, const std::string& home_pose,
                         int blocks, int block_size);

}  // namespace duet::app
