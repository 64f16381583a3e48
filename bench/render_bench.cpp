// Whole ray-cast frames of brainsmall (items: rays); the per-sample kernels are in
// kernels_bench. Read the ratios from one run (the machine is shared).
//   build-bench/bench/render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <filesystem>
#include <thread>

#include "specs/presets.hpp"
#include "data/volume_file.hpp"
#include "raycast/raycaster.hpp"

namespace dvrdiff {
namespace {

// The target spec of the ray caster: levoy-style, unlit, VolPack's opacity function.
Spec brain_spec(int size, bool oblique, bool empty_space) {
  Spec s = preset_spec("levoy");
  s.classification.surface.type = SurfaceType::None;
  s.classification.opacity = {{0, 0}, {40, 0}, {100, 0.05}, {255, 0.2}};
  s.classification.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  s.reconstruction.termination = 0.95;
  s.image.width = s.image.height = size;
  s.algorithm.empty_space_bounds = empty_space;
  // The peers' geometry: a window of the longest axis (128 voxels; our bbox edge is 127),
  // "oblique" = rx 20, ry 30 (eye direction and up of Rx(20) Ry(30)).
  s.view.parallel_extent = 128.0 / 127.0;
  if (oblique) {
    s.view.eye = {0.5 - 2.0 * 0.469846, 0.5 + 2.0 * 0.342020, 0.5 + 2.0 * 0.813798};
    s.view.up = {0.171010, 0.939693, -0.296198};
  }
  return s;
}

void brain_frame(benchmark::State& state) {
  static const char* path = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("brainsmall.den is not installed (libvolpack1-dev)");
    return;
  }
  FileParams file;
  file.path = path;
  static const Volume volume = data::read_volume(file);
  const Spec spec = brain_spec(int(state.range(0)), state.range(1) != 0, state.range(2) != 0);
  RenderOptions options;
  options.threads = int(state.range(3));
  double rays = 0;
  for (auto _ : state) {
    const Frame f = raycast::render(spec, volume, options);
    rays += double(f.stats.rays);
    state.counters["samples"] = double(f.stats.samples);
  }
  state.SetItemsProcessed(int64_t(rays));
  state.SetLabel(std::string(state.range(1) ? "oblique" : "axis") +
                 (state.range(2) ? ", empty-space bounds" : ", no bounds") + ", " +
                 std::to_string(state.range(3)) + " threads, rays/s");
}
BENCHMARK(brain_frame)
    ->ArgNames({"size", "oblique", "bounds", "threads"})
    ->ArgsProduct({{256, 512}, {0, 1}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace dvrdiff

int main(int argc, char** argv) {
  benchmark::AddCustomContext("hardware_threads", std::to_string(std::thread::hardware_concurrency()));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
