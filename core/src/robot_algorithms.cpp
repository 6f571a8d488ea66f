// Rigid-body algorithms over the reduced tree (Featherstone, Rigid Body Dynamics Algorithms, 2008).
//
// Everything is world-aligned about W's origin: a spatial motion is [v_O; ω] with v_O the velocity
// of the body point at W's origin, a spatial force is [F; n_O]. Quantities of different bodies are
// then in one frame, so the recursions add them without transforms (the choice of Pinocchio's
// world-frame CRBA, and of MuJoCo's com-based vectors). The joint motion subspace of body i is
// S_i = [p_i × a_i; a_i] (revolute, a_i its unit axis in W, p_i its origin) or [a_i; 0] (prismatic).

#include <cassert>
#include <cmath>

#include "duet/robot_model.hpp"

namespace duet {
namespace {

using Inertia = RobotData::Inertia;

// m1 ×m m2 = [ω1 × v2 + v1 × ω2; ω1 × ω2]  (motion cross product, Featherstone 2008, ch. 2)
inline Vector6d cross_motion(const Vector6d& m1, const Vector6d& m2) {
  Vector6d r;
  r.head<3>() = m1.tail<3>().cross(m2.head<3>()) + m1.head<3>().cross(m2.tail<3>());
  r.tail<3>() = m1.tail<3>().cross(m2.tail<3>());
  return r;
}

// m ×f f = [ω × F; ω × n + v × F]  (force cross product, ch. 2)
inline Vector6d cross_force(const Vector6d& m, const Vector6d& f) {
  Vector6d r;
  r.head<3>() = m.tail<3>().cross(f.head<3>());
  r.tail<3>() = m.tail<3>().cross(f.tail<3>()) + m.head<3>().cross(f.head<3>());
  return r;
}

// Y [v; ω] = [m v − h × ω; I_O ω + h × v]  (spatial inertia about the origin, ch. 2)
inline Vector6d apply(const Inertia& Y, const Vector6d& m) {
  Vector6d r;
  r.head<3>() = Y.m * m.head<3>() - Y.h.cross(m.tail<3>());
  r.tail<3>().noalias() = Y.I_O * m.tail<3>();
  r.tail<3>() += Y.h.cross(m.head<3>());
  return r;
}

// R(a, q) = cos q 1 + sin q [a]× + (1 − cos q) a aᵀ  (Rodrigues)
inline Matrix3d axis_rotation(const Vector3d& a, double q) {
  const double c = std::cos(q), s = std::sin(q), t = 1.0 - c;
  Matrix3d R;
  R(0, 0) = c + t * a.x() * a.x();
  R(1, 1) = c + t * a.y() * a.y();
  R(2, 2) = c + t * a.z() * a.z();
  const double xy = t * a.x() * a.y(), xz = t * a.x() * a.z(), yz = t * a.y() * a.z();
  R(0, 1) = xy - s * a.z();
  R(1, 0) = xy + s * a.z();
  R(0, 2) = xz + s * a.y();
  R(2, 0) = xz - s * a.y();
  R(1, 2) = yz - s * a.x();
  R(2, 1) = yz + s * a.x();
  return R;
}

// Body poses X_WB, motion subspaces S and inertias in W for q (the position pass shared by every
// algorithm), skipped when q is the last one placed.
void update_placements(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q) {
  if (data.placed && (q.array() == data.q_placed.array()).all()) return;
  const auto& bodies = model.bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const RobotModel::Body& b = bodies[i];
    const double qi = q[b.idx_v];
    Matrix3d& R = data.R_WB[i];
    Vector3d& p = data.p_WB[i];
    // X_WJ = X_WP X_PJ (the joint frame at q = 0)
    if (b.parent < 0) {
      R = b.R_PJ;
      p = b.p_PJ;
    } else {
      const Matrix3d& R_WP = data.R_WB[b.parent];
      p = data.p_WB[b.parent];
      p.noalias() += R_WP * b.p_PJ;
      if (b.R_PJ_identity) {
        R = R_WP;
      } else {
        R.noalias() = R_WP * b.R_PJ;
      }
    }
    // then the joint's motion: X_WB = X_WJ · (R(a, q), a q)
    Vector3d a_W;
    if (b.prismatic) {
      a_W.noalias() = R * b.axis_J;
      p += a_W * qi;
      // (fixed-size halves, not the comma initializer: its run-time-size blocks have an AVX packet path
      // that GCC 12's -Warray-bounds reads as a 4-double load from a 3-vector)
      data.S[i].head<3>() = a_W;
      data.S[i].tail<3>().setZero();
      continue;
    }
    if (b.axis_k >= 0) {
      // a = ±e_k: rotate the two other columns, R e_i ← c R e_i + s R e_j, R e_j ← −s R e_i + c R e_j
      // with (i, j, k) cyclic and s = sin(±q)
      const int k = b.axis_k, ci = (k + 1) % 3, cj = (k + 2) % 3;
      const double c = std::cos(qi), s = b.axis_sign * std::sin(qi);
      const Vector3d e_i = R.col(ci), e_j = R.col(cj);
      R.col(ci) = c * e_i + s * e_j;
      R.col(cj) = c * e_j - s * e_i;
      a_W = b.axis_sign * R.col(k);
    } else {
      const Matrix3d R_WJ = R;
      R.noalias() = R_WJ * axis_rotation(b.axis_J, qi);
      a_W.noalias() = R_WJ * b.axis_J;
    }
    data.S[i].head<3>() = p.cross(a_W);
    data.S[i].tail<3>() = a_W;
  }
  data.q_placed = q;
  data.placed = true;
  data.inertias_placed = false;
}

// Body inertias in W about its origin: c = p + R c_B, I_O = R I_C Rᵀ + m (|c|² 1 − c cᵀ), for the
// bodies' last placement (only the dynamics need them).
void update_inertias(const RobotModel& model, RobotData& data) {
  if (data.inertias_placed) return;
  data.inertias_placed = true;
  const auto& bodies = model.bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const RobotModel::Body& b = bodies[i];
    const Matrix3d& R = data.R_WB[i];
    const Vector3d c = data.p_WB[i] + R * b.c_B;
    Inertia& Y = data.Y[i];
    Y.m = b.mass;
    Y.h = b.mass * c;
    Y.I_O.noalias() = R * b.I_C_B * R.transpose();
    Y.I_O += b.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }
}

