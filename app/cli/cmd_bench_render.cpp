// duet bench render: frames per second of duet's render path against a bare MuJoCo render loop
// on the same model, machine and run (docs/rendering.md).
//
// duet's path per frame: mj_step up to the frame's simulated time, Renderer::render with two
// pose markers and the text overlay a run draws, the frame handed to a sink. The reference per
// frame: the same steps, mjv_updateScene, mjr_render, mjr_readPixels and nothing else (what
// MuJoCo's record.cc does). The two alternate in rounds so that both see the same machine load;
// the figures are medians over rounds.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "duet/error.hpp"
#include "duet/sim/mujoco_errors.hpp"
#include "duet/sim/render.hpp"
#include "paths.hpp"

namespace duet::app {
namespace {

struct RenderBenchOptions {
  bool json = false;
  std::string model = "models/duet_scene.xml";
  int width = 640;
  int height = 480;
  int frames = 60;
  int rounds = 5;
  double fps = 30.0;  // simulated-time schedule: steps per frame = 1 / (fps * timestep)
  std::string camera = "front";
  bool no_shadows = false;
  bool no_reflections = false;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What a run does with a frame, at the cost of reading it: a checksum of one pixel per row.
struct ChecksumSink {
  std::uint64_t sum = 0;
  void operator()(const sim::Frame& f) {
    for (int y = 0; y < f.height; ++y) sum += f.pixel(f.width / 2, y)[1];
  }
};

void reset(const mjModel* m, mjData* d) {
  if (m->nkey > 0) {
    mj_resetDataKeyframe(m, d, 0);
  } else {
    mj_resetData(m, d);
  }
  mj_forward(m, d);
}

// the figures of one `duet bench render`
struct RenderBenchFigures {
  std::string path;  // the model file
  sim::RenderOptions options;
  int steps_per_frame = 0, frames_per_path = 0;
  std::vector<double> duet_fps, bare_fps;  // per round
  double ratio = 0.0;                      // median over rounds of bare time / duet time
  std::vector<std::string> warnings;       // MuJoCo's
  std::uint64_t checksum = 0;
};

void print_render_bench(const RenderBenchOptions& o, const RenderBenchFigures& f) {
  const double fps_duet = median(f.duet_fps), fps_bare = median(f.bare_fps);
  if (o.json) {
    nlohmann::json j = {{"benchmark", "render"},
                        {"model", f.path},
                        {"width", o.width},
                        {"height", o.height},
                        {"camera", f.options.camera.name.empty() ? "free" : o.camera},
                        {"frames_per_path", f.frames_per_path},
                        {"rounds", o.rounds},
                        {"steps_per_frame", f.steps_per_frame},
                        {"shadows", f.options.shadows},
                        {"reflections", f.options.reflections},
                        {"duet_fps", fps_duet},
                        {"bare_mujoco_fps", fps_bare},
                        {"ratio", f.ratio},
                        {"ratio_goal", 0.9},
                        {"duet_fps_rounds", f.duet_fps},
                        {"bare_mujoco_fps_rounds", f.bare_fps},
                        {"mujoco_warnings", f.warnings.size()},
                        {"checksum", f.checksum}};
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("render %dx%d, camera %s, %s, %d steps per frame, %d frames per path in %d rounds%s%s\n", o.width,
                o.height, f.options.camera.name.empty() ? "free" : o.camera.c_str(), f.path.c_str(), f.steps_per_frame,
                f.frames_per_path, o.rounds, o.no_shadows ? ", no shadows" : "",
                o.no_reflections ? ", no reflections" : "");
    std::printf("  duet renderer (step, render, markers, text, read, flip, sink): %8.2f frames/s  %7.2f ms/frame\n",
                fps_duet, 1e3 / fps_duet);
    std::printf("  bare MuJoCo loop (step, updateScene, render, readPixels):      %8.2f frames/s  %7.2f ms/frame\n",
                fps_bare, 1e3 / fps_bare);
    std::printf("  ratio duet / bare (median over rounds): %.3f (goal >= 0.9)\n", f.ratio);
    if (!f.warnings.empty()) std::printf("  MuJoCo warned %zu times (first: %s)\n", f.warnings.size(), f.warnings[0].c_str());
  }
}

int run_render_bench(const RenderBenchOptions& o) {
  sim::install_mujoco_handlers();
  const std::filesystem::path path = data_path(o.model);
  if (!std::filesystem::exists(path)) throw InputError(o.model, "--model", "no such model file");
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> model(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!model) throw InputError(path.string(), "", error);
  const mjModel* m = model.get();
  if (o.frames < o.rounds || o.rounds < 1) throw InputError("duet bench render", "--frames", "needs at least --rounds frames");

  sim::RenderOptions render_options{.width = o.width,
                                    .height = o.height,
                                    .camera = sim::CameraView::named(o.camera),
                                    .shadows = !o.no_shadows,
                                    .reflections = !o.no_reflections};
  if (mj_name2id(m, mjOBJ_CAMERA, o.camera.c_str()) < 0) render_options.camera = sim::CameraView{};  // free camera
  sim::Renderer renderer(m, render_options);
  sim::BareRenderLoop bare(m, render_options);
  std::unique_ptr<mjData, DataDeleter> d_duet(mj_makeData(m));
  std::unique_ptr<mjData, DataDeleter> d_bare(mj_makeData(m));
  reset(m, d_duet.get());
  reset(m, d_bare.get());
  const int steps_per_frame = std::max(1, int(std::lround(1.0 / (o.fps * m->opt.timestep))));

  // what a run draws: the desired poses of both hands and three lines of text
  sim::Overlay overlay;
  overlay.markers.resize(2);
  overlay.text_left = "time\nmode\nerror";
  overlay.text_right.reserve(128);
  ChecksumSink sink;
  std::uint64_t bare_sum = 0;

  auto duet_frame = [&](int i) {
    for (int s = 0; s < steps_per_frame; ++s) mj_step(m, d_duet.get());
    char text[128];
    std::snprintf(text, sizeof text, "%.3f s\nconstrained\n%.2e / %.0e", d_duet->time, 1e-4 * (1 + i % 7), 1e-3);
    overlay.text_right.assign(text);
    overlay.markers[0] = sim::PoseMarker(Vector3d(0.45, -0.15, 1.0), Matrix3d::Identity());
    overlay.markers[1] = sim::PoseMarker(Vector3d(0.45, 0.15, 1.0), Matrix3d::Identity());
    sink(renderer.render(m, d_duet.get(), overlay));
  };
  auto bare_frame = [&] {
    for (int s = 0; s < steps_per_frame; ++s) mj_step(m, d_bare.get());
    bare_sum += bare.render(m, d_bare.get())[0];
  };
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };

