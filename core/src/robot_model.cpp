// RobotModel::from_urdf: read the URDF with urdfdom and reduce its tree to the active joints
// (docs/robot-model.md, "The reduced tree").

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "duet/error.hpp"
#include "duet/robot_model.hpp"

namespace duet {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// urdfdom reports through console_bridge and then returns null; collect its messages so that the
// InputError can say what it found wrong (which link, joint or attribute).
class CollectMessages : public console_bridge::OutputHandler {
 public:
  CollectMessages() { console_bridge::useOutputHandler(this); }
  ~CollectMessages() override { console_bridge::restorePreviousOutputHandler(); }
  CollectMessages(const CollectMessages&) = delete;
  CollectMessages& operator=(const CollectMessages&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors = true;
  }
  std::vector<std::string> messages;
  bool errors = false;  // urdfdom reported an error, even if it returned a model
};

// A rigid transform as rotation + translation (X_AB: B in A).
struct Transform {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Transform operator*(const Transform& b) const { return {R * b.R, p + R * b.p}; }
};

Transform to_transform(const urdf::Pose& pose) {
  const Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {quat.normalized().toRotationMatrix(), Vector3d(pose.position.x, pose.position.y, pose.position.z)};
}

Vector3d to_vector(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

bool is_movable(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS || type == urdf::Joint::PRISMATIC;
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

// The motion of a 1-DoF joint at value q, in its own frame.
Transform joint_motion(int type, const Vector3d& axis, double q) {
  Transform X;
  if (type == urdf::Joint::PRISMATIC) {
    X.p = axis * q;
  } else if (type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS) {
    X.R = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
  return X;
}

// Adds a link's inertia (mass m, centre c and rotational inertia I_C, both in B) to the body's:
// first moments add, rotational inertias are moved to the new centre by the parallel-axis theorem.
void add_inertia(RobotModel::Body& body, double m, const Vector3d& c, const Matrix3d& I_C) {
  if (m <= 0.0) return;
  const double m_new = body.mass + m;
  const Vector3d c_new = (body.mass * body.c_B + m * c) / m_new;
  auto shifted = [](double mass, const Vector3d& d) -> Matrix3d {  // m (|d|² 1 − d dᵀ)
    return mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  };
  body.I_C_B = body.I_C_B + shifted(body.mass, body.c_B - c_new) + I_C + shifted(m, c - c_new);
  body.mass = m_new;
  body.c_B = c_new;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The file read and parsed, with the values urdfdom reads but does not check refused.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& urdf_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(urdf_path, ec))
    throw InputError(urdf_path, "", std::filesystem::exists(urdf_path, ec) ? "not a file (expected a URDF file)"
                                                                          : "URDF file not found");
  const std::string text = read_text(urdf_path);

  urdf::ModelInterfaceSharedPtr urdf;
  std::vector<std::string> messages;
  bool errors = false;
  {
    CollectMessages collect;
    urdf = urdf::parseURDF(text);
    messages = collect.messages;
    errors = collect.errors;
  }
  // urdfdom returns a model with a value it could not read set to 0 (an inertia of "nan"): refuse it
  if (!urdf || errors) {
    std::string what = "malformed URDF";
    for (const std::string& m : messages) what += "; " + m;
    throw InputError(urdf_path, "", what + " (urdfdom)");
  }
  for (const auto& [name, link] : urdf->links_) {
    if (!link || !link->inertial) continue;
    const urdf::Inertial& in = *link->inertial;
    if (!std::isfinite(in.mass) || in.mass < 0.0)
      throw InputError(urdf_path, name, "link mass " + std::to_string(in.mass) + " (expected a finite number >= 0, kg)");
    for (double x : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
      if (!std::isfinite(x)) throw InputError(urdf_path, name, "link inertia is not finite");
    if (in.ixx < 0.0 || in.iyy < 0.0 || in.izz < 0.0)
      throw InputError(urdf_path, name, "link inertia: ixx, iyy, izz must be >= 0");
  }
  return urdf;
}

// The joint lists checked against the file; the index of each active joint.
std::map<std::string, int> index_active_joints(const urdf::ModelInterface& urdf, const std::string& urdf_path,
                                               const std::vector<std::string>& active_joints,
                                               const std::map<std::string, double>& held) {
  std::map<std::string, int> active_index;
  for (int i = 0; i < static_cast<int>(active_joints.size()); ++i) {
    const std::string& name = active_joints[i];
    const urdf::JointConstSharedPtr joint = urdf.getJoint(name);
    if (!joint) throw InputError(urdf_path, name, "no joint of this name in the URDF (active joint)");
    if (!is_movable(joint->type))
      throw InputError(urdf_path, name,
                       std::string("an active joint must be revolute, continuous or prismatic, this one is ") +
                           type_name(joint->type));
    if (!active_index.emplace(name, i).second) throw InputError(urdf_path, name, "active joint listed twice");
    if (to_vector(joint->axis).norm() < 1e-9) throw InputError(urdf_path, name, "the joint's axis is zero");
    if (joint->limits && joint->type != urdf::Joint::CONTINUOUS && !(joint->limits->lower <= joint->limits->upper))
      throw InputError(urdf_path, name, "limit lower " + std::to_string(joint->limits->lower) + " > upper " +
                                            std::to_string(joint->limits->upper));
  }
  for (const auto& [name, value] : held) {
    const urdf::JointConstSharedPtr joint = urdf.getJoint(name);
    if (!joint) throw InputError(urdf_path, name, "no joint of this name in the URDF (held joint)");
    if (active_index.count(name)) continue;  // a whole-robot pose may name the active joints too
    if (!is_movable(joint->type))
      throw InputError(urdf_path, name, std::string("only 1-DoF joints can be held, this one is ") + type_name(joint->type));
    if (!std::isfinite(value)) throw InputError(urdf_path, name, "held value is not finite");
  }
  return active_index;
}

// The body an active joint opens: its frame is the joint frame, placed at X_PJ in its parent.
RobotModel::Body active_body(const urdf::Joint& joint, int parent, int idx_v, const Transform& X_PJ,
                             const Vector3d& axis, const std::string& link) {
  RobotModel::Body body;
  body.parent = parent;
  body.idx_v = idx_v;
  body.prismatic = joint.type == urdf::Joint::PRISMATIC;
  body.R_PJ = X_PJ.R;
  body.p_PJ = X_PJ.p;
  body.axis_J = axis;
  body.axis_P = X_PJ.R * axis;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axis[k]) == 1.0) {
      body.axis_k = k;
      body.axis_sign = axis[k];
    }
  }
  body.R_PJ_identity = X_PJ.R == Matrix3d::Identity();
  body.c_B.setZero();
  body.I_C_B.setZero();
  body.joint = joint.name;
  body.link = link;
  return body;
}

// The link's <collision> primitives in its frame (meshes are not read).
void add_collision_shapes(const urdf::Link& link, int frame, std::vector<RobotModel::Shape>& shapes) {
  for (const urdf::CollisionSharedPtr& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    RobotModel::Shape s;
    s.frame = frame;
    const Transform X = to_transform(c->origin);
    s.R_FS = X.R;
    s.p_FS = X.p;
    s.size.setZero();
    switch (c->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        s.kind = RobotModel::Shape::Kind::Box;
        s.size = to_vector(b.dim);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
        s.kind = RobotModel::Shape::Kind::Cylinder;
        s.size << y.radius, y.length, 0.0;
        break;
      }
      case urdf::Geometry::SPHERE:
        s.kind = RobotModel::Shape::Kind::Sphere;
        s.size << static_cast<const urdf::Sphere&>(*c->geometry).radius, 0.0, 0.0;
        break;
      default: continue;
    }
    shapes.push_back(s);
  }
}

}  // namespace

