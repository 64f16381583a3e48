// How each engine's frame time grows: with the volume (Marschner-Lobb n^3, n = 32 ... 256, at
// 512^2) and with the image (128^2 ... 1024^2 at 128^3); 2 threads, front view, the scenes of
// bench/scenes.hpp (ML empty below 0.7). bench/scaling_plot.py fits the exponents and
// draws docs/img/scaling_*.svg from this benchmark's JSON.
//   build-bench/bench/scaling_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only
#include "bench/scenes.hpp"
#include "render/render.hpp"

namespace dvrdiff::bench {
namespace {

void ml_frame(benchmark::State& state) {
  const auto variant = EngineVariant(state.range(0));
  const int n = int(state.range(1)), size = int(state.range(2));
  const Volume& volume = marschner_lobb(n);
  const Spec spec = ml_spec(variant_spec(variant), size);
  RenderOptions options;
  options.threads = 2;
  double samples = 0;
  for (auto _ : state) {
    const Frame f = render(spec, volume, options);
    samples = double(f.stats.samples);
  }
  state.counters["samples"] = samples;  // ray samples, or splats (non-empty voxels)
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(name_of(variant)) + ", 2 threads, frames/s");
}

constexpr EngineVariant kScaled[] = {EngineVariant::RaycastReg, EngineVariant::RaycastCf, EngineVariant::SplatEvery,
                                     EngineVariant::SplatSheets, EngineVariant::CoherentProjection};

void volume_sizes(benchmark::internal::Benchmark* b) {
  for (EngineVariant v : kScaled)
    for (int n : {32, 64, 128, 256}) b->Args({int(v), n, 512});
}
void image_sizes(benchmark::internal::Benchmark* b) {
  for (EngineVariant v : kScaled)
    for (int size : {128, 256, 512, 1024}) b->Args({int(v), 128, size});
}
BENCHMARK(ml_frame)->Name("volume_size")->ArgNames({"engine", "n", "size"})->Apply(volume_sizes)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(ml_frame)->Name("image_size")->ArgNames({"engine", "n", "size"})->Apply(image_sizes)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace dvrdiff::bench

int main(int argc, char** argv) {
  dvrdiff::bench::add_context();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
