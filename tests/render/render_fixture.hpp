#pragma once
// A small scene for the renderer's tests: a grey floor, a red box, a blue arm on a hinge, a fixed
// camera "front" looking at them, an off-screen buffer of 320x240. Loaded from memory (mjVFS).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "duet/sim/mujoco_errors.hpp"
#include "duet/sim/plant.hpp"
#include "duet/sim/render.hpp"

namespace duet::sim::test {

inline constexpr const char* kSceneXml = R"(
<mujoco model="render_test">
  <visual>
    <global offwidth="320" offheight="240"/>
  </visual>
  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.5 0.5 0.5 1"/>
    <body name="box" pos="0 0 0.15">
      <freejoint name="box"/>
      <geom name="box" type="box" size="0.15 0.15 0.15" rgba="1 0 0 1"/>
    </body>
    <body name="arm" pos="0.5 0 0.3">
      <joint name="hinge" type="hinge" axis="0 1 0"/>
      <geom name="arm" type="capsule" fromto="0 0 0 0 0 0.3" size="0.04" rgba="0 0 1 1"/>
    </body>
    <camera name="front" pos="0 -2 0.8" xyaxes="1 0 0 0 0.3 1" fovy="45"/>
  </worldbody>
</mujoco>
)";

// the plant's RAII handles
using sim::DataPtr;
using sim::ModelPtr;

inline ModelPtr load_model_from_string(const char* xml) {
  install_mujoco_handlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const int size = int(std::strlen(xml));
  if (mj_makeEmptyFileVFS(vfs.get(), "scene.xml", size) != 0) return nullptr;
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml, std::size_t(size));
  char error[1000] = "";
  ModelPtr m(mj_loadXML("scene.xml", vfs.get(), error, sizeof error));
  mj_deleteVFS(vfs.get());
  EXPECT_TRUE(m) << error;
  return m;
}

// The pixel (column, row from the top, as floats: pixel i covers [i, i+1)) where p_W projects in
// the MJCF camera `camid`, from its pose in d (cam_xpos, cam_xmat: columns are the camera's x, y,
// z axes; it looks along -z) and its vertical field of view fovy.
inline std::array<double, 2> project(const mjModel* m, const mjData* d, int camid, const Vector3d& p_W, int width,
                                     int height) {
  const Eigen::Map<const Vector3d> p_WC(d->cam_xpos + 3 * camid);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WC(d->cam_xmat + 9 * camid);
  const Vector3d p_C = R_WC.transpose() * (p_W - p_WC);
  const double f = 0.5 * height / std::tan(0.5 * m->cam_fovy[camid] * M_PI / 180.0);  // pixels per unit
  return {0.5 * width + f * p_C.x() / -p_C.z(), 0.5 * height - f * p_C.y() / -p_C.z()};
}

// The marker's purple (0.6, 0.2, 0.8) is hue 280°; lit, translucent over other colours it stays
// between violet and magenta, far from the scenes' greys, sky blue (~215°), browns and reds.
inline bool is_marker_purple(const std::uint8_t* p) {
  const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
  const double max = std::max({r, g, b}), min = std::min({r, g, b});
  if (max < 0.3 || (max - min) / max < 0.4) return false;  // too dark or too grey to tell
  double hue = 0.0;
  if (max == r) hue = 60.0 * std::fmod((g - b) / (max - min) + 6.0, 6.0);
  else if (max == g) hue = 60.0 * ((b - r) / (max - min) + 2.0);
  else hue = 60.0 * ((r - g) / (max - min) + 4.0);
  return hue > 255.0 && hue < 315.0;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("DISPLAY");  // OSMesa must not need one
    model_ = load_model_from_string(kSceneXml);
    ASSERT_TRUE(model_);
    data_.reset(mj_makeData(model_.get()));
    mj_forward(model_.get(), data_.get());
    take_mujoco_warnings();
  }
  void TearDown() override { EXPECT_TRUE(take_mujoco_warnings().empty()) << "MuJoCo warned"; }

  mjModel* m() { return model_.get(); }
  mjData* d() { return data_.get(); }
  ModelPtr model_;
  DataPtr data_;
};

}  // namespace duet::sim::test