RobotModel RobotModel::from_urdf(const std::string& urdf_path, const std::vector<std::string>& active_joints,
                                 const std::map<std::string, double>& held) {
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(urdf_path);
  const std::map<std::string, int> active_index = index_active_joints(*urdf, urdf_path, active_joints, held);

  RobotModel model;
  model.urdf_path_ = urdf_path;
  model.joint_names_ = active_joints;
  const int nv = static_cast<int>(active_joints.size());
  model.q_low_.setConstant(nv, -kInf);
  model.q_high_.setConstant(nv, kInf);
  model.tau_max_.setConstant(nv, kInf);
  model.qd_max_.setConstant(nv, kInf);
  model.damping_.setZero(nv);
  model.friction_.setZero(nv);

  model.root_.c_B.setZero();
  model.root_.I_C_B.setZero();
  model.root_.R_PJ.setIdentity();
  model.root_.p_PJ.setZero();
  model.root_.axis_J.setZero();
  model.root_.axis_P.setZero();

  // ---- depth-first walk: each link gets (body, X_BL); active joints open new bodies ----
  struct Visit {
    urdf::LinkConstSharedPtr link;
    int body;
    Transform X_BL;
    int parent_frame;
  };
  std::vector<Visit> stack{{urdf->getRoot(), -1, Transform{}, -1}};
  while (!stack.empty()) {
    const Visit visit = stack.back();
    stack.pop_back();
    const urdf::Link& link = *visit.link;

    const int frame = static_cast<int>(model.frames_.size());
    model.frame_ids_.emplace(link.name, frame);
    model.frames_.push_back({link.name, visit.body, visit.X_BL.R, visit.X_BL.p, visit.parent_frame});
    add_collision_shapes(link, frame, model.shapes_);

    if (link.inertial) {
      // inertia given in the <inertial> frame; into the body: I_B = R I Rᵀ about the centre
      const urdf::Inertial& in = *link.inertial;
      const Transform X_BI = visit.X_BL * to_transform(in.origin);
      Matrix3d I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      RobotModel::Body& body = visit.body >= 0 ? model.bodies_[visit.body] : model.root_;
      add_inertia(body, in.mass, X_BI.p, X_BI.R * I_I * X_BI.R.transpose());
    }

    // children pushed in reverse so that the walk visits them in the file's order
    for (auto it = link.child_joints.rbegin(); it != link.child_joints.rend(); ++it) {
      const urdf::Joint& joint = **it;
      const urdf::LinkConstSharedPtr child = urdf->getLink(joint.child_link_name);
      const Transform X_LJ = to_transform(joint.parent_to_joint_origin_transform);
      const Vector3d axis = to_vector(joint.axis).normalized();
      const auto active = active_index.find(joint.name);
      if (active == active_index.end()) {
        // fixed or held: the child link joins this body
        double q_held = 0.0;
        if (const auto h = held.find(joint.name); h != held.end()) q_held = h->second;
        stack.push_back({child, visit.body, visit.X_BL * X_LJ * joint_motion(joint.type, axis, q_held), frame});
        continue;
      }
      const int i = active->second;
      model.bodies_.push_back(active_body(joint, visit.body, i, visit.X_BL * X_LJ, axis, child->name));
      if (joint.limits) {
        if (joint.type != urdf::Joint::CONTINUOUS) {
          model.q_low_[i] = joint.limits->lower;
          model.q_high_[i] = joint.limits->upper;
        }
        if (joint.limits->effort > 0.0) model.tau_max_[i] = joint.limits->effort;
        if (joint.limits->velocity > 0.0) model.qd_max_[i] = joint.limits->velocity;
      }
      if (joint.dynamics) {
        model.damping_[i] = joint.dynamics->damping;
        model.friction_[i] = joint.dynamics->friction;
      }
      stack.push_back({child, static_cast<int>(model.bodies_.size()) - 1, Transform{}, frame});
    }
  }
  return model;
}

