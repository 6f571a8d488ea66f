// core against MuJoCo: the cross-check and the timing of `duet model check` / `duet bench rbd`.

#include "model_check.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <set>

#include "duet/error.hpp"
#include "duet/robot_model.hpp"
#include "duet/sim/mujoco_errors.hpp"
#include "duet/sim/plant.hpp"
#include "robot_setup.hpp"
#include "paths.hpp"

namespace duet::app {
namespace {

// tolerances of the agreement (docs/robot-model.md, "Model agreement")
constexpr double kTolPosition = 1e-9;   // m, absolute
constexpr double kTolRotation = 1e-9;   // rotation-matrix entries, absolute
constexpr double kTolJacobian = 1e-9;   // absolute
constexpr double kTolDynamics = 1e-8;   // M and h, relative to MuJoCo's norm
constexpr double kTolBias = 1e-6;       // J̇q̇ against a central difference, relative
constexpr double kFdStep = 1e-6;        // [NUMERIC] central-difference step along q̇ (s)
constexpr double kUnlimitedRange = M_PI;   // [NUMERIC] sampling range of joints without limits
constexpr double kUnlimitedSpeed = 2.0;    // [NUMERIC] rad/s for joints without a speed limit

using RowMajor3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
using RowMajorXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;


// Both models of the same robot and the maps between them.
struct Pair {
  std::string urdf, mjcf;
  std::unique_ptr<RobotModel> core;
  sim::ModelPtr m;
  sim::DataPtr d;
  std::vector<int> qpos_adr, dof_adr;  // of core's joints, in core's order
  int base_qpos = -1;                  // the robot's free joint
  int site[2] = {-1, -1};              // r_ee, l_ee
  int frame[2] = {-1, -1};
  std::vector<std::pair<int, double>> held_qpos;  // MuJoCo qpos address, value
};

// Loads both models. The robot's other 1-DoF joints are held at `held_value(name, lo, hi)`, set in
// both. Throws InputError for a missing file or a name one model lacks.
template <class HeldValue>
Pair load_pair(const std::string& urdf_rel, const std::string& mjcf_rel, HeldValue held_value) {
  Pair p;
  p.urdf = data_path(urdf_rel).string();
  p.mjcf = data_path(mjcf_rel).string();
  const std::vector<std::string>& joints = qp_joint_names();
  // core first, the QP joints only, to learn which MuJoCo bodies are the URDF's links
  const RobotModel probe = RobotModel::from_urdf(p.urdf, joints);

  p.m = sim::load_model(p.mjcf);
  p.d.reset(mj_makeData(p.m.get()));
  const mjModel* m = p.m.get();

  // the free joint of the body that is the URDF's root link (frame 0)
  const std::string& root = probe.frames().front().name;
  std::map<std::string, double> held;
  std::set<std::string> active(joints.begin(), joints.end());
  for (int j = 0; j < m->njnt; ++j) {
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    const char* body = mj_id2name(m, mjOBJ_BODY, m->jnt_bodyid[j]);
    if (!name || !body || !probe.has_frame(body)) continue;  // not the robot's
    if (m->jnt_type[j] == mjJNT_FREE) {
      if (root == body) p.base_qpos = m->jnt_qposadr[j];
      continue;
    }
    if (active.count(name) || (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)) continue;
    const bool limited = m->jnt_limited[j];
    const double lo = limited ? m->jnt_range[2 * j] : -kUnlimitedRange;
    const double hi = limited ? m->jnt_range[2 * j + 1] : kUnlimitedRange;
    const double value = held_value(std::string(name), lo, hi);
    held[name] = value;
    p.held_qpos.emplace_back(m->jnt_qposadr[j], value);
  }
  if (p.base_qpos < 0) throw InputError(p.mjcf, root, "the robot's root body has no free joint");
  p.core = std::make_unique<RobotModel>(RobotModel::from_urdf(p.urdf, joints, held));

  for (const std::string& name : joints) {
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j < 0) throw InputError(p.mjcf, name, "no joint of this name in the MuJoCo model");
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)
      throw InputError(p.mjcf, name, "the QP joint is not a hinge or slide in MuJoCo");
    p.qpos_adr.push_back(m->jnt_qposadr[j]);
    p.dof_adr.push_back(m->jnt_dofadr[j]);
  }
  const char* sites[2] = {"r_ee", "l_ee"};
  for (int k = 0; k < 2; ++k) {
    p.site[k] = mj_name2id(m, mjOBJ_SITE, sites[k]);
    if (p.site[k] < 0) throw InputError(p.mjcf, sites[k], "no site of this name in the MuJoCo model");
    p.frame[k] = p.core->frame_id(sites[k]);
  }
  return p;
}

