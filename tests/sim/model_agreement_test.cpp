// The URDF is the single source of kinematics, inertia and limits; the MJCF scene is generated from it.
// These tests prove that (1) the committed files are what the generator writes, (2) MuJoCo's compiled
// scene has the URDF's joints, axes, limits, efforts, speeds, masses and inertias (the URDF read by
// urdfdom, the parser core uses), (3) MuJoCo's own URDF compiler puts every body where the scene does,
// and (4) the home pose meets SPEC §1.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "duet/robot_model.hpp"
#include "duet/sim/plant.hpp"

namespace duet::sim {
namespace {

namespace fs = std::filesystem;

const std::string kModels = DUET_SOURCE_DIR "/models";
const std::string kUrdf = kModels + "/duet.urdf";
const std::string kScene = kModels + "/duet_scene.xml";

// SPEC §1 / the robot brief: the 34 actuated joints everyone codes against
const std::vector<std::string> kActuated = {
    "wheel_left", "wheel_right", "torso_yaw", "torso_pitch", "torso_roll", "head_tilt",
    "r_shoulder_yaw", "r_shoulder_pitch", "r_shoulder_roll", "r_upper_arm_yaw", "r_elbow_pitch",
    "r_forearm_yaw", "r_wrist_pitch", "r_wrist_roll",
    "l_shoulder_yaw", "l_shoulder_pitch", "l_shoulder_roll", "l_upper_arm_yaw", "l_elbow_pitch",
    "l_forearm_yaw", "l_wrist_pitch", "l_wrist_roll",
    "r_thumb_rot", "r_thumb_mcp", "r_thumb_ip", "r_index_mcp", "r_index_pip", "r_middle_mcp", "r_middle_pip",
    "r_ring_mcp", "r_ring_pip", "r_little_mcp", "r_little_pip",
    "l_gripper"};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

urdf::ModelInterfaceSharedPtr parse_urdf() {
  auto model = urdf::parseURDFFile(kUrdf);
  if (!model) throw std::runtime_error("urdfdom could not parse " + kUrdf);
  return model;
}

Matrix3d urdf_inertia(const urdf::Inertial& i) {
  Matrix3d I;
  I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  return I;
}

// MuJoCo stores principal inertias and their frame: I = R diag(d) Rᵀ
Matrix3d mujoco_inertia(const mjModel* m, int body) {
  const mjtNum* q = m->body_iquat + 4 * body;
  const Matrix3d R = Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  const Vector3d d(m->body_inertia[3 * body], m->body_inertia[3 * body + 1], m->body_inertia[3 * body + 2]);
  return R * d.asDiagonal() * R.transpose();
}

Vector3d vec(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

std::map<std::string, double> read_home_pose() {
  std::map<std::string, double> home;
  for (const auto& kv : YAML::LoadFile(kModels + "/home_pose.yaml"))
    home[kv.first.as<std::string>()] = kv.second.as<double>();
  return home;
}

TEST(ModelFiles, CommittedFilesAreWhatTheGeneratorWrites) {
  char dir_template[] = "/tmp/duet_gen_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const fs::path out(dir_template);
  const std::string cmd = "/usr/bin/python3 " + kModels + "/tools/gen_robot.py --out " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* f : {"duet.urdf", "duet_scene.xml", "home_pose.yaml", "self_collision.yaml"}) {
    EXPECT_EQ(read_text(out / f), read_text(fs::path(kModels) / f))
        << "models/" << f << " differs from the generator's output: run models/tools/gen_robot.py";
  }
  fs::remove_all(out);
}

TEST(ModelFiles, ActuatedJointsAreTheThirtyFourOfTheSpec) {
  const Plant plant = Plant::load(kScene);
  const std::set<std::string> got(plant.actuated().names.begin(), plant.actuated().names.end());
  const std::set<std::string> want(kActuated.begin(), kActuated.end());
  EXPECT_EQ(plant.actuated().size(), 34);
  EXPECT_EQ(got, want);
  // the URDF's movable joints are those 34 plus the gripper's mimic finger
  const auto urdf = parse_urdf();
  std::set<std::string> movable;
  for (const auto& [name, j] : urdf->joints_)
    if (j->type != urdf::Joint::FIXED && !j->mimic) movable.insert(name);
  EXPECT_EQ(movable, want);
  ASSERT_TRUE(urdf->getJoint("l_gripper_mimic"));
  ASSERT_TRUE(urdf->getJoint("l_gripper_mimic")->mimic);
  EXPECT_EQ(urdf->getJoint("l_gripper_mimic")->mimic->joint_name, "l_gripper");
  EXPECT_EQ(urdf->getRoot()->name, "base_link");
}

TEST(ModelFiles, MujocoJointsHaveTheUrdfAxesLimitsAndDynamics) {
  const auto urdf = parse_urdf();
  const ModelPtr model = load_model(kScene);
  const mjModel* m = model.get();
  int checked = 0;
  for (const auto& [name, j] : urdf->joints_) {
    if (j->type == urdf::Joint::FIXED) continue;
    SCOPED_TRACE(name);
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    ASSERT_GE(id, 0);
    // joint frame = child body frame, placed at the URDF origin
    const int body = m->jnt_bodyid[id];
    EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_BODY, body)), j->child_link_name);
    EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_BODY, m->body_parentid[body])), j->parent_link_name);
    const Vector3d p = vec(j->parent_to_joint_origin_transform.position);
    EXPECT_LT((Eigen::Map<const Vector3d>(m->body_pos + 3 * body) - p).norm(), 1e-12);
    double qx, qy, qz, qw;
    j->parent_to_joint_origin_transform.rotation.getQuaternion(qx, qy, qz, qw);
    const mjtNum* bq = m->body_quat + 4 * body;
    EXPECT_NEAR(std::abs(bq[0] * qw + bq[1] * qx + bq[2] * qy + bq[3] * qz), 1.0, 1e-12);
    // type, axis, limits, damping, friction
    const bool prismatic = j->type == urdf::Joint::PRISMATIC;
    EXPECT_EQ(m->jnt_type[id], prismatic ? mjJNT_SLIDE : mjJNT_HINGE);
    EXPECT_LT((Eigen::Map<const Vector3d>(m->jnt_axis + 3 * id) - vec(j->axis)).norm(), 1e-12);
    if (j->type == urdf::Joint::CONTINUOUS) {
      EXPECT_FALSE(m->jnt_limited[id]);
    } else {
      EXPECT_TRUE(m->jnt_limited[id]);
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * id], j->limits->lower);
      EXPECT_DOUBLE_EQ(m->jnt_range[2 * id + 1], j->limits->upper);
    }
    const int dof = m->jnt_dofadr[id];
    EXPECT_DOUBLE_EQ(m->dof_damping[dof], j->dynamics ? j->dynamics->damping : 0.0);
    EXPECT_DOUBLE_EQ(m->dof_frictionloss[dof], j->dynamics ? j->dynamics->friction : 0.0);
    // the motor: ctrlrange = ±effort, user data = [velocity, c]; none on a mimic joint
    const int act = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (j->mimic) {
      EXPECT_LT(act, 0);
      bool coupled = false;
      for (int e = 0; e < m->neq; ++e) {
        if (m->eq_type[e] == mjEQ_JOINT && m->eq_obj1id[e] == id &&
            m->eq_obj2id[e] == mj_name2id(m, mjOBJ_JOINT, j->mimic->joint_name.c_str())) {
          coupled = true;
          EXPECT_DOUBLE_EQ(m->eq_data[mjNEQDATA * e], j->mimic->offset);
          EXPECT_DOUBLE_EQ(m->eq_data[mjNEQDATA * e + 1], j->mimic->multiplier);
        }
      }
      EXPECT_TRUE(coupled) << "no <equality><joint> for the mimic joint";
      continue;
    }
    ASSERT_GE(act, 0);
    EXPECT_EQ(m->actuator_trnid[2 * act], id);
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * act], 1.0);
    EXPECT_TRUE(m->actuator_ctrllimited[act]);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * act], -j->limits->effort);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * act + 1], j->limits->effort);
    ASSERT_GE(m->nuser_actuator, 2);
    EXPECT_DOUBLE_EQ(m->actuator_user[m->nuser_actuator * act], j->limits->velocity);
    ++checked;
  }
  EXPECT_EQ(checked, 34);
}

