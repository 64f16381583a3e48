// Every engine's time per frame on brainsmall, front view, 256^2 and 512^2, 1 and 2 threads:
// the ray caster (REG), Gaussian splatting (every splat, sheet buffers), coherent projection
// and VolPack in-process (raw, classified; VolPack runs on one thread whatever the count).
// Wall clock per frame; the counter render_ms is the engine's own render time (for VolPack
// classified it leaves out the classification and run-length encoding, setup_ms).
//   build-bench/bench/engines_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include "bench/scenes.hpp"
#include "render/render.hpp"

namespace dvrdiff::bench {
namespace {

void brain_engine(benchmark::State& state) {
  const auto variant = EngineVariant(state.range(0));
  const bool volpack = variant == EngineVariant::VolpackRaw || variant == EngineVariant::VolpackClassified;
  if (!brain()) {
    state.SkipWithError("brainsmall.den is not installed (libvolpack1-dev)");
    return;
  }
  if (volpack && !volpack_available()) {
    state.SkipWithError("built without VolPack (libvolpack1-dev)");
    return;
  }
  const Spec spec = brain_spec(variant_spec(variant), int(state.range(1)), false);
  RenderOptions options;
  options.threads = int(state.range(2));
  double render_ms = 0, setup_ms = 0;
  for (auto _ : state) {
    const Frame f = render(spec, *brain(), options);
    render_ms += f.stats.render_ms;
    setup_ms += f.stats.setup_ms;
  }
  const double n = double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["render_ms"] = render_ms / n;
  state.counters["setup_ms"] = setup_ms / n;
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(name_of(variant)) + ", " + std::to_string(state.range(2)) +
                 (volpack ? " threads asked (VolPack uses 1)" : " threads") + ", frames/s");
}
BENCHMARK(brain_engine)
    ->ArgNames({"engine", "size", "threads"})
    ->ArgsProduct({{int(EngineVariant::RaycastReg), int(EngineVariant::SplatEvery), int(EngineVariant::SplatSheets),
                    int(EngineVariant::CoherentProjection), int(EngineVariant::VolpackRaw),
                    int(EngineVariant::VolpackClassified)},
                   {256, 512},
                   {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.2)
    ->UseRealTime();

}  // namespace
}  // namespace dvrdiff::bench

int main(int argc, char** argv) {
  dvrdiff::bench::add_context();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