// MuJoCo's state for core's (q, v): free base at the identity at rest, held joints at their values.
void set_state(Pair& p, const VectorXd& q, const VectorXd& v) {
  const mjModel* m = p.m.get();
  mjData* d = p.d.get();
  mju_copy(d->qpos, m->qpos0, m->nq);
  mju_zero(d->qvel, m->nv);
  double* base = d->qpos + p.base_qpos;
  base[0] = base[1] = base[2] = 0.0;
  base[3] = 1.0;
  base[4] = base[5] = base[6] = 0.0;
  for (const auto& [adr, value] : p.held_qpos) d->qpos[adr] = value;
  for (int i = 0; i < q.size(); ++i) {
    d->qpos[p.qpos_adr[i]] = q[i];
    d->qvel[p.dof_adr[i]] = v[i];
  }
}

// MuJoCo's site Jacobian, the columns of core's joints, rows [v; ω]
Matrix6Xd mujoco_jacobian(const Pair& p, int k, RowMajor3Xd& jacp, RowMajor3Xd& jacr) {
  mj_jacSite(p.m.get(), p.d.get(), jacp.data(), jacr.data(), p.site[k]);
  Matrix6Xd J(6, p.dof_adr.size());
  for (std::size_t i = 0; i < p.dof_adr.size(); ++i) {
    J.col(i) << jacp.col(p.dof_adr[i]), jacr.col(p.dof_adr[i]);
  }
  return J;
}

double percentile(std::vector<double> x, double fraction) {
  if (x.empty()) return 0.0;
  const std::size_t k = std::min(x.size() - 1, static_cast<std::size_t>(fraction * (x.size() - 1) + 0.5));
  std::nth_element(x.begin(), x.begin() + k, x.end());
  return x[k];
}

}  // namespace

bool ModelCheckReport::all_ok() const {
  return std::all_of(rows.begin(), rows.end(), [](const ModelCheckRow& r) { return r.ok(); });
}

std::string ModelCheckReport::table() const {
  std::string out = "core (" + urdf + ") against MuJoCo (" + mjcf + "), " + std::to_string(samples) + " states\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-26s %-4s %12s %12s %8s  %s\n", "quantity", "", "largest", "tolerance",
                "sample", "");
  out += line;
  for (const ModelCheckRow& r : rows) {
    std::snprintf(line, sizeof line, "  %-26s %-4s %12.3e %12.3e %8d  %s\n", r.quantity.c_str(), r.measure.c_str(),
                  r.worst, r.tolerance, r.worst_sample, r.ok() ? "ok" : "FAIL");
    out += line;
  }
  return out;
}