// what the stabilizer feeds forward (RobotModel::damping(), friction()) is what MuJoCo applies
TEST(ModelFiles, CoreModelHasMujocosJointDampingAndFriction) {
  const ModelPtr model = load_model(kScene);
  const mjModel* m = model.get();
  const std::vector<std::string> joints(kActuated.begin() + 2, kActuated.begin() + 22);  // torso to left wrist
  const RobotModel core = RobotModel::from_urdf(kUrdf, joints);
  ASSERT_EQ(core.nv(), 20);
  for (int i = 0; i < core.nv(); ++i) {
    SCOPED_TRACE(core.joint_names()[i]);
    const int id = mj_name2id(m, mjOBJ_JOINT, core.joint_names()[i].c_str());
    ASSERT_GE(id, 0);
    EXPECT_DOUBLE_EQ(core.damping()[i], m->dof_damping[m->jnt_dofadr[id]]);
    EXPECT_DOUBLE_EQ(core.friction()[i], m->dof_frictionloss[m->jnt_dofadr[id]]);
  }
  EXPECT_GT(core.damping().minCoeff(), 0.0);
  EXPECT_GT(core.friction().maxCoeff(), 0.0);
}

TEST(ModelFiles, MujocoBodiesHaveTheUrdfMassesAndInertias) {
  const auto urdf = parse_urdf();
  const ModelPtr model = load_model(kScene);
  const mjModel* m = model.get();
  double urdf_total = 0.0;
  for (const auto& [name, link] : urdf->links_) {
    SCOPED_TRACE(name);
    const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (!link->inertial) {
      // bare frames on fixed joints become sites in the scene
      EXPECT_GE(mj_name2id(m, mjOBJ_SITE, name.c_str()), 0);
      continue;
    }
    ASSERT_GE(body, 0);
    urdf_total += link->inertial->mass;
    EXPECT_NEAR(m->body_mass[body], link->inertial->mass, 1e-12);
    const Vector3d com = vec(link->inertial->origin.position);
    EXPECT_LT((Eigen::Map<const Vector3d>(m->body_ipos + 3 * body) - com).norm(), 1e-9);
    const Matrix3d I = urdf_inertia(*link->inertial);
    EXPECT_LT((mujoco_inertia(m, body) - I).norm(), 1e-9 + 1e-6 * I.norm());
    // a physical inertia: positive definite and the triangle inequality on principal moments
    const Vector3d d = Eigen::SelfAdjointEigenSolver<Matrix3d>(I).eigenvalues();
    EXPECT_GT(d.minCoeff(), 0.0);
    EXPECT_GE(d[0] + d[1], d[2] * (1 - 1e-9));
  }
  double mj_total = 0.0;
  for (int b = 1; b < m->nbody; ++b) mj_total += m->body_mass[b];
  EXPECT_NEAR(mj_total, urdf_total, 1e-9);  // the scene's table and floor carry no mass

  // SPEC §1 masses: base ~60 kg (with wheels), chest ~15 kg, arms 8-10 kg each
  auto subtree_mass = [&](const char* root) { return m->body_subtreemass[mj_name2id(m, mjOBJ_BODY, root)]; };
  const double base = m->body_mass[mj_name2id(m, mjOBJ_BODY, "base_link")] + subtree_mass("wheel_left_link") +
                      subtree_mass("wheel_right_link");
  EXPECT_NEAR(base, 60.0, 3.0);
  EXPECT_NEAR(m->body_mass[mj_name2id(m, mjOBJ_BODY, "chest")], 15.0, 1.5);
  EXPECT_GE(subtree_mass("r_girdle"), 8.0);
  EXPECT_LE(subtree_mass("r_girdle"), 10.0);
  EXPECT_GE(subtree_mass("l_girdle"), 8.0);
  EXPECT_LE(subtree_mass("l_girdle"), 10.0);
}

