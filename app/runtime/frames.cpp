#include "frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "duet/error.hpp"

namespace duet::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

FrameScheduler::FrameScheduler(const RenderSettings& rs, const fs::path& out, sim::Plant& plant,
                               const sim::JointSet& qp_set, double duration, bool quiet)
    : rs_(rs), out_(out), plant_(plant), qp_set_(qp_set), stills_(rs.stills) {
  std::sort(stills_.begin(), stills_.end());
  if (!rs.any()) return;
  sim::RenderOptions ro;
  ro.width = rs.width;
  ro.height = rs.height;
  ro.camera = sim::CameraView::named(rs.camera);
  ro.font_scale = rs.width < 800 ? mjFONTSCALE_100 : mjFONTSCALE_150;  // the overlay keeps to a corner
  ro.self_collision_geoms = rs.self_collision;
  renderer_ = std::make_unique<sim::Renderer>(&plant.model(), ro);
  if (rs.frames) pngs_ = std::make_unique<sim::PngSequence>(out / "frames");
  if (rs.video) {
    sim::VideoOptions vo;
    vo.output = out / "video.mp4";
    vo.log = out / "ffmpeg.log";
    vo.width = rs.width;
    vo.height = rs.height;
    vo.fps = rs.fps;
    vo.program = rs.ffmpeg;
    try {
      video_ = std::make_unique<sim::VideoWriter>(vo);
    } catch (const RuntimeFailure& e) {
      error_ = e.what();  // the run goes on; PNG frames still work
      if (!quiet) std::fprintf(stderr, "duet: video: %s\n", e.what());
    }
  }
  if (rs.video || rs.frames) frames_total_ = static_cast<std::int64_t>(std::llround(duration * rs.fps));
}

// one frame of the current plant state, with the desired hand poses as markers and a text overlay
const sim::Frame& FrameScheduler::draw(const CycleRecord& r) {
  constexpr double kRad2Deg = 180.0 / M_PI;
  overlay_.clear();
  const Isometry3d X_WB = plant_.base_pose();
  const Isometry3d XA = X_WB * r.X_des_A, XB = X_WB * r.X_des_B;
  overlay_.markers.emplace_back(XA.translation(), XA.linear());
  overlay_.markers.emplace_back(XB.translation(), XB.linear());
  if (rs_.ghost) {
    const mjModel& m = plant_.model();
    overlay_.ghost_qpos.assign(plant_.data().qpos, plant_.data().qpos + m.nq);
    for (int i = 0; i < qp_set_.size(); ++i)
      overlay_.ghost_qpos[static_cast<std::size_t>(qp_set_.qpos_adr[static_cast<std::size_t>(i)])] = r.q_ref[i];
  }
  char right[256];
  const Vector6d tol_now = 0.5 * (r.d_high - r.d_low);
  std::snprintf(right, sizeof right, "%.2f s\n%s%s\n%.1f / %.1f mm\n%.2f / %.2f deg", r.t,
                std::string(ik::to_string(r.mode)).c_str(), r.bimanual ? "" : " (bimanual off)",
                r.err_ref.head<3>().cwiseAbs().maxCoeff() * 1e3, tol_now.head<3>().minCoeff() * 1e3,
                r.err_ref.tail<3>().cwiseAbs().maxCoeff() * kRad2Deg, tol_now.tail<3>().minCoeff() * kRad2Deg);
  overlay_.text_left = "time\nmode\nrelative position error\nrelative orientation error";
  overlay_.text_right = right;
  const SelfCollisionFigures& sc = r.self_collision;
  if (rs_.self_collision && r.has_self_collision && sc.pair_plant >= 0) {
    // the plant's closest pair: a red marker on each surface, its name and distance
    for (const Vector3d& p : {sc.p_a_plant, sc.p_b_plant}) {
      sim::PoseMarker mk(X_WB * p, X_WB.linear(), 0.008);
      mk.rgba = {0.9f, 0.1f, 0.1f, 1.0f};
      overlay_.markers.push_back(mk);
    }
    std::snprintf(right, sizeof right, "\n%s %.1f mm%s", pair_names_.at(static_cast<std::size_t>(sc.pair_plant)).c_str(),
                  sc.d_plant * 1e3, sc.contacts > 0 ? " (contact)" : "");
    overlay_.text_left += "\nclosest pair (plant)";
    overlay_.text_right += right;
  }
  return renderer_->render(&plant_.model(), &plant_.mutable_data(), overlay_);
}

void FrameScheduler::due(const CycleRecord& r) {
  if (!renderer_) return;
  while (next_frame_ < frames_total_ && r.t + 1e-9 >= static_cast<double>(next_frame_) / rs_.fps) {
    const sim::Frame& f = draw(r);
    if (video_ && error_.empty()) {
      const sim::VideoStatus vs = video_->write(f);
      if (!vs.ok()) error_ = vs.message;
    }
    if (pngs_) {
      const sim::PngStatus ps = pngs_->write(f);
      if (!ps.ok) report(ps.message);
    }
    ++next_frame_;
    ++frames_done_;
  }
  while (next_still_ < stills_.size() && r.t + 1e-9 >= stills_[next_still_]) {
    char name[64];
    std::snprintf(name, sizeof name, "still_%.3f.png", stills_[next_still_]);
    const sim::PngStatus ps = sim::write_png(out_ / name, draw(r));
    if (!ps.ok) report(ps.message);
    ++next_still_;
  }
}

void FrameScheduler::close() {
  if (!video_) return;
  const sim::VideoStatus vs = video_->close();
  if (!vs.ok()) report(vs.message);
}

void FrameScheduler::write_summary(json& sm) const {
  if (!renderer_) return;
  json& rj = sm["render"];
  rj["camera"] = rs_.camera;
  rj["width"] = rs_.width;
  rj["height"] = rs_.height;
  rj["fps"] = rs_.fps;
  rj["frames"] = frames_done_;
  rj["video"] = video_ ? json((out_ / "video.mp4").string()) : json(nullptr);
  rj["error"] = error_.empty() ? json(nullptr) : json(error_);
}

}  // namespace duet::app
