#pragma once
// Off-screen rendering of a MuJoCo model with OSMesa: no display, no GPU (SPEC §5, docs/rendering.md).
//
//   Renderer renderer(m, {.width = 1280, .height = 720, .camera = CameraView::named("front")});
//   const Frame& frame = renderer.render(m, d, overlay);   // at a simulated time, outside the cycle
//   video.write(frame);  png.write(frame);
//
// A Renderer owns an OSMesa context (software rasteriser), MuJoCo's abstract scene (mjvScene) and
// GL context (mjrContext), and one RGB frame buffer sized at construction: render() does not
// allocate. MuJoCo draws into its off-screen framebuffer (mjFB_OFFSCREEN), whose size is the
// model's <visual><global offwidth offheight/>; the requested size must fit in it.
//
// What a frame shows: the model from a named camera of the MJCF or a free camera; the markers of
// the overlay (desired hand poses: a purple sphere and three short axes, the purple markers of the
// paper's Fig. 4); optionally a translucent ghost of a reference configuration; the overlay text
// at the top left. Rendering is deterministic: the same state gives the same bytes.
//
// Set-up problems (bad size, unknown camera, no OSMesa) throw duet::InputError or
// duet::RuntimeFailure from the constructor; render() does not throw except when handed a model
// other than the one it was built for (a programming error).

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "duet/types.hpp"

namespace duet::sim {

// An RGB image, 3 bytes per pixel, rows from the top of the picture down (as PNG and video want).
struct Frame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3

  std::size_t bytes() const { return rgb.size(); }
  const std::uint8_t* pixel(int x, int y) const { return rgb.data() + 3 * (std::size_t(y) * width + x); }
};

// Where the picture is taken from: a camera of the MJCF by name (mjCAMERA_FIXED), or a free
// camera orbiting `lookat` (mjCAMERA_FREE; angles in degrees, as MuJoCo's mjvCamera takes them).
struct CameraView {
  std::string name;  // empty: free camera
  std::array<double, 3> lookat{0.0, 0.0, 0.5};
  double distance = 2.5;
  double azimuth = 90.0;
  double elevation = -20.0;

  static CameraView named(std::string camera_name) {
    CameraView v;
    v.name = std::move(camera_name);
    return v;
  }
  static CameraView free(std::array<double, 3> lookat, double distance, double azimuth, double elevation) {
    return CameraView{"", lookat, distance, azimuth, elevation};
  }
};

struct RenderOptions {
  int width = 640;
  int height = 480;
  CameraView camera;
  int font_scale = mjFONTSCALE_150;  // mjtFontScale of the overlay text
  // Shadow maps and floor reflections cost most of a software-rendered frame (llvmpipe, 640x480,
  // shadowsize 4096: about half for shadows, a fifth for reflections); turn them off for speed.
  bool shadows = true;      // mjRND_SHADOW
  bool reflections = true;  // mjRND_REFLECTION
  bool self_collision_geoms = false;  // geom group 4: the self-contact proxies (docs/self_collision.md)
};

// A pose drawn as a marker: sphere at p_WM, three line axes along the columns of R_WM.
struct PoseMarker {
  Vector3d p_WM = Vector3d::Zero();
  Matrix3d R_WM = Matrix3d::Identity();
  double radius = 0.02;       // sphere radius [m]; each axis is 4 radii long
  std::array<float, 4> rgba;  // sphere colour; axes are tinted red / green / blue

  static constexpr std::array<float, 4> kPurple{0.6f, 0.2f, 0.8f, 0.8f};
  PoseMarker() : rgba(kPurple) {}
  PoseMarker(const Vector3d& p, const Matrix3d& R, double r = 0.02) : p_WM(p), R_WM(R), radius(r), rgba(kPurple) {}
};

// What the caller adds to a frame. Reuse one Overlay across frames: clear() keeps capacity, so
// refilling it does not allocate once its strings and vectors have grown.
struct Overlay {
  std::string text_left;   // mjr_overlay first column (e.g. "time\nmode\nerror"), lines by '\n'
  std::string text_right;  // second column (e.g. "1.250 s\nconstrained\n3.1e-04 / 1e-3")
  std::vector<PoseMarker> markers;
  std::vector<double> ghost_qpos;  // empty, or nq values: a translucent copy of the model there
                                   // (any other size draws no ghost)
  std::array<float, 4> ghost_rgba{0.2f, 0.8f, 0.9f, 0.3f};

  void clear() {
    text_left.clear();
    text_right.clear();
    markers.clear();
    ghost_qpos.clear();
  }
};

// Number of mjvGeoms one marker adds to the scene (sphere + three lines).
inline constexpr int kGeomsPerMarker = 4;

class Renderer {
  friend class BareRenderLoop;

 public:
  // Throws duet::InputError if the size does not fit the model's off-screen buffer or the camera
  // is not in the model; duet::RuntimeFailure if no OSMesa context can be made.
  Renderer(const mjModel* m, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws the state in `d` (its kinematics must be current, e.g. after mj_step or mj_forward)
  // with `overlay`, reads the pixels and returns the frame, valid until the next call. Markers
  // that do not fit in the scene's geom buffer are dropped and counted in dropped_geoms().
  const Frame& render(const mjModel* m, mjData* d, const Overlay& overlay);
  const Frame& render(const mjModel* m, mjData* d) { return render(m, d, empty_overlay_); }

  int width() const { return frame_.width; }
  int height() const { return frame_.height; }
  const Frame& frame() const { return frame_; }
  long dropped_geoms() const { return dropped_geoms_; }

 private:
  void add_marker(const PoseMarker& marker);
  void add_ghost(const mjModel* m, const mjData* d, const Overlay& overlay);
  bool add_geom(int type, const mjtNum size[3], const mjtNum pos[3], const mjtNum mat[9], const float rgba[4]);

  struct OsmesaContext;  // RAII OSMesa context + its colour buffer
  std::unique_ptr<OsmesaContext> gl_;
  const mjModel* model_;
  mjvScene scene_;
  mjrContext context_;
  mjvOption option_;
  mjvPerturb perturb_;
  mjvCamera camera_;
  mjrRect viewport_;
  mjData* ghost_data_ = nullptr;  // kinematics of Overlay::ghost_qpos
  Frame frame_;
  std::vector<std::uint8_t> row_;  // one row, for flipping GL's bottom-up rows
  long dropped_geoms_ = 0;
  Overlay empty_overlay_;
};

// The bare MuJoCo render loop that `duet bench render` measures the Renderer against: what
// MuJoCo's record.cc sample does per frame (mjv_updateScene, mjr_render, mjr_readPixels into a
// bottom-up buffer), in an OSMesa context of its own, with nothing else: no markers, no overlay,
// no row flip. Throws like Renderer's constructor.
class BareRenderLoop {
 public:
  BareRenderLoop(const mjModel* m, const RenderOptions& options);
  ~BareRenderLoop();
  BareRenderLoop(const BareRenderLoop&) = delete;
  BareRenderLoop& operator=(const BareRenderLoop&) = delete;

  // One frame of the state in d; returns the bottom-up RGB pixels.
  const std::vector<std::uint8_t>& render(const mjModel* m, mjData* d);

 private:
  std::unique_ptr<Renderer> renderer_;  // only for its OSMesa context and MuJoCo scene/context
  std::vector<std::uint8_t> rgb_;
};

}  // namespace duet::sim