// MuJoCo compiles the URDF itself (root fixed to the world): with the base at the origin, every body it
// keeps must sit exactly where the scene puts it, at random joint values and at home.
TEST(ModelFiles, MujocosUrdfCompilerPlacesEveryBodyWhereTheSceneDoes) {
  const ModelPtr from_urdf = load_model(kUrdf);
  const ModelPtr scene = load_model(kScene);
  DataPtr du(mj_makeData(from_urdf.get()));
  DataPtr ds(mj_makeData(scene.get()));
  std::srand(7);
  for (int trial = 0; trial < 5; ++trial) {
    mj_resetData(scene.get(), ds.get());  // base at the origin, identity orientation
    for (int j = 0; j < from_urdf->njnt; ++j) {
      const char* name = mj_id2name(from_urdf.get(), mjOBJ_JOINT, j);
      const int js = mj_name2id(scene.get(), mjOBJ_JOINT, name);
      ASSERT_GE(js, 0) << name;
      double lo = -1.0, hi = 1.0;
      if (scene->jnt_limited[js]) lo = scene->jnt_range[2 * js], hi = scene->jnt_range[2 * js + 1];
      const double q = lo + (hi - lo) * (std::rand() / double(RAND_MAX));
      du->qpos[from_urdf->jnt_qposadr[j]] = q;
      ds->qpos[scene->jnt_qposadr[js]] = q;
    }
    mj_kinematics(from_urdf.get(), du.get());
    mj_kinematics(scene.get(), ds.get());
    int compared = 0;
    for (int b = 1; b < from_urdf->nbody; ++b) {
      const char* name = mj_id2name(from_urdf.get(), mjOBJ_BODY, b);
      const int bs = mj_name2id(scene.get(), mjOBJ_BODY, name);
      if (bs < 0) continue;
      ++compared;
      EXPECT_LT((Eigen::Map<const Vector3d>(du->xpos + 3 * b) - Eigen::Map<const Vector3d>(ds->xpos + 3 * bs)).norm(),
                1e-9) << name;
      EXPECT_LT((Eigen::Map<const Eigen::Matrix<double, 9, 1>>(du->xmat + 9 * b) -
                 Eigen::Map<const Eigen::Matrix<double, 9, 1>>(ds->xmat + 9 * bs)).norm(), 1e-9) << name;
      EXPECT_NEAR(from_urdf->body_mass[b], scene->body_mass[bs], 1e-9) << name;
    }
    EXPECT_GE(compared, 35);
  }
}

