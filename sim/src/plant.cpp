#include "duet/sim/plant.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "duet/error.hpp"
#include "duet/sim/mujoco_errors.hpp"

namespace duet::sim {
namespace {

using RowMajor3d = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Isometry3d pose_from(const mjtNum* pos, const mjtNum* xmat) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::Map<const RowMajor3d>(xmat);
  X.translation() = Eigen::Map<const Vector3d>(pos);
  return X;
}

const char* warning_text(int w) {
  switch (w) {
    case mjWARN_CONTACTFULL: return "mjWARN_CONTACTFULL (contact buffer full: contacts dropped; raise nconmax)";
    case mjWARN_CNSTRFULL: return "mjWARN_CNSTRFULL (constraint buffer full: constraints dropped; raise njmax)";
    case mjWARN_BADQPOS: return "mjWARN_BADQPOS (bad qpos: state reset)";
    case mjWARN_BADQVEL: return "mjWARN_BADQVEL (bad qvel: state reset)";
    case mjWARN_BADQACC: return "mjWARN_BADQACC (bad qacc: state reset)";
    case mjWARN_BADCTRL: return "mjWARN_BADCTRL (bad ctrl: controls zeroed)";
    default: return "unknown warning";
  }
}

// MuJoCo's load errors run over several lines and give the line in one of a few forms
// ("Element 'option', line 2", "Line number=3", "line = 9, column = -1"). One line: the place as
// path:line[:column], then the message with its line breaks as "; ".
[[noreturn]] void throw_load_error(const std::string& path, const std::string& text) {
  std::string where = path;
  for (const char* tag : {"line = ", "Line number=", ", line "}) {
    const std::size_t p = text.find(tag);
    if (p == std::string::npos) continue;
    const int line = std::atoi(text.c_str() + p + std::strlen(tag));
    if (line > 0) {
      where += ":" + std::to_string(line);
      const std::size_t c = text.find("column = ", p);
      if (c != std::string::npos && std::atoi(text.c_str() + c + 9) > 0)
        where += ":" + std::to_string(std::atoi(text.c_str() + c + 9));
    }
    break;
  }
  std::string what;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    while (!line.empty() && (line.back() == ' ' || line.back() == ':' || line.back() == '\r')) line.pop_back();
    if (!line.empty()) what += (what.empty() ? "" : "; ") + line;
    start = end + 1;
  }
  throw InputError(where, "", "MuJoCo cannot load the model: " + (what.empty() ? std::string("no reason given") : what));
}

}  // namespace

std::string describe(const StepStatus& status) {
  if (status.ok()) return "ok";
  std::string s = status.code == StepCode::diverged ? "diverged" : "constraint overflow";
  char when[64];
  std::snprintf(when, sizeof when, " at t = %.4f s: MuJoCo ", status.time);
  return s + when + warning_text(status.warning);
}

ModelPtr load_model(const std::string& path) {
  install_mujoco_handlers();
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path, "", std::filesystem::exists(path) ? "not a file (expected an MJCF model file)" : "no such model file");
  char error[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  } catch (const RuntimeFailure& e) {  // mju_error during compilation
    throw_load_error(path, e.what());
  }
  // MuJoCo's parse errors carry a line number but not the file: prefix it
  if (!m) throw_load_error(path, error);
  take_mujoco_warnings();  // compiler warnings belong to loading, not to the first step
  return ModelPtr(m);
}

Plant::Plant(ModelPtr model, DataPtr data) : model_(std::move(model)), data_(std::move(data)) {}

