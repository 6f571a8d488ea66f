// Pose generators: the twist each one reports is the time derivative of the pose it reports
// (central finite differences), and the shapes match their definitions.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "duet/error.hpp"
#include "duet/pose_generator.hpp"
#include "duet/so3.hpp"

namespace duet {
namespace {

Vector6d finite_difference_twist(PoseGenerator& gen, double t, double h) {
  const PoseSample a = gen.sample(t - h);
  const PoseSample b = gen.sample(t + h);
  Vector6d V;
  V.head<3>() = (b.X.translation() - a.X.translation()) / (2 * h);
  V.tail<3>() = so3::log(b.X.linear() * a.X.linear().transpose()) / (2 * h);
  return V;
}

Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(u(rng), u(rng), u(rng));
  X.linear() = so3::exp(Vector3d(u(rng), u(rng), u(rng)) * 2.0);
  return X;
}

TEST(So3, LeftJacobianIsTheDerivativeOfExp) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 200; ++k) {
    const Vector3d phi(u(rng), u(rng), u(rng));
    const Vector3d dphi(u(rng), u(rng), u(rng));
    const double h = 1e-6;
    const Matrix3d Rp = so3::exp(phi + h * dphi), Rm = so3::exp(phi - h * dphi);
    const Vector3d w_fd = so3::log(Rp * Rm.transpose()) / (2 * h);
    EXPECT_LT((w_fd - so3::left_jacobian(phi) * dphi).norm(), 1e-8 * (1 + dphi.norm()));
    EXPECT_LT((so3::left_jacobian_inverse(phi) * so3::left_jacobian(phi) - Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT((so3::log(so3::exp(phi)) - phi).norm(), 1e-12) << phi.transpose();
  }
  // small angles use the series
  const Vector3d tiny(1e-6, -2e-6, 3e-7);
  EXPECT_LT((so3::exp(tiny) - Eigen::AngleAxisd(tiny.norm(), tiny.normalized()).toRotationMatrix()).norm(), 1e-15);
}

TEST(PoseGenerators, SineTwistIsTheDerivativeOfItsPose) {
  std::mt19937 rng(11);
  SineParams p;
  p.position_amplitude = Vector3d(0.35, 0.2, 0.1);
  p.orientation_amplitude = Vector3d(0.17, 0.3, 0.5);
  p.frequency = 0.2;
  p.phase = Vector3d(0.0, M_PI / 8, M_PI / 4);
  SineGenerator gen(random_pose(rng), p);
  for (double t : {0.0, 0.3, 1.7, 2.5, 4.9}) {
    const Vector6d V = gen.sample(t).V;
    EXPECT_LT((V - finite_difference_twist(gen, t, 1e-5)).norm(), 1e-7) << "t = " << t;
  }
}

TEST(PoseGenerators, SineFollowsTableOneDefinition) {
  SineParams p;
  p.position_amplitude = Vector3d::Constant(0.35);
  p.orientation_amplitude = Vector3d::Constant(10.0 * M_PI / 180);
  p.frequency = 0.01;
  p.phase = Vector3d(0.0, M_PI / 8, M_PI / 4);
  const Isometry3d X_c = Isometry3d::Identity();
  SineGenerator gen(X_c, p);
  const PoseSample s = gen.sample(25.0);  // a quarter period: sin(π/2 + φ) = cos φ
  EXPECT_NEAR(s.X.translation().x(), 0.35, 1e-12);
  EXPECT_NEAR(s.X.translation().y(), 0.35 * std::cos(M_PI / 8), 1e-12);
  EXPECT_NEAR(s.X.translation().z(), 0.35 * std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(so3::log(s.X.linear()).x(), 10.0 * M_PI / 180, 1e-12);
}

TEST(PoseGenerators, MinJerkStartsAndEndsAtRestOnItsEndpoints) {
  std::mt19937 rng(3);
  const Isometry3d A = random_pose(rng), B = random_pose(rng);
  MinJerkGenerator gen(A, B, 2.0);
  EXPECT_TRUE(gen.sample(0.0).X.isApprox(A, 1e-12));
  EXPECT_TRUE(gen.sample(2.0).X.isApprox(B, 1e-12));
  EXPECT_TRUE(gen.sample(5.0).X.isApprox(B, 1e-12));
  EXPECT_LT(gen.sample(0.0).V.norm(), 1e-15);
  EXPECT_LT(gen.sample(2.0).V.norm(), 1e-15);
  for (double t : {0.1, 0.7, 1.0, 1.9}) {
    EXPECT_LT((gen.sample(t).V - finite_difference_twist(gen, t, 1e-6)).norm(), 1e-7) << "t = " << t;
  }
}

class ReplayFile : public ::testing::Test {
 protected:
  // one file per test: CTest runs the tests of this fixture in parallel processes
  std::filesystem::path path_ = std::filesystem::temp_directory_path() /
      (std::string("duet_replay_") + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".csv");
  void write(const std::string& text) { std::ofstream(path_) << text; }
  void TearDown() override { std::filesystem::remove(path_); }
};

TEST_F(ReplayFile, UnfilteredReplayInterpolatesTheRecording) {
  write("t,px,py,pz,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,1,0,0,0.7071067811865476,0,0,0.7071067811865476\n");
  ReplayGenerator gen(read_wrist_csv(path_.string()), 0.0, Isometry3d::Identity());
  const PoseSample s = gen.sample(0.5);
  EXPECT_NEAR(s.X.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(so3::log(s.X.linear()).z(), M_PI / 4, 1e-12);
  EXPECT_NEAR(s.V[0], 1.0, 1e-12);
  EXPECT_NEAR(s.V[5], M_PI / 2, 1e-12);
}

TEST_F(ReplayFile, FilteredReplayConvergesToAHeldInputWithItsTimeConstant) {
  write("t,px,py,pz,qw,qx,qy,qz\n0,1,0,0,1,0,0,0\n10,1,0,0,1,0,0,0\n");
  Isometry3d offset = Isometry3d::Identity();
  ReplayGenerator gen(read_wrist_csv(path_.string()), 0.1, offset);
  gen.sample(0.0);
  // starts on the input: no transient
  EXPECT_NEAR(gen.sample(0.5).X.translation().x(), 1.0, 1e-12);
}

TEST_F(ReplayFile, FilterLagsAStepByOneTimeConstant) {
  write("t,px,py,pz,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.001,1,0,0,1,0,0,0\n20,1,0,0,1,0,0,0\n");
  ReplayGenerator gen(read_wrist_csv(path_.string()), 0.2, Isometry3d::Identity());
  gen.sample(0.0);
  double x = 0.0;
  for (int k = 1; k <= 201; ++k) x = gen.sample(0.001 * k).X.translation().x();
  EXPECT_NEAR(x, 1.0 - std::exp(-1.0), 0.01);  // after T_f = 0.2 s: 63 %
}

TEST_F(ReplayFile, BadRowsNameTheFileLineAndColumn) {
  const auto expect_error = [&](const std::string& text, const std::string& fragment) {
    write(text);
    try {
      read_wrist_csv(path_.string());
      ADD_FAILURE() << "no error for: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string header = "t,px,py,pz,qw,qx,qy,qz\n";
  expect_error(header + "0,0,0,0,1,0,0,0\n1,0,x,0,1,0,0,0\n", ":3: key 'py'");
  expect_error(header + "0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0\n", ":3: expected 8 columns");
  expect_error(header + "0,0,0,0,1,0,0,0\n0,0,0,0,1,0,0,0\n", ":3: key 't': time must increase");
  expect_error(header + "0,0,0,0,1,0,0,0\n1,nan,0,0,1,0,0,0\n", "key 'px'");
  expect_error(header + "0,0,0,0,1,0,0,0\n1,0,0,0,0,0,0,0\n", "quaternion is zero");
  expect_error(header + "0,0,0,0,1,0,0,0\n", "at least two rows");
}

}  // namespace
}  // namespace duet
