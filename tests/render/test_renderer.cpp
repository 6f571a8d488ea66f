// The off-screen renderer: what a frame shows, where, and that it is reproducible.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "duet/error.hpp"
#include "duet/sim/png.hpp"
#include "duet/sim/render.hpp"
#include "render_fixture.hpp"

namespace duet::sim::test {
namespace {

// FNV-1a over the frame's bytes
std::uint64_t hash_pixels(const Frame& f) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint8_t b : f.rgb) h = (h ^ b) * 1099511628211ull;
  return h;
}

bool is_red(const std::uint8_t* p) { return p[0] > 120 && p[1] < 50 && p[2] < 50; }
bool is_blue(const std::uint8_t* p) { return p[2] > 120 && p[0] < 50 && p[1] < 50; }
bool is_purple(const std::uint8_t* p) { return is_marker_purple(p); }

int count_pixels(const Frame& f, const std::function<bool(const std::uint8_t*)>& pred) {
  int n = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) n += pred(f.pixel(x, y)) ? 1 : 0;
  return n;
}

const std::uint8_t* pixel_at(const Frame& f, const std::array<double, 2>& uv) {
  return f.pixel(int(std::floor(uv[0])), int(std::floor(uv[1])));
}

void save_for_inspection(const Frame& f, const std::string& name) {
  write_png(std::filesystem::path(::testing::TempDir()) / name, f);
}

TEST_F(RenderTest, FrameShowsTheModelsColoursWhereTheyProject) {
  Renderer renderer(m(), {.width = 320, .height = 240, .camera = CameraView::named("front")});
  const Frame& frame = renderer.render(m(), d());
  save_for_inspection(frame, "render_model.png");
  ASSERT_EQ(frame.rgb.size(), 320u * 240u * 3u);

  // not blank: many distinct grey levels over the picture
  int min = 255, max = 0;
  for (std::uint8_t b : frame.rgb) {
    min = std::min<int>(min, b);
    max = std::max<int>(max, b);
  }
  EXPECT_GT(max - min, 100);

  const int camid = mj_name2id(m(), mjOBJ_CAMERA, "front");
  const int box = mj_name2id(m(), mjOBJ_GEOM, "box");
  const int arm = mj_name2id(m(), mjOBJ_GEOM, "arm");
  // the box's centre and the arm's midpoint, projected with the camera's pose and fovy
  const auto box_uv = project(m(), d(), camid, Eigen::Map<const Vector3d>(d()->geom_xpos + 3 * box), 320, 240);
  const auto arm_uv = project(m(), d(), camid, Eigen::Map<const Vector3d>(d()->geom_xpos + 3 * arm), 320, 240);
  const std::uint8_t* at_box = pixel_at(frame, box_uv);
  const std::uint8_t* at_arm = pixel_at(frame, arm_uv);
  EXPECT_TRUE(is_red(at_box)) << "at " << box_uv[0] << "," << box_uv[1] << ": " << int(at_box[0]) << " "
                              << int(at_box[1]) << " " << int(at_box[2]);
  EXPECT_TRUE(is_blue(at_arm)) << "at " << arm_uv[0] << "," << arm_uv[1] << ": " << int(at_arm[0]) << " "
                               << int(at_arm[1]) << " " << int(at_arm[2]);
  // the box (0.3 m wide, ~2 m away, f = 120 / tan(22.5°) = 290 px/m) covers roughly 40x40 pixels
  const int red = count_pixels(frame, is_red);
  EXPECT_GT(red, 800);
  EXPECT_LT(red, 4000);
  // the picture's top rows are sky (above the horizon, the camera pitches down 17°), not floor
  EXPECT_FALSE(is_red(frame.pixel(160, 2)));
}

TEST_F(RenderTest, MarkerIsPurpleWhereItsCentreProjects) {
  Renderer renderer(m(), {.width = 320, .height = 240, .camera = CameraView::named("front")});
  Overlay overlay;
  const Vector3d p_WM(-0.45, 0.0, 0.5);  // in front of the floor, clear of box and arm
  // axes turned so that each makes the same angle with the line of sight: none projects onto the
  // sphere's centre (they start on its surface, 0.82 radii off centre in the picture)
  const int camid = mj_name2id(m(), mjOBJ_CAMERA, "front");
  const Vector3d view = (p_WM - Eigen::Map<const Vector3d>(d()->cam_xpos + 3 * camid)).normalized();
  const Matrix3d R_WM = Quaterniond::FromTwoVectors(Vector3d(1, 1, 1).normalized(), view).toRotationMatrix();
  overlay.markers.emplace_back(p_WM, R_WM, 0.04);
  const Frame& frame = renderer.render(m(), d(), overlay);
  save_for_inspection(frame, "render_marker.png");

  const auto uv = project(m(), d(), camid, p_WM, 320, 240);
  const std::uint8_t* p = pixel_at(frame, uv);
  EXPECT_TRUE(is_purple(p)) << "at " << uv[0] << "," << uv[1] << ": " << int(p[0]) << " " << int(p[1]) << " "
                            << int(p[2]);
  EXPECT_EQ(renderer.dropped_geoms(), 0);

  // without the marker that pixel is not purple, and there is no purple anywhere
  const Frame plain = renderer.render(m(), d());
  EXPECT_FALSE(is_purple(pixel_at(plain, uv)));
  EXPECT_EQ(count_pixels(plain, is_purple), 0);
}