Plant Plant::load(const std::string& path) {
  ModelPtr model = load_model(path);
  mjData* d = mj_makeData(model.get());
  if (!d) throw InputError(path, "", "MuJoCo could not allocate mjData");
  Plant plant(std::move(model), DataPtr(d));
  plant.path_ = path;
  const mjModel* m = plant.model_.get();
  plant.npair_ = m->npair;
  plant.self_geom_.assign(static_cast<size_t>(m->ngeom), 0);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* gname = mj_id2name(m, mjOBJ_GEOM, g);
    plant.self_geom_[static_cast<size_t>(g)] = gname && std::string(gname).find("_self") != std::string::npos;
  }

  // actuated joints: one motor per 1-DoF joint, gear 1, torque limit = ctrlrange, user = [q̇_max, c]
  plant.joint_actuator_.assign(static_cast<size_t>(m->njnt), -1);
  for (int a = 0; a < m->nu; ++a) {
    const char* aname = mj_id2name(m, mjOBJ_ACTUATOR, a);
    const std::string key = aname ? aname : ("actuator " + std::to_string(a));
    const int j = m->actuator_trnid[2 * a];
    if (m->actuator_trntype[a] != mjTRN_JOINT || j < 0)
      throw InputError(path, key, "every actuator must drive a joint");
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)
      throw InputError(path, key, "actuated joints must be hinge or slide joints");
    if (m->actuator_gear[6 * a] != 1.0) throw InputError(path, key, "motor gear must be 1");
    if (!m->actuator_ctrllimited[a] || m->actuator_ctrlrange[2 * a + 1] <= 0)
      throw InputError(path, key, "motor needs ctrlrange = ±effort (ctrllimited)");
    if (m->nuser_actuator < 1 || m->actuator_user[a * m->nuser_actuator] <= 0)
      throw InputError(path, key, "motor needs user data [qd_max c] (size nuser_actuator=\"2\")");
    TorqueSpeedCurve curve;
    curve.tau_max = m->actuator_ctrlrange[2 * a + 1];
    curve.qd_max = m->actuator_user[a * m->nuser_actuator];
    if (m->nuser_actuator >= 2) curve.c = m->actuator_user[a * m->nuser_actuator + 1];
    if (!(curve.c >= 0.0 && curve.c < 1.0)) throw InputError(path, key, "T-N knee c must lie in [0, 1)");
    plant.curves_.push_back(curve);
    plant.joint_actuator_[static_cast<size_t>(j)] = a;
    plant.actuated_.names.emplace_back(mj_id2name(m, mjOBJ_JOINT, j));
    plant.actuated_.qpos_adr.push_back(m->jnt_qposadr[j]);
    plant.actuated_.dof_adr.push_back(m->jnt_dofadr[j]);
    plant.actuated_.actuator.push_back(a);
  }
  plant.tau_cmd_ = VectorXd::Zero(m->nu);
  plant.tau_applied_ = VectorXd::Zero(m->nu);

  // the free base and the hand frames
  plant.base_body_ = mj_name2id(m, mjOBJ_BODY, "base_link");
  if (plant.base_body_ < 0) throw InputError(path, "base_link", "the model has no body base_link");
  const int free = m->body_jntadr[plant.base_body_];
  if (free < 0 || m->jnt_type[free] != mjJNT_FREE)
    throw InputError(path, "base_link", "base_link must carry a free joint");
  plant.base_qpos_ = m->jnt_qposadr[free];
  plant.base_dof_ = m->jnt_dofadr[free];
  plant.site_r_ee_ = mj_name2id(m, mjOBJ_SITE, "r_ee");
  plant.site_l_ee_ = mj_name2id(m, mjOBJ_SITE, "l_ee");
  if (plant.site_r_ee_ < 0 || plant.site_l_ee_ < 0) throw InputError(path, "r_ee/l_ee", "hand sites missing");
  plant.home_key_ = mj_name2id(m, mjOBJ_KEY, "home");
  plant.reset_home();
  return plant;
}

JointSet Plant::joints(const std::vector<std::string>& names) const {
  JointSet set;
  for (const std::string& n : names) {
    const int j = mj_name2id(model_.get(), mjOBJ_JOINT, n.c_str());
    if (j < 0) throw InputError(path_, n, "no such joint in the MuJoCo model");
    if (model_->jnt_type[j] != mjJNT_HINGE && model_->jnt_type[j] != mjJNT_SLIDE)
      throw InputError(path_, n, "not a 1-DoF joint");
    set.names.push_back(n);
    set.qpos_adr.push_back(model_->jnt_qposadr[j]);
    set.dof_adr.push_back(model_->jnt_dofadr[j]);
    set.actuator.push_back(joint_actuator_[static_cast<size_t>(j)]);
  }
  return set;
}

void Plant::set_torques(const JointSet& set, const Eigen::Ref<const VectorXd>& tau) {
  if (tau.size() != set.size()) throw std::invalid_argument("Plant::set_torques: tau and joint set sizes differ");
  for (int k = 0; k < set.size(); ++k) {
    const int a = set.actuator[static_cast<size_t>(k)];
    if (a >= 0) tau_cmd_[a] = tau[k];
  }
}

void Plant::set_torques(const Eigen::Ref<const VectorXd>& tau) {
  if (tau.size() != tau_cmd_.size()) throw std::invalid_argument("Plant::set_torques: expected one torque per actuator");
  tau_cmd_ = tau;
}

// τ_applied = clamp(τ_cmd, τ_low(q̇), τ_high(q̇)) at the current q̇ (SPEC §1). A NaN command stays NaN
// and MuJoCo reports it (mjWARN_BADCTRL), which step() turns into a divergence.
void Plant::apply_curve() {
  for (int a = 0; a < model_->nu; ++a) {
    const double qd = data_->qvel[actuated_.dof_adr[static_cast<size_t>(a)]];
    const double tau = std::isnan(tau_cmd_[a]) ? tau_cmd_[a] : curves_[static_cast<size_t>(a)].saturate(tau_cmd_[a], qd);
    data_->ctrl[a] = tau;
    tau_applied_[a] = tau;
  }
}

void Plant::set_timestep(double h) {
  if (!(h > 0.0 && h <= 0.1)) throw InputError(path_, "timestep", "the physics step must lie in (0, 0.1] s");
  model_->opt.timestep = h;
}

