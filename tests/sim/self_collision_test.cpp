// The plant's self-contacts are core's self-collision model (collision.hpp): the MJCF's self geoms
// are core's proxies, its explicit contact pairs are core's pairs, and core's distances agree with
// MuJoCo's own collision functions (mjCOLLISIONFUNC, with a margin wide enough that separated geoms
// report their distance) to 1e-9 m.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "duet/collision.hpp"
#include "duet/robot_model.hpp"
#include "duet/sim/plant.hpp"

namespace duet::sim {
namespace {

const std::string kModels = DUET_SOURCE_DIR "/models";

const std::vector<std::string> kQpJoints = {
    "torso_yaw",        "torso_pitch",     "torso_roll",       "r_shoulder_yaw",  "r_shoulder_pitch",
    "r_shoulder_roll",  "r_upper_arm_yaw", "r_elbow_pitch",    "r_forearm_yaw",   "r_wrist_pitch",
    "r_wrist_roll",     "l_shoulder_yaw",  "l_shoulder_pitch", "l_shoulder_roll", "l_upper_arm_yaw",
    "l_elbow_pitch",    "l_forearm_yaw",   "l_wrist_pitch",    "l_wrist_roll"};

struct Fixture {
  std::map<std::string, double> home;
  RobotModel model;
  collision::CollisionModel cm;
  Plant plant;
  std::vector<std::string> proxy_geom;  // per proxy: the MJCF geom name "<link>_self<k>"

  static std::map<std::string, double> read_home() {
    std::map<std::string, double> h;
    for (const auto& kv : YAML::LoadFile(kModels + "/home_pose.yaml")) h[kv.first.as<std::string>()] = kv.second.as<double>();
    return h;
  }
  static collision::CollisionSpec read_spec() {
    const YAML::Node root = YAML::LoadFile(kModels + "/self_collision.yaml");
    collision::CollisionSpec spec;
    spec.links = root["links"].as<std::vector<std::string>>();
    spec.min_chain_distance = root["min_chain_distance"].as<int>();
    for (const auto& p : root["exclude"]) spec.exclude.emplace_back(p[0].as<std::string>(), p[1].as<std::string>());
    return spec;
  }
  Fixture()
      : home(read_home()),
        model(RobotModel::from_urdf(kModels + "/duet.urdf", kQpJoints, home)),
        cm(collision::CollisionModel::from_urdf(model, read_spec())),
        plant(Plant::load(kModels + "/duet_scene.xml")) {
    std::map<std::string, int> count;
    for (const collision::Capsule& c : cm.proxies()) proxy_geom.push_back(c.link + "_self" + std::to_string(count[c.link]++));
  }
  const mjModel& m() const { return plant.model(); }
};

TEST(PlantSelfCollision, ContactPairsAreCoresPairs) {
  const Fixture f;
  std::set<std::pair<std::string, std::string>> core, mujoco;
  for (const collision::Pair& p : f.cm.pairs()) core.emplace(f.proxy_geom[p.a], f.proxy_geom[p.b]);
  const mjModel& m = f.m();
  for (int i = 0; i < m.npair; ++i) {
    mujoco.emplace(mj_id2name(&m, mjOBJ_GEOM, m.pair_geom1[i]), mj_id2name(&m, mjOBJ_GEOM, m.pair_geom2[i]));
    EXPECT_EQ(m.pair_margin[i], 0.0);
  }
  EXPECT_EQ(mujoco, core);
  // the self geoms collide through these pairs only
  for (const std::string& g : f.proxy_geom) {
    const int id = mj_name2id(&m, mjOBJ_GEOM, g.c_str());
    ASSERT_GE(id, 0) << g;
    EXPECT_EQ(m.geom_contype[id], 0);
    EXPECT_EQ(m.geom_conaffinity[id], 0);
  }
}

// a state: the QP joints at random inside their limits, the others at home
class States {
 public:
  explicit States(const Fixture& f) : f_(f), data_(mj_makeData(&f.m())), gen_(17) {}
  ~States() { mj_deleteData(data_); }
  VectorXd next() {
    const mjModel& m = f_.m();
    mj_resetDataKeyframe(&m, data_, mj_name2id(&m, mjOBJ_KEY, "home"));
    VectorXd q(f_.model.nv());
    for (int i = 0; i < f_.model.nv(); ++i) {
      const double lo = f_.model.q_low()[i], hi = f_.model.q_high()[i];
      q[i] = std::uniform_real_distribution<double>(lo, hi)(gen_);
      data_->qpos[m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, kQpJoints[i].c_str())]] = q[i];
    }
    mj_kinematics(&m, data_);
    return q;
  }
  mjData* data() { return data_; }

 private:
  const Fixture& f_;
  mjData* data_;
  std::mt19937 gen_;
};