// RNEA (Featherstone 2008, ch. 5) in W: V_i = V_λ + S_i q̇_i, A_i = A_λ + S_i q̈_i + V_i ×m S_i q̇_i with
// A_root = [−g; 0]; f_i = Y_i A_i + V_i ×f Y_i V_i; backwards τ_i = S_iᵀ f_i, f_λ += f_i.
// `a` null means q̈ = 0.
void rnea_pass(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
               const Eigen::Ref<const VectorXd>& v, const double* a, VectorXd& tau) {
  update_placements(model, data, q);
  update_inertias(model, data);
  const auto& bodies = model.bodies();
  Vector6d A_root;
  A_root << -model.gravity, Vector3d::Zero();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const RobotModel::Body& b = bodies[i];
    const double qd = v[b.idx_v];
    const Vector6d& S = data.S[i];
    Vector6d& V = data.V_rnea[i];
    Vector6d& A = data.A_rnea[i];
    if (b.parent < 0) {
      V = S * qd;
      A = A_root;
    } else {
      V = data.V_rnea[b.parent] + S * qd;
      A = data.A_rnea[b.parent];
    }
    A += cross_motion(V, S) * qd;
    if (a) A += S * a[b.idx_v];
    data.f[i] = apply(data.Y[i], A) + cross_force(V, apply(data.Y[i], V));
  }
  for (std::size_t k = bodies.size(); k-- > 0;) {
    const RobotModel::Body& b = bodies[k];
    tau[b.idx_v] = data.S[k].dot(data.f[k]);
    if (b.parent >= 0) data.f[b.parent] += data.f[k];
  }
}

// the frame's origin in W
inline Vector3d frame_origin(const RobotModel::Frame& F, const RobotData& data) {
  return data.p_WB[F.body] + data.R_WB[F.body] * F.p_BF;
}

}  // namespace

void forward_kinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
                        const Eigen::Ref<const VectorXd>& v) {
  assert(q.size() == model.nv() && v.size() == model.nv());
  update_placements(model, data, q);
  // velocities and the acceleration bias at q̈ = 0 (no gravity): A_i = A_λ + V_i ×m S_i q̇_i
  const auto& bodies = model.bodies();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const RobotModel::Body& b = bodies[i];
    const double qd = v[b.idx_v];
    if (b.parent < 0) {
      data.V[i] = data.S[i] * qd;
      data.A[i] = cross_motion(data.V[i], data.S[i]) * qd;
    } else {
      data.V[i] = data.V[b.parent] + data.S[i] * qd;
      data.A[i] = data.A[b.parent] + cross_motion(data.V[i], data.S[i]) * qd;
    }
  }
}

const Isometry3d& frame_pose(const RobotModel& model, const RobotData& data, int frame) {
  const RobotModel::Frame& F = model.frames()[frame];
  Isometry3d& X = data.X_WF[frame];
  if (F.body < 0) {
    X.linear() = F.R_BF;
    X.translation() = F.p_BF;
  } else {
    X.linear().noalias() = data.R_WB[F.body] * F.R_BF;
    X.translation() = frame_origin(F, data);
  }
  return X;
}

Vector6d frame_velocity(const RobotModel& model, const RobotData& data, int frame) {
  const RobotModel::Frame& F = model.frames()[frame];
  if (F.body < 0) return Vector6d::Zero();
  // shift from W's origin to the frame's: v_F = v_O + ω × p_F
  const Vector6d& V = data.V[F.body];
  Vector6d r;
  r.head<3>() = V.head<3>() + V.tail<3>().cross(frame_origin(F, data));
  r.tail<3>() = V.tail<3>();
  return r;
}