TEST(ModelFiles, HandSitesSitAtTheUrdfEndEffectorFrames) {
  const auto urdf = parse_urdf();
  const ModelPtr model = load_model(kScene);
  for (const char* ee : {"r_ee", "l_ee", "head_rgb"}) {
    SCOPED_TRACE(ee);
    const auto joint = urdf->getLink(ee)->parent_joint;
    ASSERT_EQ(joint->type, urdf::Joint::FIXED);
    const int site = mj_name2id(model.get(), mjOBJ_SITE, ee);
    ASSERT_GE(site, 0);
    EXPECT_EQ(std::string(mj_id2name(model.get(), mjOBJ_BODY, model->site_bodyid[site])), joint->parent_link_name);
    EXPECT_LT((Eigen::Map<const Vector3d>(model->site_pos + 3 * site) -
               vec(joint->parent_to_joint_origin_transform.position)).norm(), 1e-12);
    double qx, qy, qz, qw;
    joint->parent_to_joint_origin_transform.rotation.getQuaternion(qx, qy, qz, qw);
    const mjtNum* sq = model->site_quat + 4 * site;
    EXPECT_NEAR(std::abs(sq[0] * qw + sq[1] * qx + sq[2] * qy + sq[3] * qz), 1.0, 1e-9);
  }
}

TEST(HomePose, FileAndKeyframeAgreeAndStayInsideTheLimits) {
  const auto home = read_home_pose();
  Plant plant = Plant::load(kScene);  // starts at the "home" keyframe
  const mjModel& m = plant.model();
  EXPECT_EQ(home.size(), 34u);
  for (const auto& [name, value] : home) {
    SCOPED_TRACE(name);
    const int j = mj_name2id(&m, mjOBJ_JOINT, name.c_str());
    ASSERT_GE(j, 0);
    EXPECT_DOUBLE_EQ(plant.data().qpos[m.jnt_qposadr[j]], value);
    if (!m.jnt_limited[j]) continue;
    const double lo = m.jnt_range[2 * j], hi = m.jnt_range[2 * j + 1];
    // well inside: at least 10 % of the range from either limit
    EXPECT_GE(value - lo, 0.1 * (hi - lo));
    EXPECT_GE(hi - value, 0.1 * (hi - lo));
  }
}

