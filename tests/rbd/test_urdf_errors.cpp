// Set-up errors of RobotModel::from_urdf: each names the file and the element at fault.

#include <gtest/gtest.h>

#include "duet/error.hpp"
#include "duet/robot_model.hpp"
#include "rbd_test_util.hpp"

namespace duet {
namespace {

// the InputError's message, or "" when nothing was thrown
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(UrdfErrors, MissingFileNamesTheFile) {
  const std::string path = test::urdf_file("no_such_robot.urdf");
  const std::string what = input_error_of([&] { RobotModel::from_urdf(path, {"j1"}); });
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("not found"), std::string::npos) << what;
}

TEST(UrdfErrors, MalformedXmlNamesTheFileAndTheParserMessage) {
  const std::string path = test::urdf_file("malformed.urdf");
  const std::string what = input_error_of([&] { RobotModel::from_urdf(path, {"j1"}); });
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("malformed URDF"), std::string::npos) << what;
}

TEST(UrdfErrors, InvalidUrdfNamesTheElement) {
  const std::string path = test::urdf_file("missing_parent.urdf");
  const std::string what = input_error_of([&] { RobotModel::from_urdf(path, {"j1"}); });
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("no_such_link"), std::string::npos) << what;  // urdfdom's message, passed on
}

TEST(UrdfErrors, UnknownActiveJointIsNamed) {
  const std::string path = test::urdf_file("chain3.urdf");
  const std::string what = input_error_of([&] { RobotModel::from_urdf(path, {"j1", "j_typo"}); });
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("'j_typo'"), std::string::npos) << what;
}

TEST(UrdfErrors, UnknownHeldJointIsNamed) {
  const std::string path = test::urdf_file("chain3.urdf");
  const std::string what = input_error_of([&] { RobotModel::from_urdf(path, {"j1"}, {{"j9", 0.1}}); });
  EXPECT_NE(what.find("'j9'"), std::string::npos) << what;
}

TEST(UrdfErrors, FixedOrFloatingJointCannotBeActive) {
  const std::string chain = test::urdf_file("chain3.urdf");
  std::string what = input_error_of([&] { RobotModel::from_urdf(chain, {"j1", "tip_fixed"}); });
  EXPECT_NE(what.find("'tip_fixed'"), std::string::npos) << what;
  EXPECT_NE(what.find("fixed"), std::string::npos) << what;
  const std::string floating = test::urdf_file("floating.urdf");
  what = input_error_of([&] { RobotModel::from_urdf(floating, {"free", "hinge"}); });
  EXPECT_NE(what.find("'free'"), std::string::npos) << what;
  EXPECT_NE(what.find("floating"), std::string::npos) << what;
  // held, the floating joint is rigid at the identity
  EXPECT_EQ(input_error_of([&] { RobotModel::from_urdf(floating, {"hinge"}); }), "");
}

TEST(UrdfErrors, DuplicateActiveJointIsNamed) {
  const std::string what =
      input_error_of([&] { RobotModel::from_urdf(test::urdf_file("chain3.urdf"), {"j1", "j2", "j1"}); });
  EXPECT_NE(what.find("'j1'"), std::string::npos) << what;
}

TEST(UrdfErrors, UnknownFrameNamesTheFrameAndTheFile) {
  const RobotModel m = test::chain_model();
  EXPECT_TRUE(m.has_frame("tip"));
  EXPECT_FALSE(m.has_frame("r_ee"));
  const std::string what = input_error_of([&] { (void)m.frame_id("r_ee"); });
  EXPECT_NE(what.find("'r_ee'"), std::string::npos) << what;
  EXPECT_NE(what.find("chain3.urdf"), std::string::npos) << what;
}

}  // namespace
}  // namespace duet
