#include "duet/sim/render.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>

#include "duet/error.hpp"
#include "duet/sim/mujoco_errors.hpp"

namespace duet::sim {
namespace {

std::string camera_names(const mjModel* m) {
  std::string s;
  for (int i = 0; i < m->ncam; ++i) {
    if (!s.empty()) s += ", ";
    s += mj_id2name(m, mjOBJ_CAMERA, i) ? mj_id2name(m, mjOBJ_CAMERA, i) : ("#" + std::to_string(i));
  }
  return s.empty() ? "none" : s;
}

// axis tints of a marker's frame: x red, y green, z blue, mixed with the marker's colour
constexpr float kAxisTint[3][3] = {{0.9f, 0.15f, 0.15f}, {0.15f, 0.8f, 0.15f}, {0.15f, 0.25f, 0.95f}};

}  // namespace

// An OSMesa (software Mesa) context with its own RGBA colour buffer. MuJoCo renders into its
// off-screen framebuffer object inside this context, so the buffer itself is only the "window".
struct Renderer::OsmesaContext {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> window;
  int width;
  int height;

  OsmesaContext(int w, int h) : window(std::size_t(w) * h * 4), width(w), height(h) {
    // RGBA, 24 depth bits, 8 stencil bits, no accumulation buffer, no shared context
    ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!ctx) throw RuntimeFailure("renderer: OSMesaCreateContextExt failed (is libOSMesa from libosmesa6 installed?)");
    make_current();
  }
  ~OsmesaContext() {
    if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx);
  }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // Returns false if OSMesa refuses (it only fails for bad arguments).
  bool make_current() {
    if (OSMesaGetCurrentContext() == ctx) return true;
    return OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, width, height) == GL_TRUE;
  }
};

Renderer::Renderer(const mjModel* m, const RenderOptions& options) : model_(m) {
  install_mujoco_handlers();
  if (!m) throw InputError("renderer: no model");
  const int offwidth = m->vis.global.offwidth;
  const int offheight = m->vis.global.offheight;
  if (options.width <= 0 || options.height <= 0 || options.width > offwidth || options.height > offheight) {
    throw InputError("renderer", "size",
                     "frame size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                         " does not fit the model's off-screen buffer " + std::to_string(offwidth) + "x" +
                         std::to_string(offheight) + " (raise <visual><global offwidth offheight/> in the MJCF)");
  }

  // camera: a named MJCF camera is fixed to its body; otherwise a free camera orbiting lookat
  mjv_defaultCamera(&camera_);
  if (!options.camera.name.empty()) {
    const int camid = mj_name2id(m, mjOBJ_CAMERA, options.camera.name.c_str());
    if (camid < 0) {
      throw InputError("renderer", "camera",
                       "no camera named '" + options.camera.name + "' in the model (cameras: " + camera_names(m) + ")");
    }
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = camid;
  } else {
    camera_.type = mjCAMERA_FREE;
    for (int i = 0; i < 3; ++i) camera_.lookat[i] = options.camera.lookat[i];
    camera_.distance = options.camera.distance;
    camera_.azimuth = options.camera.azimuth;
    camera_.elevation = options.camera.elevation;
  }

  // GL: OSMesa context, then MuJoCo's GL resources (textures, meshes, fonts, off-screen FBO)
  gl_ = std::make_unique<OsmesaContext>(options.width, options.height);
  if (!gl_->make_current()) throw RuntimeFailure("renderer: OSMesaMakeCurrent failed");
  mjv_defaultOption(&option_);
  option_.geomgroup[4] = options.self_collision_geoms ? 1 : 0;
  mjv_defaultPerturb(&perturb_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  // room for the model's geoms and sites, their decor, a ghost copy of them and the markers
  const int maxgeom = 2 * (m->ngeom + m->nsite + m->ntendon) + 256;
  mjv_makeScene(m, &scene_, maxgeom);
  scene_.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = options.reflections ? 1 : 0;
  mjr_makeContext(m, &context_, options.font_scale);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw RuntimeFailure("renderer: MuJoCo could not make its off-screen framebuffer in the OSMesa context");
  }
  viewport_ = mjrRect{0, 0, options.width, options.height};

  ghost_data_ = mj_makeData(m);
  frame_.width = options.width;
  frame_.height = options.height;
  frame_.rgb.assign(std::size_t(options.width) * options.height * 3, 0);
  row_.resize(std::size_t(options.width) * 3);
}