  // warm up both (first frames upload textures, fill caches)
  for (int i = 0; i < 3; ++i) {
    duet_frame(i);
    bare_frame();
  }
  std::vector<double> duet_fps, bare_fps, ratios;
  const int per_round = o.frames / o.rounds;
  for (int r = 0; r < o.rounds; ++r) {
    double t_duet = 0, t_bare = 0;
    // alternate which goes first, so neither always follows the other's cache state
    for (int pass = 0; pass < 2; ++pass) {
      const bool duet_now = (pass == 0) == (r % 2 == 0);
      const auto t0 = clock::now();
      for (int i = 0; i < per_round; ++i) duet_now ? duet_frame(i) : bare_frame();
      (duet_now ? t_duet : t_bare) = seconds(t0, clock::now());
    }
    duet_fps.push_back(per_round / t_duet);
    bare_fps.push_back(per_round / t_bare);
    ratios.push_back(t_bare / t_duet);
  }
  RenderBenchFigures f{.path = path.string(),
                       .options = render_options,
                       .steps_per_frame = steps_per_frame,
                       .frames_per_path = per_round * o.rounds,
                       .duet_fps = std::move(duet_fps),
                       .bare_fps = std::move(bare_fps),
                       .ratio = median(ratios),
                       .warnings = sim::take_mujoco_warnings(),
                       .checksum = sink.sum + bare_sum};
  print_render_bench(o, f);
  return kExitOk;
}

}  // namespace

void add_bench_render_commands(Commands& c) {
  auto options = std::make_shared<RenderBenchOptions>();
  CLI::App* cmd = c.bench.add_subcommand(
      "render", "Frames per second of duet's off-screen render path against a bare MuJoCo render loop (OSMesa)");
  cmd->add_flag("--json", options->json, "Print the figures as JSON");
  cmd->add_option("--model", options->model, "MJCF model to render")->capture_default_str();
  cmd->add_option("--width", options->width, "Frame width in pixels")->capture_default_str();
  cmd->add_option("--height", options->height, "Frame height in pixels")->capture_default_str();
  cmd->add_option("--frames", options->frames, "Frames per path, split over the rounds")->capture_default_str();
  cmd->add_option("--rounds", options->rounds, "Alternating rounds (duet, bare) to take medians over")
      ->capture_default_str();
  cmd->add_option("--fps", options->fps, "Video frame rate: simulated time between frames is 1/fps")
      ->capture_default_str();
  cmd->add_option("--camera", options->camera, "Camera of the model (a free camera if it has none by that name)")
      ->capture_default_str();
  cmd->add_flag("--no-shadows", options->no_shadows, "Render without shadow maps (both paths)");
  cmd->add_flag("--no-reflections", options->no_reflections, "Render without floor reflections (both paths)");
  cmd->callback([options, &code = c.exit_code] { code = run_render_bench(*options); });
}

}  // namespace duet::app
