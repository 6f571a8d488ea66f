// Off-screen rendering: duet's Renderer (markers, text, row flip) against the bare MuJoCo loop of
// record.cc, one frame per iteration, on models/duet_scene.xml from its "front" camera. Compare
// the two in the same run (`duet bench render` prints the ratio).

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <memory>

#include "duet/sim/mujoco_errors.hpp"
#include "duet/sim/render.hpp"
#include "paths.hpp"

namespace {

using namespace duet;

struct Scene {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  Scene() {
    sim::install_mujoco_handlers();
    char error[1000] = "";
    m = mj_loadXML(app::data_path("models/duet_scene.xml").c_str(), nullptr, error, sizeof error);
    if (m) {
      d = mj_makeData(m);
      if (m->nkey > 0) mj_resetDataKeyframe(m, d, 0);
      mj_forward(m, d);
    }
  }
  ~Scene() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
};

const sim::RenderOptions kOptions{.width = 320, .height = 240, .camera = sim::CameraView::named("front")};

void BM_RenderBareMujoco(benchmark::State& state) {
  Scene scene;
  if (!scene.m) return state.SkipWithError("models/duet_scene.xml did not load");
  sim::BareRenderLoop bare(scene.m, kOptions);
  for (auto _ : state) benchmark::DoNotOptimize(bare.render(scene.m, scene.d).data());
}
BENCHMARK(BM_RenderBareMujoco)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_RenderDuet(benchmark::State& state) {
  Scene scene;
  if (!scene.m) return state.SkipWithError("models/duet_scene.xml did not load");
  sim::Renderer renderer(scene.m, kOptions);
  sim::Overlay overlay;
  overlay.markers.emplace_back(Vector3d(0.45, -0.15, 1.0), Matrix3d::Identity());
  overlay.markers.emplace_back(Vector3d(0.45, 0.15, 1.0), Matrix3d::Identity());
  overlay.text_left = "time\nmode\nerror";
  overlay.text_right = "1.000 s\nconstrained\n1.0e-04 / 1e-03";
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene.m, scene.d, overlay).rgb.data());
}
BENCHMARK(BM_RenderDuet)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
