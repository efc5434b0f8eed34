// Frame rendering cost: a 3000-panel body with a 20 000-panel wake at 1280x720 (target < 0.5 s).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <limits>

#include "fixtures.hpp"
#include "render/image_io.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"

namespace {

using namespace upanel;
using namespace upanel::render;

/// 48 panels per surface × 30 spanwise + tip fans = 3072 body panels; 30 × 667 = 20 010 wake panels.
const snapshot::Snapshot& big_scene() {
  static const snapshot::Snapshot s = [] {
    fixtures::WingFixture wf;
    wf.chordwise_panels = 48;
    wf.spanwise_panels = 30;
    wf.wake_rows = 667;
    wf.time = 3.0;
    return fixtures::wing(wf);
  }();
  return s;
}

Renderer& renderer() {
  static Renderer r;
  return r;
}

RenderStyle style_of(int samples, WakeStyle wake) {
  RenderStyle style;
  style.width = 1280;
  style.height = 720;
  style.samples = samples;
  style.wake = wake;
  return style;
}

void report_counts(benchmark::State& state) {
  const snapshot::Snapshot& s = big_scene();
  int body = 0;
  for (int f = 0; f < s.num_faces(); ++f) body += s.kind(f) == 0 ? 1 : 0;
  state.counters["body_panels"] = body;
  state.counters["wake_panels"] = s.num_faces() - body;
}

/// Everything `upanel render` does per frame except the PNG: meshes, GL, read-back, overlay.
void BM_RenderFrame(benchmark::State& state) {
  const snapshot::Snapshot& s = big_scene();
  const RenderStyle style = style_of(static_cast<int>(state.range(0)), static_cast<WakeStyle>(state.range(1)));
  const Camera cam = frame_camera(CameraOptions{}, scene_bounds(s), framing_aspect(style));
  const FrameAnnotation annotation{"bench_wing", {"t = 3.000 s   step 667", "wing.CL = 0.4321"}};
  for (auto _ : state) benchmark::DoNotOptimize(renderer().render(s, cam, style, {}, annotation));
  report_counts(state);
  state.SetLabel("msaa " + std::to_string(state.range(0)) + ", wake " + to_string(style.wake));
}
BENCHMARK(BM_RenderFrame)
    ->Args({4, static_cast<int>(WakeStyle::Surface)})
    ->Args({0, static_cast<int>(WakeStyle::Surface)})
    ->Args({4, static_cast<int>(WakeStyle::Filaments)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

/// The CPU part alone: triangles, crease normals, colours and the far-to-near wake sort.
void BM_BuildMeshes(benchmark::State& state) {
  const snapshot::Snapshot& s = big_scene();
  const Camera cam = frame_camera(CameraOptions{}, scene_bounds(s), 16.0 / 9.0);
  MeshStyle body;
  body.values = s.cp;
  body.range = field_range(s, Field::Cp, snapshot::PanelKind::Body);
  MeshStyle wake;
  wake.values = s.mu;
  wake.range = field_range(s, Field::Mu, snapshot::PanelKind::Wake);
  wake.alpha = 0.55f;
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector3d forward = (cam.target - cam.eye).normalized();
  for (auto _ : state) {
    benchmark::DoNotOptimize(build_mesh(s, snapshot::PanelKind::Body, body, cam.target, nan, forward));
    benchmark::DoNotOptimize(build_mesh(s, snapshot::PanelKind::Wake, wake, cam.target, cam.eye, forward));
  }
  report_counts(state);
}
BENCHMARK(BM_BuildMeshes)->Unit(benchmark::kMillisecond)->UseRealTime();

/// PNG encoding of one 1280x720 frame (zlib level 3, as frames are written).
void BM_EncodePng(benchmark::State& state) {
  const snapshot::Snapshot& s = big_scene();
  const RenderStyle style = style_of(4, WakeStyle::Surface);
  const Image image =
      renderer().render(s, frame_camera(CameraOptions{}, scene_bounds(s), framing_aspect(style)), style);
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(image));
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  // Pinned like the tests so figures are comparable; override by setting LP_NUM_THREADS.
  setenv("LP_NUM_THREADS", "2", 0);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