TEST(HomePose, HandsFaceEachOtherInFrontOfTheChest) {
  const Plant plant = Plant::load(kScene);
  const Isometry3d X_WR = plant.hand_pose_world(Hand::right);
  const Isometry3d X_WL = plant.hand_pose_world(Hand::left);
  for (const Isometry3d* X : {&X_WR, &X_WL}) {
    EXPECT_GT(X->translation().z(), 1.0);
    EXPECT_LT(X->translation().z(), 1.1);
    EXPECT_GT(X->translation().x(), 0.35);  // in front of the chest (its front face is at x = 0.12)
  }
  const Vector3d p_RL = X_WL.translation() - X_WR.translation();
  EXPECT_NEAR(p_RL.norm(), 0.30, 0.01);
  // z out of each palm points at the other hand
  EXPECT_GT(X_WR.linear().col(2).dot(p_RL.normalized()), 0.99);
  EXPECT_GT(X_WL.linear().col(2).dot(-p_RL.normalized()), 0.99);
  // elbows bent
  const mjModel& m = plant.model();
  for (const char* elbow : {"r_elbow_pitch", "l_elbow_pitch"})
    EXPECT_GT(plant.data().qpos[m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, elbow)]], 1.0);
}

TEST(HomePose, OnlyTheWheelsAndCastersTouchAnything) {
  const Plant plant = Plant::load(kScene);
  const mjModel& m = plant.model();
  const mjData& d = plant.data();
  const int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
  int wheels = 0, casters = 0;
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    const int other = c.geom1 == floor ? c.geom2 : c.geom1;
    ASSERT_TRUE(c.geom1 == floor || c.geom2 == floor) << "contact not with the floor";
    const std::string body = mj_id2name(&m, mjOBJ_BODY, m.geom_bodyid[other]);
    if (body.rfind("wheel_", 0) == 0) ++wheels;
    if (body == "base_link") ++casters;
  }
  // three-point stance: both wheels and the front caster; the rear caster is a guard above the floor
  EXPECT_GE(wheels, 2);
  EXPECT_EQ(casters, 1);
  EXPECT_EQ(wheels + casters, d.ncon);
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    const int other = c.geom1 == floor ? c.geom2 : c.geom1;
    if (m.geom_bodyid[other] != mj_name2id(&m, mjOBJ_BODY, "base_link")) continue;
    EXPECT_GT(d.geom_xpos[3 * other], 0.0) << "the touching caster must be the front one";
    EXPECT_EQ(c.dim, 1) << "casters are frictionless";
  }
  // the robot's COM is ahead of the wheel axle, inside the wheels-front-caster triangle
  const int base = mj_name2id(&m, mjOBJ_BODY, "base_link");
  EXPECT_GT(d.subtree_com[3 * base], 0.03);
  EXPECT_LT(d.subtree_com[3 * base], 0.15);
}

// Table I moves the primary hand ±0.35 m from home: straight ahead that leaves the arm's reach (the
// straight-line distance from the shoulder exceeds upper arm + forearm + wrist-to-palm), so the sine
// leaves the workspace as SPEC §1 wants; sideways out and up it stays inside.
TEST(HomePose, TableISineLeavesTheReachAheadButNotSideways) {
  const Plant plant = Plant::load(kScene);
  const mjModel& m = plant.model();
  const mjData& d = plant.data();
  const int shoulder = mj_name2id(&m, mjOBJ_BODY, "r_shoulder_link");
  const Vector3d p_shoulder = Eigen::Map<const Vector3d>(d.xpos + 3 * shoulder);
  const double reach = 0.30 + 0.28 + 0.12 + 0.02;  // link lengths + palm surface offset, generous
  const Vector3d p_home = plant.hand_pose_world(Hand::right).translation();
  EXPECT_GT((p_home + Vector3d(0.35, 0, 0) - p_shoulder).norm(), reach);
  EXPECT_LT((p_home + Vector3d(0, -0.35, 0) - p_shoulder).norm(), reach - 0.05);
  EXPECT_LT((p_home + Vector3d(0, 0, 0.35) - p_shoulder).norm(), reach - 0.05);
}

}  // namespace
}  // namespace duet::sim
