#include "faults.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "duet/actuator.hpp"

namespace duet::app {

double of_class(const std::string& joint, double torso, double arm, double wrist) {
  if (joint.rfind("torso_", 0) == 0) return torso;
  if (joint.find("_wrist_") != std::string::npos) return wrist;
  return arm;
}

namespace {

double class_sigma(const NoiseByClass& n, const std::string& joint) { return of_class(joint, n.torso, n.arm, n.wrist); }

// the mass scale of a body: that of the nearest QP joint on its path to the root, 1 without one
double mass_scale(const ModelError& e, const mjModel& m, const std::vector<std::string>& qp, int body) {
  for (int b = body; b > 0; b = m.body_parentid[b]) {
    for (int j = m.body_jntadr[b]; j >= 0 && j < m.body_jntadr[b] + m.body_jntnum[b]; ++j) {
      const char* name = mj_id2name(&m, mjOBJ_JOINT, j);
      if (!name || std::find(qp.begin(), qp.end(), name) == qp.end()) continue;
      return of_class(name, e.mass_torso, e.mass_arm, e.mass_wrist);
    }
  }
  return 1.0;
}

}  // namespace

void apply_model_error(const ModelError& e, const sim::JointSet& qp_joints, sim::Plant& plant) {
  if (!e.any()) return;
  mjModel& m = plant.mutable_model();
  for (int b = 1; b < m.nbody; ++b) {
    const double s = mass_scale(e, m, qp_joints.names, b);
    m.body_mass[b] *= s;
    for (int k = 0; k < 3; ++k) m.body_inertia[3 * b + k] *= s;
  }
  // a point mass at the hand body's centre of mass: its mass grows, its inertia about that centre not
  m.body_mass[m.site_bodyid[plant.site_id(sim::Hand::right)]] += e.payload_right;
  m.body_mass[m.site_bodyid[plant.site_id(sim::Hand::left)]] += e.payload_left;
  for (const int dof : qp_joints.dof_adr) {
    m.dof_frictionloss[dof] *= e.friction_scale;
    m.dof_damping[dof] *= e.damping_scale;
  }
  // mj_setConst recomputes the derived constants (subtree masses, inverse weights) at qpos0 in the
  // data it is given: the state is kept and restored around it
  mjData& d = plant.mutable_data();
  const std::vector<mjtNum> qpos(d.qpos, d.qpos + m.nq), qvel(d.qvel, d.qvel + m.nv);
  mj_setConst(&m, &d);
  std::copy(qpos.begin(), qpos.end(), d.qpos);
  std::copy(qvel.begin(), qvel.end(), d.qvel);
  plant.forward();
}

bool in_window(double start, int cycles, std::int64_t k, double dt) {
  const auto first = static_cast<std::int64_t>(std::llround(start / dt));
  return k >= first && k < first + cycles;
}

// ---- sensors -------------------------------------------------------------------------------------

SensorChannel::SensorChannel(const FaultSpec& spec, const std::vector<std::string>& joints, std::uint64_t seed,
                             double dt)
    : spec_(spec), dt_(dt), rng_(seed) {
  const auto n = static_cast<Eigen::Index>(joints.size());
  sigma_q_.resize(n);
  sigma_qd_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    sigma_q_[i] = class_sigma(spec.noise_position, joints[static_cast<std::size_t>(i)]);
    sigma_qd_[i] = class_sigma(spec.noise_velocity, joints[static_cast<std::size_t>(i)]);
  }
  ring_q_.assign(static_cast<std::size_t>(spec.latency) + 1, VectorXd::Zero(n));
  ring_qd_.assign(static_cast<std::size_t>(spec.latency) + 1, VectorXd::Zero(n));
  last_q_.setZero(n);
  last_qd_.setZero(n);
}

