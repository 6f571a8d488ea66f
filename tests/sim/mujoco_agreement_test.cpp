// The acceptance of core's robot model: it agrees with MuJoCo's compilation of the same robot
// (models/duet.urdf vs models/duet_scene.xml) on hand poses, Jacobians, J̇q̇, M and h of the QP's
// 19 joints over 200 random states, within the tolerances of docs/robot-model.md.

#include <gtest/gtest.h>

#include "duet/error.hpp"
#include "model_check.hpp"

namespace duet {
namespace {

TEST(MujocoAgreement, CoreMatchesMujocoOnTwoHundredRandomStates) {
  app::ModelCheckOptions options;
  options.urdf = std::string(DUET_SOURCE_DIR) + "/models/duet.urdf";
  options.mjcf = std::string(DUET_SOURCE_DIR) + "/models/duet_scene.xml";
  options.samples = 200;
  options.seed = 2024;
  const app::ModelCheckReport report = app::check_model_against_mujoco(options);
  std::printf("%s", report.table().c_str());
  ASSERT_EQ(report.rows.size(), 12u);
  for (const app::ModelCheckRow& row : report.rows) {
    EXPECT_TRUE(row.ok()) << row.quantity << ": " << row.worst << " > " << row.tolerance << " at sample "
                          << row.worst_sample;
  }
}

TEST(MujocoAgreement, MissingSceneIsAnInputError) {
  app::ModelCheckOptions options;
  options.urdf = std::string(DUET_SOURCE_DIR) + "/models/duet.urdf";
  options.mjcf = std::string(DUET_TEST_DATA_DIR) + "/urdf/no_such_scene.xml";
  options.samples = 1;
  try {
    (void)app::check_model_against_mujoco(options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace duet