Renderer::~Renderer() {
  gl_->make_current();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  mj_deleteData(ghost_data_);
}

bool Renderer::add_geom(int type, const mjtNum size[3], const mjtNum pos[3], const mjtNum mat[9],
                        const float rgba[4]) {
  if (scene_.ngeom >= scene_.maxgeom) {
    ++dropped_geoms_;
    return false;
  }
  mjvGeom* g = scene_.geoms + scene_.ngeom++;
  mjv_initGeom(g, type, size, pos, mat, rgba);  // category mjCAT_DECOR, no object
  g->emission = 0.25f;                          // stays readable in shadow
  return true;
}

void Renderer::add_marker(const PoseMarker& marker) {
  const mjtNum size[3] = {marker.radius, marker.radius, marker.radius};
  const mjtNum pos[3] = {marker.p_WM.x(), marker.p_WM.y(), marker.p_WM.z()};
  mjtNum mat[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) mat[3 * r + c] = marker.R_WM(r, c);
  if (!add_geom(mjGEOM_SPHERE, size, pos, mat, marker.rgba.data())) {
    dropped_geoms_ += kGeomsPerMarker - 1;
    return;
  }
  // three lines from the sphere's surface along the columns of R_WM, to 4 radii from the centre. [NUMERIC] Lines, not
  // capsules: in software rendering each capsule costs as much as a sphere (~3 ms at 640x480 on
  // llvmpipe under load), a line almost nothing. Width in pixels grows with the frame.
  const double length = 4.0 * marker.radius;
  const double line_width = 2.0 + frame_.height / 240.0;
  for (int axis = 0; axis < 3; ++axis) {
    const float rgba[4] = {0.5f * (marker.rgba[0] + kAxisTint[axis][0]), 0.5f * (marker.rgba[1] + kAxisTint[axis][1]),
                           0.5f * (marker.rgba[2] + kAxisTint[axis][2]), marker.rgba[3]};
    if (!add_geom(mjGEOM_LINE, nullptr, nullptr, nullptr, rgba)) {
      dropped_geoms_ += 2 - axis;
      return;
    }
    const Vector3d base = marker.p_WM + marker.radius * marker.R_WM.col(axis);  // on the sphere
    const Vector3d tip = marker.p_WM + length * marker.R_WM.col(axis);
    mjv_makeConnector(scene_.geoms + scene_.ngeom - 1, mjGEOM_LINE, line_width, base.x(), base.y(), base.z(),
                      tip.x(), tip.y(), tip.z());
  }
}