unsigned SensorChannel::read(std::int64_t k, const VectorXd& q_true, const VectorXd& qd_true, VectorXd& q,
                             VectorXd& qd) {
  unsigned flags = 0;
  // what the encoders measure now: the true state plus noise
  const std::size_t slots = ring_q_.size();
  VectorXd& nq = ring_q_[static_cast<std::size_t>(k) % slots];
  VectorXd& nqd = ring_qd_[static_cast<std::size_t>(k) % slots];
  nq = q_true;
  nqd = qd_true;
  for (Eigen::Index i = 0; i < nq.size(); ++i) {
    if (sigma_q_[i] > 0.0) nq[i] += sigma_q_[i] * normal_(rng_);
    if (sigma_qd_[i] > 0.0) nqd[i] += sigma_qd_[i] * normal_(rng_);
  }
  // what reaches the controller: the measurement of `latency` cycles ago (the oldest before that
  // many cycles have passed), unless the packet is lost
  const std::int64_t from = std::max<std::int64_t>(0, k - spec_.latency);
  const bool dropped = spec_.drop_rate > 0.0 && uniform_(rng_) < spec_.drop_rate && have_last_;
  if (dropped) {
    flags |= kFaultDropped;
  } else {
    last_q_ = ring_q_[static_cast<std::size_t>(from) % slots];
    last_qd_ = ring_qd_[static_cast<std::size_t>(from) % slots];
    have_last_ = true;
  }
  q = last_q_;
  qd = last_qd_;
  for (const NonFiniteBurst& b : spec_.nonfinite) {
    if (in_window(b.start, b.cycles, k, dt_)) {
      q.setConstant(b.value);
      qd.setConstant(b.value);
    }
  }
  if (!q.allFinite() || !qd.allFinite()) flags |= kFaultNonFinite;
  return flags;
}

// ---- actuators -----------------------------------------------------------------------------------

ActuatorFaults::ActuatorFaults(const FaultSpec& spec, const std::vector<std::string>& joints,
                               const VectorXd& tau_max, const VectorXd& qd_max, double tn_knee)
    : tau_max_(tau_max), qd_max_(qd_max), c_(VectorXd::Constant(tau_max.size(), tn_knee)) {
  for (const WeakActuator& w : spec.weak) {
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (w.joints.empty() || std::find(w.joints.begin(), w.joints.end(), joints[i]) != w.joints.end()) {
        tau_max_[static_cast<Eigen::Index>(i)] *= w.scale;
        active_ = true;
      }
    }
  }
  low_.setZero(tau_max.size());
  high_.setZero(tau_max.size());
}

bool ActuatorFaults::apply(const VectorXd& qd_true, VectorXd& tau) {
  if (!active_) return false;
  torque_limits(tau_max_, qd_max_, c_, qd_true, low_, high_);
  bool cut = false;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    const double t = std::clamp(tau[i], low_[i], high_[i]);
    cut = cut || t != tau[i];
    tau[i] = t;
  }
  return cut;
}

// ---- pushes --------------------------------------------------------------------------------------

PushFaults::PushFaults(const FaultSpec& spec, const sim::Plant& plant) : spec_(spec) {
  const mjModel& m = plant.model();
  body_[0] = m.site_bodyid[plant.site_id(sim::Hand::right)];
  body_[1] = m.site_bodyid[plant.site_id(sim::Hand::left)];
}

bool PushFaults::apply(sim::Plant& plant, double t) {
  if (spec_.pushes.empty()) return false;
  mjData& d = plant.mutable_data();
  bool acting = false;
  for (int h = 0; h < 2; ++h) {
    Vector3d f = Vector3d::Zero(), torque = Vector3d::Zero();
    for (const Push& u : spec_.pushes) {
      if (static_cast<int>(u.hand) != h || t < u.start || t >= u.start + u.duration) continue;
      // the force acts at the hand frame's origin: at the body's centre of mass, plus its moment
      const int site = plant.site_id(u.hand);
      const Vector3d r = Eigen::Map<const Vector3d>(d.site_xpos + 3 * site) -
                         Eigen::Map<const Vector3d>(d.xipos + 3 * body_[h]);
      f += u.force;
      torque += r.cross(u.force);
      acting = true;
    }
    double* x = d.xfrc_applied + 6 * body_[h];
    for (int i = 0; i < 3; ++i) {
      x[i] = f[i];
      x[3 + i] = torque[i];
    }
  }
  return acting;
}

}  // namespace duet::app
