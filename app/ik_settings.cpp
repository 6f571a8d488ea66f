#include "ik_settings.hpp"

#include "duet/so3.hpp"

namespace duet::app {

ik::IKSettings ik_settings(const Scenario& s) {
  ik::IKSettings st;
  st.dt = s.dt;
  st.mode = s.mode == "task" ? ik::Mode::Task : ik::Mode::Constrained;
  st.bimanual = s.bimanual;
  st.K = s.K;
  st.D = s.D;
  st.W1_primary = s.W1;
  st.W1_secondary = s.W1;
  st.W2 = s.W2;
  st.W3 = s.W3;
  st.omega_n = s.omega_n;
  st.xi = s.xi;
  st.delta_d << s.tolerance_position, s.tolerance_orientation;
  st.spring_f = s.spring_force;
  st.spring_k = s.spring_stiffness;
  st.spring_ramp = s.spring_ramp;
  if (s.relative_target) {
    Isometry3d T = Isometry3d::Identity();
    T.translation() = s.relative_target->head<3>();
    T.linear() = so3::exp(s.relative_target->tail<3>());
    st.relative_target = T;
  }
  st.exact_orientation_map = s.exact_orientation_map;
  st.drift = s.drift == "numerical" ? ik::DriftMethod::Numerical : ik::DriftMethod::Analytic;
  st.lookahead = s.lookahead;
  st.torque_speed = s.torque_speed;
  st.torque_include_h = s.torque_include_bias;
  st.tn_headroom = s.torque_headroom;
  return st;
}

}  // namespace duet::app