StepStatus Plant::step(int n_substeps) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  StepStatus status;
  for (int i = 0; i < n_substeps; ++i) {
    status.substep = i;
    status.time = d->time;
    if (diverged_warning_ >= 0) {  // refuse to go on from MuJoCo's silent reset
      status.code = StepCode::diverged;
      status.warning = diverged_warning_;
      return status;
    }
    apply_curve();
    // Euler: step2 (actuation, acceleration, integration) then step1 (positions and velocities of the
    // new state), so that xpos, site poses and contacts always describe the current qpos. mj_forward at
    // load and after every state edit provides the first step1.
    if (m->opt.integrator == mjINT_EULER) {
      mj_step2(m, d);
      mj_step1(m, d);
    } else {
      mj_step(m, d);
    }
    // bad numbers: MuJoCo reset the state (qpos, qvel, qacc) or zeroed the controls
    for (int w : {mjWARN_BADQACC, mjWARN_BADQVEL, mjWARN_BADQPOS, mjWARN_BADCTRL}) {
      if (d->warning[w].number > 0) {
        diverged_warning_ = w;
        status.code = StepCode::diverged;
        status.warning = w;
        return status;
      }
    }
    // full buffers: MuJoCo dropped contacts or constraints this step
    for (int w : {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL}) {
      if (d->warning[w].number > 0) {
        d->warning[w].number = 0;
        status.code = StepCode::overflow;
        status.warning = w;
        status.substep = i + 1;
        return status;
      }
    }
  }
  status.substep = n_substeps;
  status.time = d->time;
  return status;
}

void Plant::read_q(const JointSet& set, Eigen::Ref<VectorXd> q) const {
  for (int k = 0; k < set.size(); ++k) q[k] = data_->qpos[set.qpos_adr[static_cast<size_t>(k)]];
}

void Plant::read_qd(const JointSet& set, Eigen::Ref<VectorXd> qd) const {
  for (int k = 0; k < set.size(); ++k) qd[k] = data_->qvel[set.dof_adr[static_cast<size_t>(k)]];
}

Isometry3d Plant::base_pose() const {
  const int b = base_body_;
  return pose_from(data_->xpos + 3 * b, data_->xmat + 9 * b);
}

Vector6d Plant::base_velocity() const {
  // free joint: qvel = [v (world frame); ω (body frame)]
  Vector6d v;
  const mjtNum* qv = data_->qvel + base_dof_;
  v.head<3>() = Eigen::Map<const Vector3d>(qv);
  v.tail<3>() = base_pose().linear() * Eigen::Map<const Vector3d>(qv + 3);
  return v;
}

Isometry3d Plant::hand_pose_world(Hand hand) const {
  const int s = site_id(hand);
  return pose_from(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
}

Isometry3d Plant::hand_pose_base(Hand hand) const { return base_pose().inverse() * hand_pose_world(hand); }

void Plant::set_joint_state(const JointSet& set, const Eigen::Ref<const VectorXd>& q,
                            const Eigen::Ref<const VectorXd>& qd) {
  for (int k = 0; k < set.size(); ++k) {
    data_->qpos[set.qpos_adr[static_cast<size_t>(k)]] = q[k];
    data_->qvel[set.dof_adr[static_cast<size_t>(k)]] = qd[k];
  }
  forward();
}

void Plant::set_base_pose(const Isometry3d& X_WB) {
  mjtNum* qp = data_->qpos + base_qpos_;
  const Quaterniond quat(X_WB.linear());
  Eigen::Map<Vector3d> p_WB(qp);
  p_WB = X_WB.translation();
  qp[3] = quat.w();
  qp[4] = quat.x();
  qp[5] = quat.y();
  qp[6] = quat.z();
  for (int i = 0; i < 6; ++i) data_->qvel[base_dof_ + i] = 0.0;
  forward();
}

void Plant::reset_home() {
  if (home_key_ >= 0) {
    mj_resetDataKeyframe(model_.get(), data_.get(), home_key_);
  } else {
    mj_resetData(model_.get(), data_.get());
  }
  tau_cmd_.setZero();
  tau_applied_.setZero();
  forward();
}

void Plant::forward() {
  clear_warnings();
  diverged_warning_ = -1;
  mj_forward(model_.get(), data_.get());
}

void Plant::clear_warnings() {
  for (int w = 0; w < mjNWARNING; ++w) data_->warning[w].number = 0;
  take_mujoco_warnings();
}

void Plant::set_self_contacts(bool on) {
  if (!on) {
    for (int i = 0; i < npair_; ++i)
      if (!self_geom_[static_cast<size_t>(model_->pair_geom1[i])] || !self_geom_[static_cast<size_t>(model_->pair_geom2[i])])
        throw InputError(path_, "plant.self_contacts", "the model has explicit contact pairs that are not self-contacts");
  }
  // mj_collision checks the first npair explicit pairs: all of them, or none
  model_->npair = on ? npair_ : 0;
}

int Plant::self_contacts() const {
  int n = 0;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    n += self_geom_[static_cast<size_t>(c.geom1)] && self_geom_[static_cast<size_t>(c.geom2)];
  }
  return n;
}

}  // namespace duet::sim