TEST_F(RenderTest, SameStateGivesIdenticalBytes) {
  Renderer renderer(m(), {.width = 320, .height = 240, .camera = CameraView::named("front")});
  Overlay overlay;
  overlay.markers.emplace_back(Vector3d(-0.4, 0.1, 0.6), Matrix3d::Identity());
  overlay.text_left = "time\nmode";
  overlay.text_right = "1.250 s\nconstrained";
  const std::uint64_t first = hash_pixels(renderer.render(m(), d(), overlay));

  // another state in between, then the first state again, and a second renderer of its own
  d()->qpos[7] = 1.0;  // the hinge
  mj_forward(m(), d());
  const std::uint64_t moved = hash_pixels(renderer.render(m(), d(), overlay));
  d()->qpos[7] = 0.0;
  mj_forward(m(), d());
  const std::uint64_t again = hash_pixels(renderer.render(m(), d(), overlay));
  Renderer other(m(), {.width = 320, .height = 240, .camera = CameraView::named("front")});
  const std::uint64_t other_hash = hash_pixels(other.render(m(), d(), overlay));

  EXPECT_NE(first, moved);
  EXPECT_EQ(first, again);
  EXPECT_EQ(first, other_hash);
}

TEST_F(RenderTest, OverlayTextIsDrawnInTheTopLeftOnly) {
  Renderer renderer(m(), {.width = 320, .height = 240, .camera = CameraView::named("front")});
  const Frame plain = renderer.render(m(), d());
  Overlay overlay;
  overlay.text_left = "time\nerror";
  overlay.text_right = "0.500 s\n1.0e-04 / 1.0e-03";
  const Frame& text = renderer.render(m(), d(), overlay);
  save_for_inspection(text, "render_text.png");

  int changed_top_left = 0, changed_elsewhere = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const bool changed = std::memcmp(plain.pixel(x, y), text.pixel(x, y), 3) != 0;
      (x < 240 && y < 120 ? changed_top_left : changed_elsewhere) += changed ? 1 : 0;
    }
  EXPECT_GT(changed_top_left, 200);
  EXPECT_EQ(changed_elsewhere, 0);
}

TEST_F(RenderTest, GhostShowsTheReferenceConfigurationTranslucent) {
  Renderer renderer(m(), {.width = 320, .height = 240, .camera = CameraView::named("front")});
  Overlay overlay;
  overlay.ghost_qpos.assign(d()->qpos, d()->qpos + m()->nq);
  overlay.ghost_qpos[0] = -0.5;  // the box's reference 0.5 m to the left, floating at z = 0.4
  overlay.ghost_qpos[2] = 0.4;
  overlay.ghost_rgba = {0.0f, 1.0f, 0.0f, 0.5f};
  const Frame& frame = renderer.render(m(), d(), overlay);
  save_for_inspection(frame, "render_ghost.png");

  const auto uv = project(m(), d(), mj_name2id(m(), mjOBJ_CAMERA, "front"), Vector3d(-0.5, 0.0, 0.4), 320, 240);
  const std::uint8_t* p = pixel_at(frame, uv);
  // half green over the floor behind: green dominates, and the real box is still red
  EXPECT_GT(int(p[1]), int(p[0]) + 40) << int(p[0]) << " " << int(p[1]) << " " << int(p[2]);
  EXPECT_GT(int(p[1]), int(p[2]) + 40);
  const auto box_uv = project(m(), d(), mj_name2id(m(), mjOBJ_CAMERA, "front"), Vector3d(0, 0, 0.15), 320, 240);
  EXPECT_TRUE(is_red(pixel_at(frame, box_uv)));
}