void Renderer::add_ghost(const mjModel* m, const mjData* d, const Overlay& overlay) {
  // forward kinematics of the reference configuration in a data of our own, then the model's
  // moving geoms (mjCAT_DYNAMIC) a second time, recoloured translucent
  std::copy(overlay.ghost_qpos.begin(), overlay.ghost_qpos.end(), ghost_data_->qpos);
  if (m->nmocap > 0) {
    std::copy(d->mocap_pos, d->mocap_pos + 3 * m->nmocap, ghost_data_->mocap_pos);
    std::copy(d->mocap_quat, d->mocap_quat + 4 * m->nmocap, ghost_data_->mocap_quat);
  }
  mj_kinematics(m, ghost_data_);
  const int first = scene_.ngeom;
  mjv_addGeoms(m, ghost_data_, &option_, &perturb_, mjCAT_DYNAMIC, &scene_);
  // Where the ghost coincides with the model (reference and plant agree) their surfaces have the
  // same depth give or take rounding, and the depth test picks one or the other pixel by pixel, a
  // pattern that changes every frame. Each ghost geom is scaled about the eye by s < 1: its image
  // is the same (a perspective projection from the eye does not see the scaling), its depth
  // s times the model's, so it is drawn over the model wherever they coincide. [NUMERIC] 1 − s =
  // 2e-3: 5 mm at 2.5 m, some 300 times the 24-bit depth buffer's step there (znear 1 % of the
  // model's extent), and a fraction of a pixel of size change for meshes, whose size is not scaled.
  constexpr mjtNum s = 1.0 - 2e-3;
  mjtNum eye[3];
  for (int k = 0; k < 3; ++k) eye[k] = 0.5 * (scene_.camera[0].pos[k] + scene_.camera[1].pos[k]);
  for (int i = first; i < scene_.ngeom; ++i) {
    mjvGeom& g = scene_.geoms[i];
    std::copy(overlay.ghost_rgba.begin(), overlay.ghost_rgba.end(), g.rgba);
    g.objtype = mjOBJ_UNKNOWN;  // not selectable, not segmented as the real body
    g.objid = -1;
    g.category = mjCAT_DECOR;
    g.texid = -1;
    for (int k = 0; k < 3; ++k) g.pos[k] = static_cast<float>(eye[k] + s * (g.pos[k] - eye[k]));
    if (g.type != mjGEOM_MESH)
      for (float& x : g.size) x = static_cast<float>(s * x);
  }
  take_mujoco_warnings();  // a full geom buffer (mjWARN_VGEOMFULL) only loses ghost geoms
}

const Frame& Renderer::render(const mjModel* m, mjData* d, const Overlay& overlay) {
  if (m != model_) throw RuntimeFailure("renderer: render() called with a model other than the one it was made for");
  gl_->make_current();

  // abstract scene: the model, then what the overlay adds
  mjv_updateScene(m, d, &option_, &perturb_, &camera_, mjCAT_ALL, &scene_);
  if (!overlay.ghost_qpos.empty() && int(overlay.ghost_qpos.size()) == m->nq) add_ghost(m, d, overlay);
  for (const PoseMarker& marker : overlay.markers) add_marker(marker);

  // draw off-screen, text on top, read back
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjr_render(viewport_, &scene_, &context_);
  if (!overlay.text_left.empty() || !overlay.text_right.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport_, overlay.text_left.c_str(), overlay.text_right.c_str(),
                &context_);
  }
  mjr_readPixels(frame_.rgb.data(), nullptr, viewport_, &context_);

  // GL rows run bottom-up; the frame's run top-down
  const std::size_t stride = std::size_t(frame_.width) * 3;
  for (int y = 0; y < frame_.height / 2; ++y) {
    std::uint8_t* top = frame_.rgb.data() + stride * y;
    std::uint8_t* bottom = frame_.rgb.data() + stride * (frame_.height - 1 - y);
    std::memcpy(row_.data(), top, stride);
    std::memcpy(top, bottom, stride);
    std::memcpy(bottom, row_.data(), stride);
  }
  return frame_;
}

}  // namespace duet::sim

namespace duet::sim {

BareRenderLoop::BareRenderLoop(const mjModel* m, const RenderOptions& options)
    : renderer_(std::make_unique<Renderer>(m, options)), rgb_(std::size_t(options.width) * options.height * 3) {}

BareRenderLoop::~BareRenderLoop() = default;

const std::vector<std::uint8_t>& BareRenderLoop::render(const mjModel* m, mjData* d) {
  Renderer& r = *renderer_;
  r.gl_->make_current();  // the benchmark alternates between this loop and a Renderer
  mjv_updateScene(m, d, &r.option_, &r.perturb_, &r.camera_, mjCAT_ALL, &r.scene_);
  mjr_render(r.viewport_, &r.scene_, &r.context_);
  mjr_readPixels(rgb_.data(), nullptr, r.viewport_, &r.context_);
  return rgb_;
}

}  // namespace duet::sim
