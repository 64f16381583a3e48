// The object-order engine on brainsmall (VolPack's example, 128 x 128 x 84): coherent
// projection (polygons/s: the non-empty cells' polygons) and Gaussian splatting (splats/s:
// the non-empty voxels), at 256^2 and 512^2, 1 and 2 threads, front and oblique views; a
// 256^3 Marschner-Lobb at 512^2 in both visibility orders; and brainsmall's frame time
// against its number of non-empty voxels (the opacity threshold moved from 20 to 100).
//   build-bench/bench/splat_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <filesystem>
#include <thread>

#include "bench/scenes.hpp"
#include "specs/presets.hpp"
#include "data/volume_file.hpp"
#include "splat/coherent_projection.hpp"
#include "splat/splat.hpp"

namespace dvrdiff {
namespace {

using bench::brain;

// The ray caster's benchmark opacity function (VolPack's brain example), white, unlit; the
// view of render_bench: the window of the longest axis, "oblique" = rx 20, ry 30.
Spec brain_spec(const char* preset, int size, bool oblique) {
  Spec s = preset_spec(preset);
  s.classification.opacity = {{0, 0}, {40, 0}, {100, 0.05}, {255, 0.2}};
  s.classification.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  if (s.classification.color_domain == ColorDomain::Associative)
    s.classification.color = {{0, 0, 0, 0}, {40, 0, 0, 0}, {100, 0.05, 0.05, 0.05}, {255, 0.2, 0.2, 0.2}};
  s.image.width = s.image.height = size;
  s.view.parallel_extent = 128.0 / 127.0;
  if (oblique) {
    s.view.eye = {0.5 - 2.0 * 0.469846, 0.5 + 2.0 * 0.342020, 0.5 + 2.0 * 0.813798};
    s.view.up = {0.171010, 0.939693, -0.296198};
  }
  return s;
}

void coherent_projection(benchmark::State& state) {
  if (!brain()) {
    state.SkipWithError("brainsmall.den is not installed (libvolpack1-dev)");
    return;
  }
  const Spec spec = brain_spec("coherent-projection", int(state.range(0)), state.range(1) != 0);
  RenderOptions options;
  options.threads = int(state.range(2));
  splat::ProjectionCounts counts;
  double polygons = 0;
  for (auto _ : state) {
    const Frame f = splat::render_coherent_projection(spec, *brain(), options, &counts);
    polygons += double(counts.polygons);
    state.counters["intervals"] = double(f.stats.intervals_composited);
  }
  state.counters["cells"] = double(counts.cells);
  state.counters["polygons"] = double(counts.polygons);
  state.SetItemsProcessed(int64_t(polygons));
  state.SetLabel(std::string(state.range(1) ? "oblique" : "front") + ", " + std::to_string(state.range(2)) +
                 " threads, polygons/s");
}
BENCHMARK(coherent_projection)
    ->ArgNames({"size", "oblique", "threads"})
    ->ArgsProduct({{256, 512}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Gaussian splatting: composite every splat (sheets 0) or sheet buffers (sheets 1).
void gaussian_splatting(benchmark::State& state) {
  if (!brain()) {
    state.SkipWithError("brainsmall.den is not installed (libvolpack1-dev)");
    return;
  }
  Spec spec = brain_spec("splatting", int(state.range(0)), state.range(1) != 0);
  spec.reconstruction.footprint.sheet_buffer = state.range(3) != 0;
  RenderOptions options;
  options.threads = int(state.range(2));
  double splats = 0, last = 0;
  for (auto _ : state) {
    const Frame f = splat::render(spec, *brain(), options);
    splats += double(f.stats.samples);
    last = double(f.stats.samples);
    state.counters["composited"] = double(f.stats.intervals_composited);  // splat or sheet pixels
  }
  state.counters["splats"] = last;
  state.SetItemsProcessed(int64_t(splats));
  state.SetLabel(std::string(state.range(1) ? "oblique" : "front") + (state.range(3) ? ", sheet buffers" : "") +
                 ", " + std::to_string(state.range(2)) + " threads, splats/s");
}
BENCHMARK(gaussian_splatting)
    ->ArgNames({"size", "oblique", "threads", "sheets"})
    ->ArgsProduct({{256, 512}, {0, 1}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A 256^3 Marschner-Lobb (bench/scenes.hpp: empty below 0.7) at 512^2, front to back and
// back to front, both with termination 1 so that only the order differs.
void ml256_order(benchmark::State& state) {
  const auto variant = bench::EngineVariant(state.range(0));
  const bool bf = state.range(1) != 0;
  Spec spec = bench::variant_spec(variant);
  spec.color_lighting.direction = bf ? CompositingDirection::BackToFront : CompositingDirection::FrontToBack;
  spec.reconstruction.termination = 1.0;
  spec = bench::ml_spec(spec, 512);
  const Volume& volume = bench::marschner_lobb(256);
  RenderOptions options;
  options.threads = int(state.range(2));
  const bool cells = variant == bench::EngineVariant::CoherentProjection;
  double items = 0, last = 0;
  for (auto _ : state) {
    splat::ProjectionCounts counts;
    const Frame f = cells ? splat::render_coherent_projection(spec, volume, options, &counts)
                          : splat::render(spec, volume, options);
    last = cells ? double(counts.polygons) : double(f.stats.samples);
    items += last;
  }
  state.counters[cells ? "polygons" : "splats"] = last;
  state.SetItemsProcessed(int64_t(items));
  state.SetLabel(std::string(bench::name_of(variant)) + (bf ? ", BF, " : ", FB, ") +
                 std::to_string(state.range(2)) + (cells ? " threads, polygons/s" : " threads, splats/s"));
}
BENCHMARK(ml256_order)
    ->ArgNames({"engine", "bf", "threads"})
    ->ArgsProduct({{int(bench::EngineVariant::SplatEvery), int(bench::EngineVariant::SplatSheets),
                    int(bench::EngineVariant::CoherentProjection)},
                   {0, 1},
                   {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// brainsmall at 512^2, 2 threads, front view, opacity 0 up to the threshold t and from
// 0.05 (t + 1) to 0.2 (255) above it: the non-empty voxels (and cells) fall from 274 k
// (t = 20) to 12 k (t = 100).
void brain_nonempty(benchmark::State& state) {
  if (!brain()) {
    state.SkipWithError("brainsmall.den is not installed (libvolpack1-dev)");
    return;
  }
  const auto variant = bench::EngineVariant(state.range(0));
  const double t = double(state.range(1));
  Spec spec = bench::brain_spec(bench::variant_spec(variant), 512, false);
  bench::set_transfer(spec, {{0, 0}, {t, 0}, {t + 1, 0.05}, {255, 0.2}});
  validate(spec);
  RenderOptions options;
  options.threads = 2;
  const bool cells = variant == bench::EngineVariant::CoherentProjection;
  double items = 0, last = 0;
  splat::ProjectionCounts counts;
  for (auto _ : state) {
    const Frame f = cells ? splat::render_coherent_projection(spec, *brain(), options, &counts)
                          : splat::render(spec, *brain(), options);
    last = cells ? double(counts.cells) : double(f.stats.samples);
    items += last;
  }
  state.counters["nonempty"] = last;  // voxels (splats) or cells
  if (cells) state.counters["polygons"] = double(counts.polygons);
  state.SetItemsProcessed(int64_t(items));
  state.SetLabel(std::string(bench::name_of(variant)) + ", threshold " + std::to_string(int(t)) +
                 (cells ? ", 2 threads, non-empty cells/s" : ", 2 threads, splats/s"));
}
BENCHMARK(brain_nonempty)
    ->ArgNames({"engine", "threshold"})
    ->ArgsProduct({{int(bench::EngineVariant::SplatEvery), int(bench::EngineVariant::SplatSheets),
                    int(bench::EngineVariant::CoherentProjection)},
                   {20, 40, 60, 80, 100}})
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