// a point of MuJoCo's world in core's W (the robot's base frame)
Vector3d in_base(const mjModel& m, const mjData& d, const mjtNum* x) {
  const int base = mj_name2id(&m, mjOBJ_BODY, "base_link");
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d.xmat + 9 * base);
  return R.transpose() * (Vector3d(x[0], x[1], x[2]) - Vector3d(d.xpos[3 * base], d.xpos[3 * base + 1], d.xpos[3 * base + 2]));
}

TEST(PlantSelfCollision, SelfGeomsAreCoresProxiesInEveryState) {
  const Fixture f;
  const mjModel& m = f.m();
  States states(f);
  RobotData data(f.model);
  collision::CollisionData cd(f.cm, f.model.nv());
  for (int trial = 0; trial < 50; ++trial) {
    const VectorXd q = states.next();
    const mjData& d = *states.data();
    forward_kinematics(f.model, data, q, VectorXd::Zero(f.model.nv()));
    collision::compute(f.cm, f.model, data, cd);
    for (std::size_t i = 0; i < f.proxy_geom.size(); ++i) {
      const int g = mj_name2id(&m, mjOBJ_GEOM, f.proxy_geom[i].c_str());
      const Vector3d c = in_base(m, d, d.geom_xpos + 3 * g);
      EXPECT_NEAR(m.geom_size[3 * g], f.cm.proxies()[i].radius, 1e-15);
      if (m.geom_type[g] == mjGEOM_SPHERE) {
        EXPECT_LT((c - cd.a0_W[i]).norm(), 1e-9) << f.proxy_geom[i];
        EXPECT_LT((c - cd.a1_W[i]).norm(), 1e-9) << f.proxy_geom[i];
        continue;
      }
      ASSERT_EQ(m.geom_type[g], mjGEOM_CAPSULE);
      // the capsule's axis ends: centre ± half-length along the geom's z (in either order)
      const mjtNum* R = d.geom_xmat + 9 * g;
      const double h = m.geom_size[3 * g + 1];
      const mjtNum e0[3] = {d.geom_xpos[3 * g] - h * R[2], d.geom_xpos[3 * g + 1] - h * R[5], d.geom_xpos[3 * g + 2] - h * R[8]};
      const mjtNum e1[3] = {d.geom_xpos[3 * g] + h * R[2], d.geom_xpos[3 * g + 1] + h * R[5], d.geom_xpos[3 * g + 2] + h * R[8]};
      const Vector3d p0 = in_base(m, d, e0), p1 = in_base(m, d, e1);
      const double same = std::max((p0 - cd.a0_W[i]).norm(), (p1 - cd.a1_W[i]).norm());
      const double swapped = std::max((p1 - cd.a0_W[i]).norm(), (p0 - cd.a1_W[i]).norm());
      EXPECT_LT(std::min(same, swapped), 1e-9) << f.proxy_geom[i];
    }
  }
}

TEST(PlantSelfCollision, DistancesAgreeWithMujocosCollisionFunctions) {
  const Fixture f;
  const mjModel& m = f.m();
  States states(f);
  RobotData data(f.model);
  collision::CollisionData cd(f.cm, f.model.nv());
  const double margin = 2.0;  // m: every separated pair of the robot reports a contact
  int separated = 0, overlapping = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const VectorXd q = states.next();
    mjData* d = states.data();
    forward_kinematics(f.model, data, q, VectorXd::Zero(f.model.nv()));
    collision::compute(f.cm, f.model, data, cd);
    for (std::size_t k = 0; k < f.cm.pairs().size(); ++k) {
      int g1 = mj_name2id(&m, mjOBJ_GEOM, f.proxy_geom[f.cm.pairs()[k].a].c_str());
      int g2 = mj_name2id(&m, mjOBJ_GEOM, f.proxy_geom[f.cm.pairs()[k].b].c_str());
      if (m.geom_type[g1] > m.geom_type[g2]) std::swap(g1, g2);  // the table's upper triangle
      mjContact con[mjMAXCONPAIR];
      const int n = mjCOLLISIONFUNC[m.geom_type[g1]][m.geom_type[g2]](&m, d, con, g1, g2, margin);
      ASSERT_GE(n, 1) << f.cm.pair_name(static_cast<int>(k));
      double dist = con[0].dist;
      for (int i = 1; i < n; ++i) dist = std::min(dist, static_cast<double>(con[i].dist));
      const double core = cd.pairs[k].d;
      if (core > 0.0) {
        EXPECT_NEAR(core, dist, 1e-9) << f.cm.pair_name(static_cast<int>(k)) << " trial " << trial;
        ++separated;
      } else {
        // overlapping: MuJoCo's penetration depth of two capsules is the same segment distance
        EXPECT_NEAR(core, dist, 1e-9) << f.cm.pair_name(static_cast<int>(k)) << " trial " << trial;
        ++overlapping;
      }
    }
  }
  EXPECT_GT(separated, 10000);
  RecordProperty("overlapping", overlapping);
}

}  // namespace
}  // namespace duet::sim
