// The robot scene (models/duet_scene.xml) through each of its cameras, with the hand markers.

#include <gtest/gtest.h>

#include <filesystem>

#include "duet/sim/png.hpp"
#include "duet/sim/render.hpp"
#include "render_fixture.hpp"

namespace duet::sim::test {
namespace {

const std::filesystem::path kScene = std::filesystem::path(DUET_SOURCE_DIR) / "models" / "duet_scene.xml";

class SceneCameras : public ::testing::TestWithParam<const char*> {};

TEST_P(SceneCameras, HandMarkersArePurpleWhereTheyProject) {
  if (!std::filesystem::exists(kScene)) GTEST_SKIP() << kScene << " not there yet";
  ::unsetenv("DISPLAY");
  install_mujoco_handlers();
  char error[1000] = "";
  ModelPtr model(mj_loadXML(kScene.c_str(), nullptr, error, sizeof error));
  ASSERT_TRUE(model) << error;
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  if (m->nkey > 0) mj_resetDataKeyframe(m, d, 0);
  mj_forward(m, d);

  const int camid = mj_name2id(m, mjOBJ_CAMERA, GetParam());
  ASSERT_GE(camid, 0) << GetParam();
  constexpr int kWidth = 640, kHeight = 360;
  Renderer renderer(m, {.width = kWidth, .height = kHeight, .camera = CameraView::named(GetParam())});

  // a marker for each hand, a third of the way from the hand to the camera (so nothing hides it),
  // axes at equal angles to the line of sight (none crosses the sphere's centre in the picture)
  Overlay overlay;
  const Eigen::Map<const Vector3d> p_WC(d->cam_xpos + 3 * camid);
  std::vector<Vector3d> centres;
  for (const char* site : {"r_ee", "l_ee"}) {
    const int id = mj_name2id(m, mjOBJ_SITE, site);
    ASSERT_GE(id, 0) << site;
    const Vector3d p_WS = Eigen::Map<const Vector3d>(d->site_xpos + 3 * id);
    const Vector3d p_WM = p_WS + (p_WC - p_WS) / 3.0;
    const Matrix3d R_WM =
        Quaterniond::FromTwoVectors(Vector3d(1, 1, 1).normalized(), (p_WM - p_WC).normalized()).toRotationMatrix();
    overlay.markers.emplace_back(p_WM, R_WM, 0.015);
    centres.push_back(p_WM);
  }
  overlay.text_left = "time";
  overlay.text_right = "0.000 s";
  const Frame& frame = renderer.render(model.get(), d, overlay);
  write_png(std::filesystem::path(::testing::TempDir()) / (std::string("scene_") + GetParam() + ".png"), frame);

  for (const Vector3d& c : centres) {
    const auto uv = project(m, d, camid, c, kWidth, kHeight);
    ASSERT_GE(uv[0], 0.0);
    ASSERT_LT(uv[0], kWidth);
    ASSERT_GE(uv[1], 0.0);
    ASSERT_LT(uv[1], kHeight);
    const std::uint8_t* p = frame.pixel(int(uv[0]), int(uv[1]));
    EXPECT_TRUE(is_marker_purple(p)) << GetParam() << " at " << uv[0] << "," << uv[1] << ": " << int(p[0]) << " "
                                     << int(p[1]) << " " << int(p[2]);
  }
}

INSTANTIATE_TEST_SUITE_P(EachCamera, SceneCameras, ::testing::Values("front", "side", "head_rgb"));

}  // namespace
}  // namespace duet::sim::test