ModelCheckReport check_model_against_mujoco(const ModelCheckOptions& options) {
  if (options.samples < 1) throw InputError("", "--samples", "must be at least 1");
  std::mt19937_64 rng(options.seed);
  auto uniform = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Pair p = load_pair(options.urdf, options.mjcf,
                     [&](const std::string&, double lo, double hi) { return uniform(lo, hi); });
  const RobotModel& model = *p.core;
  const mjModel* m = p.m.get();
  mjData* d = p.d.get();
  const int n = model.nv();

  ModelCheckReport report;
  report.urdf = p.urdf;
  report.mjcf = p.mjcf;
  report.samples = options.samples;
  std::vector<ModelCheckRow> rows = {
      {"r_ee position", "abs", 0, kTolPosition},     {"l_ee position", "abs", 0, kTolPosition},
      {"r_ee rotation", "abs", 0, kTolRotation},     {"l_ee rotation", "abs", 0, kTolRotation},
      {"r_ee Jacobian", "abs", 0, kTolJacobian},     {"l_ee Jacobian", "abs", 0, kTolJacobian},
      {"r_ee Jdot qdot", "rel", 0, kTolBias},        {"l_ee Jdot qdot", "rel", 0, kTolBias},
      {"M (mj_fullM)", "rel", 0, kTolDynamics},      {"h (qfrc_bias)", "rel", 0, kTolDynamics},
      {"armature of QP dofs", "abs", 0, 0.0},        {"gravity", "abs", 0, 0.0},
  };
  auto record = [&](int row, double value, int sample) {
    ModelCheckRow& r = rows[row];
    if (std::isnan(value)) value = INFINITY;  // NaN counts as the worst
    if (r.worst_sample < 0 || value > r.worst) {
      r.worst = value;
      r.worst_sample = sample;
    }
  };
  // MuJoCo's M contains the armature: it must be zero for core's M to be comparable
  double armature = 0.0;
  for (int i : p.dof_adr) armature = std::max(armature, std::abs(m->dof_armature[i]));
  record(10, armature, 0);
  record(11, (Eigen::Map<const Vector3d>(m->opt.gravity) - model.gravity).cwiseAbs().maxCoeff(), 0);

  RobotData data(model);
  RowMajor3Xd jacp(3, m->nv), jacr(3, m->nv);
  RowMajorXd M_full(m->nv, m->nv);
  VectorXd bias(m->nv);
  MatrixXd M_mj(n, n);
  VectorXd h_mj(n), q(n), v(n);
  Matrix6Xd J(6, n);
  for (int s = 0; s < options.samples; ++s) {
    for (int i = 0; i < n; ++i) {
      const double lo = std::isfinite(model.q_low()[i]) ? model.q_low()[i] : -kUnlimitedRange;
      const double hi = std::isfinite(model.q_high()[i]) ? model.q_high()[i] : kUnlimitedRange;
      const double vmax = std::isfinite(model.qd_max()[i]) ? model.qd_max()[i] : kUnlimitedSpeed;
      q[i] = uniform(lo, hi);
      v[i] = uniform(-vmax, vmax);
    }
    // core
    forward_kinematics(model, data, q, v);
    crba(model, data, q);
    nonlinear_effects(model, data, q, v);
    // MuJoCo
    set_state(p, q, v);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, bias.data());
    mj_fullM(m, M_full.data(), d->qM);
    for (int i = 0; i < n; ++i) {
      h_mj[i] = bias[p.dof_adr[i]];
      for (int j = 0; j < n; ++j) M_mj(i, j) = M_full(p.dof_adr[i], p.dof_adr[j]);
    }
    record(8, (data.M - M_mj).cwiseAbs().maxCoeff() / M_mj.norm(), s);
    record(9, (data.h - h_mj).cwiseAbs().maxCoeff() / h_mj.norm(), s);

    Matrix6Xd J_mj[2];
    for (int k = 0; k < 2; ++k) {
      const Isometry3d& X_WF = frame_pose(model, data, p.frame[k]);
      const Eigen::Map<const Vector3d> p_mj(d->site_xpos + 3 * p.site[k]);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_mj(d->site_xmat + 9 * p.site[k]);
      record(0 + k, (X_WF.translation() - p_mj).cwiseAbs().maxCoeff(), s);
      record(2 + k, (X_WF.linear() - R_mj).cwiseAbs().maxCoeff(), s);
      frame_jacobian(model, data, p.frame[k], J);
      J_mj[k] = mujoco_jacobian(p, k, jacp, jacr);
      record(4 + k, (J - J_mj[k]).cwiseAbs().maxCoeff(), s);
    }
    // J̇q̇ ≈ (J(q + ε q̇) − J(q − ε q̇)) q̇ / 2ε, from MuJoCo's Jacobians
    Matrix6Xd J_plus[2], J_minus[2];
    for (int sign : {+1, -1}) {
      set_state(p, q + sign * kFdStep * v, v);
      mj_kinematics(m, d);
      mj_comPos(m, d);
      for (int k = 0; k < 2; ++k) (sign > 0 ? J_plus : J_minus)[k] = mujoco_jacobian(p, k, jacp, jacr);
    }
    for (int k = 0; k < 2; ++k) {
      const Vector6d fd = (J_plus[k] - J_minus[k]) * v / (2 * kFdStep);
      const Vector6d bias_core = frame_acceleration_bias(model, data, p.frame[k]);
      record(6 + k, (bias_core - fd).cwiseAbs().maxCoeff() / std::max(fd.norm(), 1e-6), s);
    }
  }
  report.rows = std::move(rows);
  return report;
}