TEST_F(RenderTest, GhostWhereItCoincidesWithTheModelDoesNotZFight) {
  // the ghost at the model's own pose give or take a few µrad (reference and plant agreeing): the
  // coinciding translucent and opaque surfaces must not fight for the depth test, which shows as a
  // pattern of ghost and model pixels that changes from one frame to the next
  Renderer renderer(m(), {.width = 320, .height = 240, .camera = CameraView::named("front")});
  Overlay overlay;
  overlay.ghost_rgba = {0.0f, 1.0f, 0.0f, 0.5f};
  const int hinge = m()->jnt_qposadr[mj_name2id(m(), mjOBJ_JOINT, "hinge")];
  std::vector<std::vector<std::uint8_t>> frames;
  for (const double dq : {-2e-6, 0.0, 3e-6}) {
    overlay.ghost_qpos.assign(d()->qpos, d()->qpos + m()->nq);
    overlay.ghost_qpos[static_cast<std::size_t>(hinge)] += dq;
    frames.push_back(renderer.render(m(), d(), overlay).rgb);
  }
  save_for_inspection(renderer.render(m(), d(), overlay), "render_ghost_coinciding.png");
  const Frame& plain = renderer.render(m(), d());
  // z-fighting flips pixels between the model's colour and the ghost's over it (tens of levels);
  // a few µrad only move the shading by a level or two
  int flipped = 0, model = 0, tinted = 0;
  for (std::size_t i = 0; i < frames[0].size(); i += 3) {
    for (int c = 0; c < 3; ++c) {
      const int a = frames[0][i + c], b = frames[1][i + c], e = frames[2][i + c];
      if (std::abs(a - b) > 8 || std::abs(b - e) > 8) {
        ++flipped;
        break;
      }
    }
    // a pixel of the red box or the blue arm: the ghost's green over it
    const int r = plain.rgb[i], g = plain.rgb[i + 1], b = plain.rgb[i + 2];
    if ((r > g + 60 && r > b + 60) || (b > r + 60 && b > g + 60)) {
      ++model;
      tinted += frames[1][i + 1] > g + 20;
    }
  }
  EXPECT_EQ(flipped, 0) << "pixels that flip between three frames of a ghost a few µrad apart";
  EXPECT_GT(model, 1000);
  EXPECT_GE(tinted, model * 99 / 100) << "of " << model << " pixels of the model, the ghost is over " << tinted;
  const auto box_uv = project(m(), d(), mj_name2id(m(), mjOBJ_CAMERA, "front"), Vector3d(0, 0, 0.15), 320, 240);
  const std::uint8_t* p = frames[1].data() + 3 * (std::size_t(box_uv[1]) * 320 + std::size_t(box_uv[0]));
  EXPECT_GT(int(p[1]), 60) << "the box under the ghost: green mixed in";
}

TEST_F(RenderTest, FreeCameraLooksAtItsTarget) {
  // from straight above (elevation -90°) at the box: the picture's centre is the box's red top
  Renderer renderer(m(), {.width = 160, .height = 120, .camera = CameraView::free({0, 0, 0.3}, 2.0, 90.0, -89.0)});
  const Frame& frame = renderer.render(m(), d());
  save_for_inspection(frame, "render_free.png");
  // lit from above the top face is a light red: red well above green and blue
  const auto reddish = [](const std::uint8_t* p) { return p[0] > p[1] + 80 && p[0] > p[2] + 80; };
  EXPECT_TRUE(reddish(frame.pixel(80, 60)));
  EXPECT_FALSE(reddish(frame.pixel(5, 5)));
}

TEST_F(RenderTest, SizeBeyondTheOffscreenBufferIsRejectedNamingTheLimit) {
  try {
    Renderer renderer(m(), {.width = 640, .height = 240, .camera = CameraView::named("front")});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("640x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
}

TEST_F(RenderTest, UnknownCameraIsRejectedListingTheModelsCameras) {
  try {
    Renderer renderer(m(), {.width = 320, .height = 240, .camera = CameraView::named("head_rgb")});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("head_rgb"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("front"), std::string::npos) << e.what();
  }
}

TEST_F(RenderTest, RenderingLoadsNoGlxOrEglLibrary) {
  Renderer renderer(m(), {.width = 64, .height = 48, .camera = CameraView::named("front")});
  renderer.render(m(), d());
  std::ifstream maps("/proc/self/maps");
  std::string line;
  bool osmesa = false;
  while (std::getline(maps, line)) {
    EXPECT_EQ(line.find("libGLX"), std::string::npos) << line;
    EXPECT_EQ(line.find("libEGL"), std::string::npos) << line;
    EXPECT_EQ(line.find("libGL.so"), std::string::npos) << line;
    osmesa = osmesa || line.find("libOSMesa") != std::string::npos;
  }
  EXPECT_TRUE(osmesa);
}

}  // namespace
}  // namespace duet::sim::test