int RobotModel::nv() const { return static_cast<int>(joint_names_.size()); }
const std::vector<std::string>& RobotModel::joint_names() const { return joint_names_; }
const VectorXd& RobotModel::q_low() const { return q_low_; }
const VectorXd& RobotModel::q_high() const { return q_high_; }
const VectorXd& RobotModel::tau_max() const { return tau_max_; }
const VectorXd& RobotModel::qd_max() const { return qd_max_; }
const VectorXd& RobotModel::damping() const { return damping_; }
const VectorXd& RobotModel::friction() const { return friction_; }

bool RobotModel::has_frame(const std::string& name) const { return frame_ids_.count(name) > 0; }

int RobotModel::frame_id(const std::string& name) const {
  const auto it = frame_ids_.find(name);
  if (it == frame_ids_.end()) throw InputError(urdf_path_, name, "no link (frame) of this name in the URDF");
  return it->second;
}

RobotData::RobotData(const RobotModel& model)
    : M(MatrixXd::Zero(model.nv(), model.nv())),
      h(VectorXd::Zero(model.nv())),
      tau(VectorXd::Zero(model.nv())) {
  const std::size_t nb = model.bodies().size();
  R_WB.assign(nb, Matrix3d::Identity());
  p_WB.assign(nb, Vector3d::Zero());
  S.assign(nb, Vector6d::Zero());
  V.assign(nb, Vector6d::Zero());
  A.assign(nb, Vector6d::Zero());
  V_rnea.assign(nb, Vector6d::Zero());
  A_rnea.assign(nb, Vector6d::Zero());
  f.assign(nb, Vector6d::Zero());
  Y.assign(nb, Inertia{});
  q_placed.setZero(model.nv());
  Ycrb.assign(nb, Inertia{});
  X_WF.assign(model.frames().size(), Isometry3d::Identity());
}

}  // namespace duet