// ---- timing ----

struct RbdCalls::Impl {
  Pair p;
  RobotData data;
  VectorXd q_a, q_b, v;
  const VectorXd* q_now = nullptr;
  Matrix6Xd J_r, J_l;
  Vector6d sink = Vector6d::Zero();
  RowMajor3Xd jacp_r, jacr_r, jacp_l, jacr_l;
  RowMajorXd M_full;
  VectorXd bias;
  explicit Impl(Pair pair) : p(std::move(pair)), data(*p.core) {}
};

RbdCalls::RbdCalls(const std::string& urdf, const std::string& mjcf, const std::string& home_pose) {
  const std::map<std::string, double> home = read_home_pose(data_path(home_pose).string());
  auto home_value = [&](const std::string& name, double lo, double hi) {
    const auto it = home.find(name);
    return it != home.end() ? it->second : std::clamp(0.0, lo, hi);
  };
  impl_ = std::make_unique<Impl>(load_pair(urdf, mjcf, home_value));
  Impl& s = *impl_;
  const RobotModel& model = *s.p.core;
  const int n = model.nv(), nv_mj = s.p.m->nv;
  // the state: home pose, seeded velocities within ±q̇_max / 2. Each call gets a new q (two states
  // 1e-9 rad apart, alternately), as in a control cycle: core's position pass is then done once
  // per call (in forward_kinematics) and reused by crba and nonlinear_effects at the same q.
  std::mt19937_64 rng(7);
  s.q_a.resize(n);
  s.v.resize(n);
  for (int i = 0; i < n; ++i) {
    s.q_a[i] = home_value(model.joint_names()[i], model.q_low()[i], model.q_high()[i]);
    const double vmax = std::isfinite(model.qd_max()[i]) ? model.qd_max()[i] : kUnlimitedSpeed;
    s.v[i] = std::uniform_real_distribution<double>(-0.5 * vmax, 0.5 * vmax)(rng);
  }
  s.q_b = s.q_a + VectorXd::Constant(n, 1e-9);
  s.q_now = &s.q_a;
  set_state(s.p, s.q_a, s.v);
  s.J_r.setZero(6, n);
  s.J_l.setZero(6, n);
  for (RowMajor3Xd* J : {&s.jacp_r, &s.jacr_r, &s.jacp_l, &s.jacr_l}) J->setZero(3, nv_mj);
  s.M_full.setZero(nv_mj, nv_mj);
  s.bias.setZero(nv_mj);
}

RbdCalls::~RbdCalls() = default;

const VectorXd& RbdCalls::next_q() {
  Impl& s = *impl_;
  s.q_now = s.q_now == &s.q_a ? &s.q_b : &s.q_a;
  return *s.q_now;
}

void RbdCalls::core() {
  const VectorXd& q = next_q();
  Impl& s = *impl_;
  forward_kinematics(*s.p.core, s.data, q, s.v);
  crba(*s.p.core, s.data, q);
  nonlinear_effects(*s.p.core, s.data, q, s.v);
  core_frames();
}

void RbdCalls::core_forward_kinematics() { forward_kinematics(*impl_->p.core, impl_->data, next_q(), impl_->v); }
void RbdCalls::core_crba() { crba(*impl_->p.core, impl_->data, *impl_->q_now); }
void RbdCalls::core_nonlinear_effects() {
  nonlinear_effects(*impl_->p.core, impl_->data, *impl_->q_now, impl_->v);
}