void frame_jacobian(const RobotModel& model, const RobotData& data, int frame, Eigen::Ref<Matrix6Xd> J) {
  assert(J.cols() == model.nv());
  J.setZero();
  const RobotModel::Frame& F = model.frames()[frame];
  if (F.body < 0) return;
  const Vector3d p = frame_origin(F, data);
  // columns of the supporting joints: S_j shifted to the frame's origin, [v_j + ω_j × p; ω_j]
  for (int j = F.body; j >= 0; j = model.bodies()[j].parent) {
    const Vector6d& S = data.S[j];
    auto col = J.col(model.bodies()[j].idx_v);
    col.head<3>() = S.head<3>() + S.tail<3>().cross(p);
    col.tail<3>() = S.tail<3>();
  }
}

Vector6d frame_acceleration_bias(const RobotModel& model, const RobotData& data, int frame) {
  const RobotModel::Frame& F = model.frames()[frame];
  if (F.body < 0) return Vector6d::Zero();
  // classical acceleration of the frame's origin from the spatial one (Featherstone 2008, ch. 2):
  // a = A_O + α × p + ω × v_p, with v_p = v_O + ω × p
  const Vector3d p = frame_origin(F, data);
  const Vector6d& V = data.V[F.body];
  const Vector6d& A = data.A[F.body];
  const Vector3d w = V.tail<3>();
  const Vector3d v_p = V.head<3>() + w.cross(p);
  Vector6d r;
  r.head<3>() = A.head<3>() + A.tail<3>().cross(p) + w.cross(v_p);
  r.tail<3>() = A.tail<3>();
  return r;
}

void crba(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q) {
  assert(q.size() == model.nv());
  update_placements(model, data, q);
  update_inertias(model, data);
  const auto& bodies = model.bodies();
  const int nb = static_cast<int>(bodies.size());
  // composite inertias: all in W, so a subtree's is the plain sum (CRBA, Featherstone 2008, ch. 6)
  for (int i = 0; i < nb; ++i) data.Ycrb[i] = data.Y[i];
  for (int i = nb - 1; i >= 0; --i) {
    const int parent = bodies[i].parent;
    if (parent < 0) continue;
    Inertia& Yp = data.Ycrb[parent];
    const Inertia& Yi = data.Ycrb[i];
    Yp.m += Yi.m;
    Yp.h += Yi.h;
    Yp.I_O += Yi.I_O;
  }
  // M_ij = S_jᵀ Yc_i S_i for j on the path from i to the root (both triangles); entries of joints
  // on different branches stay zero
  data.M.setZero();
  for (int i = 0; i < nb; ++i) {
    const Vector6d F = apply(data.Ycrb[i], data.S[i]);
    const int vi = bodies[i].idx_v;
    data.M(vi, vi) = data.S[i].dot(F);
    for (int j = bodies[i].parent; j >= 0; j = bodies[j].parent) {
      const int vj = bodies[j].idx_v;
      data.M(vj, vi) = data.M(vi, vj) = data.S[j].dot(F);
    }
  }
}

void nonlinear_effects(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
                       const Eigen::Ref<const VectorXd>& v) {
  assert(q.size() == model.nv() && v.size() == model.nv());
  rnea_pass(model, data, q, v, nullptr, data.h);
}

void rnea(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
          const Eigen::Ref<const VectorXd>& v, const Eigen::Ref<const VectorXd>& a) {
  assert(q.size() == model.nv() && v.size() == model.nv() && a.size() == model.nv());
  rnea_pass(model, data, q, v, a.data(), data.tau);
}

void base_wrench(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
                 const Eigen::Ref<const VectorXd>& v, Eigen::Ref<Matrix6Xd> A, Eigen::Ref<Vector6d> b) {
  crba(model, data, q);                  // the subtrees' composite inertias Ycrb
  nonlinear_effects(model, data, q, v);  // f: each subtree's force at q̈ = 0, gravity as a base acceleration
  base_wrench_from_dynamics(model, data, A, b);
}

void base_wrench_from_dynamics(const RobotModel& model, const RobotData& data, Eigen::Ref<Matrix6Xd> A,
                               Eigen::Ref<Vector6d> b) {
  assert(A.cols() == model.nv());
  const auto& bodies = model.bodies();
  const RobotModel::Body& root = model.root();
  const Vector3d weight = -root.mass * model.gravity;
  b.head<3>() = weight;
  b.tail<3>() = root.c_B.cross(weight);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].parent < 0) b += data.f[i];
    A.col(bodies[i].idx_v) = apply(data.Ycrb[i], data.S[i]);  // ∂f/∂q̈_j = Ycrb_j S_j
  }
}

}  // namespace duet
