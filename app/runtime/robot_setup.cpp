#include "robot_setup.hpp"

#include "duet/error.hpp"
#include "paths.hpp"

namespace duet::app {

RobotSetup RobotSetup::load(const std::string& urdf, const std::string& mjcf, const std::string& home_file) {
  const std::string urdf_path = data_path(urdf).string();
  const std::string mjcf_path = data_path(mjcf).string();
  const std::string home_path = data_path(home_file).string();
  std::map<std::string, double> home = read_home_pose(home_path);
  const std::vector<std::string>& qp = qp_joint_names();
  for (const std::string& j : qp)
    if (!home.count(j)) throw InputError(home_path, j, "the home pose does not give this joint of the controller");

  std::map<std::string, double> held = home;
  for (const std::string& j : qp) held.erase(j);
  RobotSetup r(RobotModel::from_urdf(urdf_path, qp, held), sim::Plant::load(mjcf_path));
  r.home = home;
  r.qp_joints = qp;
  r.qp_set = r.plant.joints(qp);
  std::vector<std::string> others;
  for (const std::string& name : r.plant.actuated().names)
    if (std::find(qp.begin(), qp.end(), name) == qp.end()) others.push_back(name);
  r.other_set = r.plant.joints(others);

  r.q_home_qp.resize(static_cast<Eigen::Index>(qp.size()));
  for (std::size_t i = 0; i < qp.size(); ++i) r.q_home_qp[static_cast<Eigen::Index>(i)] = home.at(qp[i]);
  r.q_home_other.resize(r.other_set.size());
  for (int i = 0; i < r.other_set.size(); ++i) {
    const auto it = home.find(others[static_cast<std::size_t>(i)]);
    r.q_home_other[i] = it == home.end() ? 0.0 : it->second;
  }

  // the plant at home, at rest
  r.plant.reset_home();
  r.plant.set_joint_state(r.qp_set, r.q_home_qp, VectorXd::Zero(r.qp_set.size()));
  r.plant.set_joint_state(r.other_set, r.q_home_other, VectorXd::Zero(r.other_set.size()));

  // The held joints' servo: critically damped at ω on the full mass matrix (hold_other_joints).
  // [NUMERIC] ω = 30 rad/s, chosen by measurement (docs/robot.md "The joints outside the QP"). A
  // diagonal PD at 10 rad/s, τ = M_ii (ω² e − 2ω ė) + bias, left the fingers to be flung by the
  // wrist (E1 at 0.1 Hz / 25° with the stabilizer at ω = 30: the hands 2.7 mm past the band on y);
  // ω of the servo from 10 to 60 gives the same figures. The wheels hold the base with a velocity
  // loop (through the floor a wheel moves ~0.5 kg·m², not its own 0.01): 10 N·m·s/rad, and a weak
  // position term against creep.
  const mjModel& m = r.plant.model();
  const double omega = 30.0;
  r.kp_other.resize(r.other_set.size());
  r.kd_other.resize(r.other_set.size());
  r.coupled_dof_.assign(static_cast<std::size_t>(r.other_set.size()), -1);
  r.wheel_.assign(static_cast<std::size_t>(r.other_set.size()), false);
  for (int i = 0; i < r.other_set.size(); ++i) {
    const std::string& name = others[static_cast<std::size_t>(i)];
    if (name.rfind("wheel", 0) == 0) {
      r.wheel_[static_cast<std::size_t>(i)] = true;
      r.kp_other[i] = 5.0;
      r.kd_other[i] = 10.0;
      continue;
    }
    r.kp_other[i] = omega * omega;
    r.kd_other[i] = 2.0 * omega;
    // a joint coupled to this one by an equality (the gripper's mimic finger): its load is ours
    const int mimic = mj_name2id(&m, mjOBJ_JOINT, (name + "_mimic").c_str());
    if (mimic >= 0) r.coupled_dof_[static_cast<std::size_t>(i)] = m.jnt_dofadr[mimic];
  }
  r.a_full_.setZero(m.nv);
  r.Ma_full_.setZero(m.nv);
  r.q_other_.resize(r.other_set.size());
  r.qd_other_.resize(r.other_set.size());
  r.tau_other_.resize(r.other_set.size());
  return r;
}

void RobotSetup::hold_other_joints(const Eigen::Ref<const VectorXd>& qdd_qp) {
  plant.read_q(other_set, q_other_);
  plant.read_qd(other_set, qd_other_);
  const mjModel& m = plant.model();
  const mjData& d = plant.data();
  a_full_.setZero();  // the base: 0, as the stabilizer's model has it
  for (int k = 0; k < qp_set.size(); ++k) a_full_[qp_set.dof_adr[static_cast<std::size_t>(k)]] = qdd_qp[k];
  for (int i = 0; i < other_set.size(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (wheel_[ui]) continue;
    const double a = kp_other[i] * (q_home_other[i] - q_other_[i]) - kd_other[i] * qd_other_[i];
    a_full_[other_set.dof_adr[ui]] = a;
    if (coupled_dof_[ui] >= 0) a_full_[coupled_dof_[ui]] = a;  // the mimic finger moves with its driver
  }
  mj_mulM(&m, &d, Ma_full_.data(), a_full_.data());
  for (int i = 0; i < other_set.size(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int dof = other_set.dof_adr[ui];
    const int coupled = coupled_dof_[ui];
    const double bias = d.qfrc_bias[dof] + (coupled >= 0 ? d.qfrc_bias[coupled] : 0.0);
    tau_other_[i] = wheel_[ui] ? kp_other[i] * (q_home_other[i] - q_other_[i]) - kd_other[i] * qd_other_[i] + bias
                               : Ma_full_[dof] + (coupled >= 0 ? Ma_full_[coupled] : 0.0) + bias;
  }
  plant.set_torques(other_set, tau_other_);
}

}  // namespace duet::app
