#pragma once
// Desired end-effector pose generators (Fig. 3(a)): each gives, at time t (seconds from the start of
// its phase), the desired pose X_WE of a hand and its twist [v; ω] in W.
//
//   SineGenerator     Table I: p(t) = p_c + a_p ∘ sin(2π f t + φ), θ(t) = a_o ∘ sin(2π f t + φ),
//                     R(t) = exp(θ(t)) R_c (θ a world-frame rotation vector), ω = J_l(θ) θ̇
//   HoldGenerator     a constant pose
//   MinJerkGenerator  p = p0 + s(τ)(p1 − p0), R = R0 exp(s(τ) log(R0ᵀR1)), s = 10τ³ − 15τ⁴ + 6τ⁵
//   ReplayGenerator   a recorded operator wrist trajectory (time, position, quaternion), linearly
//                     interpolated (slerp for rotations) and low-pass filtered as in Fig. 3(a):
//                     first order, ẏ = (x − y)/T_f, on R³ and on SO(3) (ω = log(R_x R_yᵀ)/T_f)
//
// sample() allocates nothing. ReplayGenerator keeps filter state and must be sampled at
// non-decreasing times (a reset() starts it over).

#include <memory>
#include <string>
#include <vector>

#include "duet/types.hpp"

namespace duet {

struct PoseSample {
  Isometry3d X = Isometry3d::Identity();  // X_WE
  Vector6d V = Vector6d::Zero();          // [v; ω] in W
};

class PoseGenerator {
 public:
  virtual ~PoseGenerator() = default;
  virtual PoseSample sample(double t) = 0;
  virtual void reset() {}
};

class HoldGenerator final : public PoseGenerator {
 public:
  explicit HoldGenerator(const Isometry3d& X) : X_(X) {}
  PoseSample sample(double) override { return {X_, Vector6d::Zero()}; }

 private:
  Isometry3d X_;
};

struct SineParams {
  Vector3d position_amplitude = Vector3d::Zero();     // m, per axis of W
  Vector3d orientation_amplitude = Vector3d::Zero();  // rad, per axis of W
  double frequency = 0.0;                             // Hz
  Vector3d phase = Vector3d::Zero();                  // rad, per axis (same for position and orientation)
};

class SineGenerator final : public PoseGenerator {
 public:
  SineGenerator(const Isometry3d& X_center, const SineParams& params) : X_c_(X_center), p_(params) {}
  PoseSample sample(double t) override;

 private:
  Isometry3d X_c_;
  SineParams p_;
};

class MinJerkGenerator final : public PoseGenerator {
 public:
  MinJerkGenerator(const Isometry3d& X_start, const Isometry3d& X_end, double duration);
  PoseSample sample(double t) override;

 private:
  Isometry3d X0_;
  Vector3d dp_;    // p1 − p0
  Vector3d dphi_;  // log(R0ᵀ R1), in the start frame
  double T_;
};

struct WristSample {
  double t;
  Vector3d p;
  Quaterniond q;
};

class ReplayGenerator final : public PoseGenerator {
 public:
  // `samples` strictly increasing in time; `filter_time_constant` ≥ 0 (0: no filter).
  // `X_offset` maps the recording's frame into W: X = X_offset · X_recorded.
  ReplayGenerator(std::vector<WristSample> samples, double filter_time_constant, const Isometry3d& X_offset);
  PoseSample sample(double t) override;
  void reset() override;
  double duration() const { return samples_.back().t - samples_.front().t; }

 private:
  Isometry3d interpolate(double t, Vector6d& V_raw);
  std::vector<WristSample> samples_;
  double T_f_;
  Isometry3d X_offset_;
  std::size_t cursor_ = 0;
  bool started_ = false;
  double t_prev_ = 0.0;
  Isometry3d X_filt_ = Isometry3d::Identity();
};

// Reads a wrist trajectory CSV: a header line, then rows `t, px, py, pz, qw, qx, qy, qz`
// (quaternions are normalised; time strictly increasing). Throws InputError naming file:line and
// the column for a bad number, NaN/Inf, a wrong column count, non-increasing time, a zero quaternion.
std::vector<WristSample> read_wrist_csv(const std::string& path);

}  // namespace duet
