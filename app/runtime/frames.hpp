#pragma once
// Rendering a run, outside the control computation: frames on a simulated-time schedule (video
// frames and PNG frames at 1/fps, stills at chosen times) drawn from the plant's state after a
// cycle, with the desired hand poses as markers, the IK's reference as an optional ghost and a text
// overlay (time, mode, the relative errors against the band). A video that cannot start or fails
// is reported (summary render.error); the run goes on.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cycle_record.hpp"
#include "duet/sim/plant.hpp"
#include "duet/sim/png.hpp"
#include "duet/sim/render.hpp"
#include "duet/sim/video.hpp"

namespace duet::app {

struct RenderSettings {
  bool video = false;          // video.mp4 (H.264 yuv420p, fragmented MP4) by the ffmpeg program
  bool frames = false;         // frames/frame_NNNNNN.png
  std::vector<double> stills;  // simulated times of single PNG stills (still_<t>.png); ends the run
                               // after the last one
  std::string camera = "front";
  int width = 640, height = 480;
  double fps = 30.0;
  bool ghost = false;          // the IK reference posture as a translucent ghost
  bool self_collision = false; // the self-collision proxies and the plant's closest pair (when monitored)
  std::string ffmpeg = "ffmpeg";
  bool any() const { return video || frames || !stills.empty(); }
};

class FrameScheduler {
 public:
  // Nothing is made when `settings.any()` is false. Throws RuntimeFailure when no off-screen
  // context can be made; a video that cannot start is reported on stderr (unless quiet).
  FrameScheduler(const RenderSettings& settings, const std::filesystem::path& out, sim::Plant& plant,
                 const sim::JointSet& qp_set, double duration, bool quiet);

  // the names of the self-collision pairs, for the overlay of --self-collision
  void set_pair_names(std::vector<std::string> names) { pair_names_ = std::move(names); }
  // Draws every frame and still due at r.t (the plant is in the state of r).
  void due(const CycleRecord& r);
  // every still is taken and there is nothing else to render: the run can end
  bool done() const { return !stills_.empty() && next_still_ == stills_.size() && !rs_.video && !rs_.frames; }
  std::int64_t frames_done() const { return frames_done_; }
  std::int64_t frames_total() const { return frames_total_; }
  void close();  // ends the video
  // summary["render"] when anything was rendered
  void write_summary(nlohmann::json& summary) const;

 private:
  const sim::Frame& draw(const CycleRecord& r);
  void report(const std::string& error) {
    if (error_.empty()) error_ = error;
  }

  const RenderSettings& rs_;
  std::filesystem::path out_;
  sim::Plant& plant_;
  const sim::JointSet& qp_set_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::unique_ptr<sim::VideoWriter> video_;
  std::unique_ptr<sim::PngSequence> pngs_;
  std::string error_;
  sim::Overlay overlay_;
  std::vector<std::string> pair_names_;
  std::vector<double> stills_;
  std::size_t next_still_ = 0;
  std::int64_t frames_total_ = 0, next_frame_ = 0, frames_done_ = 0;
};

}  // namespace duet::app