void RbdCalls::core_frames() {
  Impl& s = *impl_;
  const RobotModel& model = *s.p.core;
  for (int k = 0; k < 2; ++k) {
    s.sink.head<3>() += frame_pose(model, s.data, s.p.frame[k]).translation();
    frame_jacobian(model, s.data, s.p.frame[k], k == 0 ? s.J_r : s.J_l);
    s.sink += frame_acceleration_bias(model, s.data, s.p.frame[k]);
  }
}

void RbdCalls::mujoco() {
  const VectorXd& q = next_q();
  Impl& s = *impl_;
  const mjModel* m = s.p.m.get();
  mjData* d = s.p.d.get();
  for (int i = 0; i < q.size(); ++i) d->qpos[s.p.qpos_adr[i]] = q[i];
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_fullM(m, s.M_full.data(), d->qM);
  mj_comVel(m, d);  // cvel and cdof_dot, which mj_rne reads
  mj_rne(m, d, 0, s.bias.data());
  mj_jacSite(m, d, s.jacp_r.data(), s.jacr_r.data(), s.p.site[0]);
  mj_jacSite(m, d, s.jacp_l.data(), s.jacr_l.data(), s.p.site[1]);
}

bool RbdCalls::results_finite() const {
  const Impl& s = *impl_;
  return s.sink.allFinite() && s.J_r.allFinite() && s.J_l.allFinite() && s.data.M.allFinite() &&
         s.data.h.allFinite() && s.bias.allFinite() && s.M_full.allFinite() && s.jacp_r.allFinite() &&
         s.jacp_l.allFinite();
}

RbdBenchResult bench_rbd(const std::string& urdf, const std::string& mjcf, const std::string& home_pose,
                         int blocks, int block_size) {
  if (blocks < 1 || block_size < 1) throw InputError("", "--blocks", "blocks and block size must be positive");
  RbdCalls calls(urdf, mjcf, home_pose);
  using Clock = std::chrono::steady_clock;
  auto micros = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  };
  // warm up, then alternate blocks so that machine noise reaches both
  for (int i = 0; i < 200; ++i) {
    calls.core();
    calls.mujoco();
  }
  const std::size_t total = static_cast<std::size_t>(blocks) * block_size;
  std::vector<double> t_core, t_mujoco;
  t_core.reserve(total);
  t_mujoco.reserve(total);
  for (int b = 0; b < blocks; ++b) {
    for (int i = 0; i < block_size; ++i) {
      const auto t0 = Clock::now();
      calls.core();
      t_core.push_back(micros(t0, Clock::now()));
    }
    for (int i = 0; i < block_size; ++i) {
      const auto t0 = Clock::now();
      calls.mujoco();
      t_mujoco.push_back(micros(t0, Clock::now()));
    }
  }
  // core's parts
  std::vector<double> t_fk, t_crba, t_nle, t_frames;
  for (std::size_t i = 0; i < total / 4 + 1; ++i) {
    const auto t0 = Clock::now();
    calls.core_forward_kinematics();
    const auto t1 = Clock::now();
    calls.core_crba();
    const auto t2 = Clock::now();
    calls.core_nonlinear_effects();
    const auto t3 = Clock::now();
    calls.core_frames();
    const auto t4 = Clock::now();
    t_fk.push_back(micros(t0, t1));
    t_crba.push_back(micros(t1, t2));
    t_nle.push_back(micros(t2, t3));
    t_frames.push_back(micros(t3, t4));
  }
  if (!calls.results_finite()) throw RuntimeFailure("bench rbd: non-finite results");

  RbdBenchResult r;
  r.calls = static_cast<int>(total);
  r.core_median_us = percentile(t_core, 0.5);
  r.core_p99_us = percentile(t_core, 0.99);
  r.mujoco_median_us = percentile(t_mujoco, 0.5);
  r.mujoco_p99_us = percentile(t_mujoco, 0.99);
  r.ratio_median = r.core_median_us / r.mujoco_median_us;
  r.fk_median_us = percentile(t_fk, 0.5);
  r.crba_median_us = percentile(t_crba, 0.5);
  r.nle_median_us = percentile(t_nle, 0.5);
  r.frames_median_us = percentile(t_frames, 0.5);
  return r;
}

}  // namespace duet::app
