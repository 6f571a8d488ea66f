// E2 scene objects against MuJoCo's own numbers: the strip's tension is the force MuJoCo's tendon
// spring applies (qfrc_passive = −J_tenᵀ·T), one-sided and torn above its threshold; the boxes'
// pressing force is the contact normal force of MuJoCo's constraint solution (the sum of the
// pyramid-edge forces efc_force of every hand–box contact), averaged over the force window; the
// soft box's spring takes the scenario's stiffness; a box displaced across the pressing axis is a drop.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "duet/error.hpp"
#include "duet/sim/plant.hpp"
#include "duet/sim/scene_object.hpp"

namespace duet::sim {
namespace {

const std::string kModels = DUET_SOURCE_DIR "/models";

ObjectParams strip_params() {
  ObjectParams p;
  p.type = "strip";
  p.stiffness = 300.0;
  p.damping = 0.0;
  p.tear_force = 12.0;
  p.slack_force = 1.0;
  return p;
}

// moves the right shoulder yaw by `dq` (the hands' distance changes), zero velocities, mj_forward
void move_right_shoulder(Plant& plant, double dq) {
  const JointSet j = plant.joints({"r_shoulder_yaw"});
  VectorXd q(1), qd = VectorXd::Zero(1);
  plant.read_q(j, q);
  q[0] += dq;
  plant.set_joint_state(j, q, qd);
}

int strip_tendon(const Plant& plant) { return mj_name2id(&plant.model(), mjOBJ_TENDON, "strip"); }

TEST(Strip, TensionIsTheForceMuJoCosTendonSpringApplies) {
  Plant plant = Plant::load(kModels + "/e2_strip.xml");
  auto strip = make_scene_object(strip_params(), plant);
  strip->set_grasp(plant, true);
  const int id = strip_tendon(plant);
  const double L0 = plant.data().ten_length[id];
  // at zero velocity the strip enters the passive forces only through its spring: compare
  // qfrc_passive with and without it, at three stretches
  for (int step = 0; step < 3; ++step) {
    move_right_shoulder(plant, -0.01);  // r_shoulder_yaw < 0 opens the arms
    strip->update(plant, 0.0);
    const mjData& d = plant.data();
    const double stretch = d.ten_length[id] - L0;
    ASSERT_GT(stretch, 0.0) << "shoulder yaw must pull the hands apart";
    EXPECT_NEAR(strip->figures().force, 300.0 * stretch, 1e-9);
    // MuJoCo's passive force of the tendon spring: −J_tenᵀ T (ten_J: the tendon's Jacobian)
    VectorXd passive = Eigen::Map<const VectorXd>(d.qfrc_passive, plant.model().nv);
    mjModel& m = plant.mutable_model();
    const double k = m.tendon_stiffness[id];
    m.tendon_stiffness[id] = 0.0;
    plant.forward();
    const VectorXd without = Eigen::Map<const VectorXd>(plant.data().qfrc_passive, m.nv);
    m.tendon_stiffness[id] = k;
    plant.forward();
    const mjData& dd = plant.data();
    VectorXd moment = VectorXd::Zero(m.nv);  // the tendon's Jacobian row, dense or sparse storage
    if (mj_isSparse(&m))
      for (int k = 0; k < dd.ten_J_rownnz[id]; ++k)
        moment[dd.ten_J_colind[dd.ten_J_rowadr[id] + k]] = dd.ten_J[dd.ten_J_rowadr[id] + k];
    else
      moment = Eigen::Map<const VectorXd>(dd.ten_J + id * m.nv, m.nv);
    const VectorXd expected = -strip->figures().force * moment;
    EXPECT_LT((passive - without - expected).norm(), 1e-9 * (1.0 + expected.norm()));
    EXPECT_FALSE(strip->figures().torn);
  }
}

TEST(Strip, IsOneSidedAndSlackWhenShorterThanItsRestLength) {
  Plant plant = Plant::load(kModels + "/e2_strip.xml");
  auto strip = make_scene_object(strip_params(), plant);
  strip->set_grasp(plant, true);
  move_right_shoulder(plant, 0.02);  // hands closer
  strip->update(plant, 0.5);
  EXPECT_EQ(strip->figures().force, 0.0);
  EXPECT_TRUE(strip->figures().slack);
  // the rest length followed the length: MuJoCo applies no push in the next step
  plant.forward();
  const int id = strip_tendon(plant);
  EXPECT_NEAR(plant.data().ten_length[id], plant.model().tendon_lengthspring[id], 1e-12);
}

TEST(Strip, TearsAboveItsThresholdRecordsTimeAndTensionAndStaysTorn) {
  Plant plant = Plant::load(kModels + "/e2_strip.xml");
  auto strip = make_scene_object(strip_params(), plant);
  strip->set_grasp(plant, true);
  const int id = strip_tendon(plant);
  const double L0 = plant.data().ten_length[id];
  move_right_shoulder(plant, -0.15);  // far apart
  strip->update(plant, 1.25);
  const double stretch = plant.data().ten_length[id] - L0;
  ASSERT_GT(300.0 * stretch, 12.0);
  const ObjectFigures& f = strip->figures();
  EXPECT_TRUE(f.torn);
  EXPECT_EQ(f.tear_time, 1.25);
  EXPECT_NEAR(f.tear_tension, 300.0 * stretch, 1e-9);
  EXPECT_EQ(plant.model().tendon_stiffness[id], 0.0);
  EXPECT_EQ(plant.model().tendon_rgba[4 * id + 3], 0.0f);  // hidden in the video
  strip->set_grasp(plant, true);                            // a torn strip cannot be grasped again
  strip->update(plant, 1.5);
  EXPECT_TRUE(strip->figures().torn);
  EXPECT_EQ(strip->figures().force, 0.0);
  EXPECT_EQ(plant.model().tendon_stiffness[id], 0.0);
}

ObjectParams box_params() {
  ObjectParams p;
  p.type = "boxes";
  p.friction = 1.2;
  p.mass = 0.2;
  p.drop_distance = 0.03;
  return p;
}

// shifts box i's free joint along world axis `axis` (1 = y: the pressing axis, along which the
// hands' z axes point; 2 = z: across it, down), identity orientation, at rest
void place_box(Plant& plant, int i, double shift, int axis = 1) {
  const mjModel& m = plant.model();
  const int body = mj_name2id(&m, mjOBJ_BODY, ("e2_box" + std::to_string(i)).c_str());
  const int adr = m.jnt_qposadr[m.body_jntadr[body]];
  plant.mutable_data().qpos[adr + axis] += shift;
  plant.forward();
}

TEST(Boxes, PressingForceIsTheNormalForceOfMuJoCosContactSolution) {
  Plant plant = Plant::load(kModels + "/e2_boxes.xml");
  auto boxes = make_scene_object(box_params(), plant);
  // box 0 (next to the right palm, face at y = −0.150) pushed 2 mm into the palm; box 2 into the left fingers
  place_box(plant, 0, -0.0075);
  place_box(plant, 2, 0.0072);
  boxes->update(plant, 0.0);
  const mjModel& m = plant.model();
  const mjData& d = plant.data();
  // second implementation: sum of the pyramid-edge forces of each hand–box contact (pyramidal cone:
  // every edge has a unit normal component)
  const int r_hand = mj_name2id(&m, mjOBJ_BODY, "r_hand"), l_hand = mj_name2id(&m, mjOBJ_BODY, "l_hand");
  const auto under = [&](int b, int root) {
    for (; b > 0; b = m.body_parentid[b])
      if (b == root) return true;
    return false;
  };
  double right = 0.0, left = 0.0;
  int contacts = 0;
  for (int c = 0; c < d.ncon; ++c) {
    const mjContact& con = d.contact[c];
    const int b1 = m.geom_bodyid[con.geom1], b2 = m.geom_bodyid[con.geom2];
    const std::string n1 = mj_id2name(&m, mjOBJ_BODY, b1), n2 = mj_id2name(&m, mjOBJ_BODY, b2);
    const bool box1 = n1.rfind("e2_box", 0) == 0, box2 = n2.rfind("e2_box", 0) == 0;
    if (box1 == box2 || con.efc_address < 0) continue;
    const int hand = box1 ? b2 : b1;
    double normal = 0.0;
    const int rows = con.dim == 1 ? 1 : 2 * (con.dim - 1);
    for (int r = 0; r < rows; ++r) normal += d.efc_force[con.efc_address + r];
    if (under(hand, r_hand)) right += normal, ++contacts;
    if (under(hand, l_hand)) left += normal, ++contacts;
  }
  ASSERT_GT(contacts, 1);
  ASSERT_GT(right, 0.1);
  ASSERT_GT(left, 0.1);
  EXPECT_NEAR(boxes->figures().force_right, right, 1e-9 * right);
  EXPECT_NEAR(boxes->figures().force_left, left, 1e-9 * left);
  EXPECT_NEAR(boxes->figures().force, 0.5 * (right + left), 1e-9 * (right + left));
}

TEST(Boxes, FrictionAndMassOfTheScenarioAreSetOnTheModel) {
  Plant plant = Plant::load(kModels + "/e2_boxes.xml");
  const mjModel& m = plant.model();
  const int b = mj_name2id(&m, mjOBJ_BODY, "e2_box0");
  const int h1 = mj_name2id(&m, mjOBJ_BODY, "e2_box1"), h2 = mj_name2id(&m, mjOBJ_BODY, "e2_box1_half");
  ASSERT_GE(h2, 0);
  const double I0 = m.body_inertia[3 * b], I1 = m.body_inertia[3 * h2];
  const double mass0 = m.body_mass[b], mass1 = m.body_mass[h1] + m.body_mass[h2];
  auto boxes = make_scene_object(box_params(), plant);
  EXPECT_EQ(m.body_mass[b], 0.2);
  EXPECT_NEAR(m.body_inertia[3 * b], I0 * 0.2 / mass0, 1e-15);
  // the soft box: its two halves together have the box mass
  EXPECT_NEAR(m.body_mass[h1] + m.body_mass[h2], 0.2, 1e-15);
  EXPECT_NEAR(m.body_inertia[3 * h2], I1 * 0.2 / mass1, 1e-15);
  EXPECT_EQ(m.geom_friction[3 * mj_name2id(&m, mjOBJ_GEOM, "e2_box1_geom")], 1.2);
  EXPECT_EQ(m.geom_friction[3 * mj_name2id(&m, mjOBJ_GEOM, "e2_box1_half_geom")], 1.2);
  EXPECT_EQ(m.geom_friction[3 * mj_name2id(&m, mjOBJ_GEOM, "r_hand_collision0")], 1.2);
}

TEST(Boxes, BoxLeavingItsPlaceAcrossThePressingAxisIsADropOnlyWhileGrasped) {
  Plant plant = Plant::load(kModels + "/e2_boxes.xml");
  auto boxes = make_scene_object(box_params(), plant);
  place_box(plant, 1, -0.02, 2);  // not grasped: no drop
  boxes->update(plant, 0.1);
  EXPECT_FALSE(boxes->figures().dropped);
  boxes->set_grasp(plant, true);
  place_box(plant, 2, -0.05, 1);  // 5 cm along the pressing axis (the squeeze): not a drop
  boxes->update(plant, 0.15);
  EXPECT_FALSE(boxes->figures().dropped);
  // r_ee z is world y to ~1e-4 rad: the 5 cm along it leave a few µm across it
  EXPECT_NEAR(boxes->figures().displacement, 0.0, 1e-5);
  place_box(plant, 1, -0.02, 2);  // 2 cm down from its grasped place: within 3 cm
  boxes->update(plant, 0.2);
  EXPECT_FALSE(boxes->figures().dropped);
  EXPECT_NEAR(boxes->figures().displacement, 0.02, 1e-5);
  place_box(plant, 1, -0.02, 2);  // 4 cm
  boxes->update(plant, 0.3);
  EXPECT_TRUE(boxes->figures().dropped);
  EXPECT_EQ(boxes->figures().drop_time, 0.3);
  EXPECT_NEAR(boxes->figures().max_displacement, 0.04, 1e-5);
  place_box(plant, 1, 0.04, 2);  // back in place: the drop and the largest displacement stay
  boxes->update(plant, 0.4);
  EXPECT_TRUE(boxes->figures().dropped);
  EXPECT_EQ(boxes->figures().drop_time, 0.3);
  EXPECT_NEAR(boxes->figures().displacement, 0.0, 1e-5);  // box 2, still 5 cm along the axis
  EXPECT_NEAR(boxes->figures().max_displacement, 0.04, 1e-5);
}

TEST(Boxes, SoftBoxSpringTakesTheScenarioStiffnessAndDamping) {
  Plant plant = Plant::load(kModels + "/e2_boxes.xml");
  const mjModel& m = plant.model();
  const int j = mj_name2id(&m, mjOBJ_JOINT, "e2_box1_spring");
  ASSERT_GE(j, 0);
  const double k0 = m.jnt_stiffness[j], b0 = m.dof_damping[m.jnt_dofadr[j]];
  EXPECT_GT(k0, 0.0);
  {
    auto boxes = make_scene_object(box_params(), plant);  // 0: as in the scene
    EXPECT_EQ(m.jnt_stiffness[j], k0);
    EXPECT_EQ(m.dof_damping[m.jnt_dofadr[j]], b0);
  }
  ObjectParams p = box_params();
  p.stiffness = 321.0;
  p.damping = 2.5;
  auto boxes = make_scene_object(p, plant);
  EXPECT_EQ(m.jnt_stiffness[j], 321.0);
  EXPECT_EQ(m.dof_damping[m.jnt_dofadr[j]], 2.5);
}

TEST(Boxes, ForceIsTheMeanOverTheForceWindow) {
  Plant plant = Plant::load(kModels + "/e2_boxes.xml");
  ObjectParams p = box_params();
  p.force_window = 0.0025;  // the samples of the last 2.5 ms: this one and the two before
  auto boxes = make_scene_object(p, plant);
  place_box(plant, 0, -0.0075);  // pressed into the right palm: a contact force
  std::vector<double> raw;
  for (int i = 0; i < 5; ++i) {
    if (i == 3) place_box(plant, 0, -0.0005);  // deeper: a larger force from now on
    boxes->update(plant, 0.001 * (i + 1));
    raw.push_back(0.5 * (boxes->figures().force_right + boxes->figures().force_left));
    EXPECT_EQ(boxes->figures().force_raw, raw.back());
    ASSERT_GT(raw.back(), 0.0);
    const size_t from = raw.size() >= 3 ? raw.size() - 3 : 0;
    double mean = 0.0;
    for (size_t k = from; k < raw.size(); ++k) mean += raw[k];
    mean /= static_cast<double>(raw.size() - from);
    EXPECT_NEAR(boxes->figures().force, mean, 1e-12 * mean) << "sample " << i;
  }
  EXPECT_GT(raw[3], raw[2]);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SceneObjects, CommittedE2ScenesAreWhatTheGeneratorWritesFromTheRobotScene) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "duet_e2_scenes_test";
  std::filesystem::remove_all(out);
  const std::string cmd = "python3 " + kModels + "/tools/gen_e2_scenes.py --out " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* name : {"e2_strip.xml", "e2_boxes.xml"})
    EXPECT_EQ(slurp((out / name).string()), slurp(kModels + "/" + name))
        << name << " is stale: run python3 models/tools/gen_e2_scenes.py";
  std::filesystem::remove_all(out);
}

TEST(SceneObjects, AnObjectMissingFromTheSceneIsAnInputError) {
  Plant plant = Plant::load(kModels + "/duet_scene.xml");
  EXPECT_THROW(make_scene_object(strip_params(), plant), InputError);
  EXPECT_THROW(make_scene_object(box_params(), plant), InputError);
  ObjectParams none;
  EXPECT_EQ(make_scene_object(none, plant), nullptr);
}

}  // namespace
}  // namespace duet::sim
