// The per-item kernels of the renderers, one thread, items per second: value and gradient
// reconstruction (the ray caster's samples), footprint evaluation (the splats' pixels),
// cell decomposition into coherent-projection polygons, and interval compositing. The
// Embree interval queries of the empty-space bounds are in empty_space_bench.
//   build-bench/bench/kernels_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <thread>

#include "pipeline/camera.hpp"
#include "pipeline/composite.hpp"
#include "filters/reconstruct.hpp"
#include "data/generators.hpp"
#include "footprints/cell_projection.hpp"
#include "footprints/ewa.hpp"
#include "footprints/gaussian.hpp"
#include "footprints/table.hpp"

namespace dvrdiff {
namespace {

constexpr std::size_t kCount = 4096;  // inputs per benchmark, cycled (fits in L1/L2)

const Volume& ml64() {
  static const Volume v = data::marschner_lobb(64);
  return v;
}

std::vector<Vec3> positions() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(2.0, 61.0);
  std::vector<Vec3> p(kCount);
  for (auto& x : p) x = {u(rng), u(rng), u(rng)};
  return p;
}

// ---- reconstruction: samples/s -------------------------------------------------------------

void value_sample(benchmark::State& state, Kernel kernel) {
  const auto p = positions();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(reconstruct_value(ml64(), kernel, p[i++ & (kCount - 1)], Boundary::Clamp));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kernel.name + " value, samples/s");
}
BENCHMARK_CAPTURE(value_sample, trilinear, tent_kernel());
BENCHMARK_CAPTURE(value_sample, catmull_rom, catmull_rom_kernel());
BENCHMARK_CAPTURE(value_sample, bspline, bspline_kernel());
BENCHMARK_CAPTURE(value_sample, tmf_0_3_4, tmf_kernel(0, 3, 4));

void gradient_sample(benchmark::State& state, int method) {
  const auto p = positions();
  const Kernel d114 = tmf_kernel(1, 1, 4), cr = catmull_rom_kernel();
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3& x = p[i++ & (kCount - 1)];
    switch (method) {
      case 0: benchmark::DoNotOptimize(centdiff_gradient_trilinear(ml64(), x, 0.5, Boundary::Clamp)); break;
      case 1: benchmark::DoNotOptimize(interdiff_gradient(ml64(), x, Boundary::Clamp)); break;
      default: benchmark::DoNotOptimize(reconstruct_gradient(ml64(), d114, cr, x, Boundary::Clamp)); break;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(method == 0   ? "CENTDIFF+trilinear, samples/s"
                 : method == 1 ? "INTERDIFF, samples/s"
                               : "tmf:1,1,4 x catmull-rom, samples/s");
}
BENCHMARK_CAPTURE(gradient_sample, centdiff, 0);
BENCHMARK_CAPTURE(gradient_sample, interdiff, 1);
BENCHMARK_CAPTURE(gradient_sample, tmf_1_1_4, 2);

// ---- footprints: evaluations/s at random offsets inside the radius ---------------------------

std::vector<footprints::Vec2> offsets(double radius) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-radius, radius);
  std::vector<footprints::Vec2> q(kCount);
  for (auto& x : q) x = {u(rng), u(rng)};
  return q;
}

template <class Footprint>
void run_footprint(benchmark::State& state, const Footprint& f, double radius, const char* label) {
  const auto q = offsets(radius);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f(q[i++ & (kCount - 1)]));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(label);
}

void footprint_gaussian_analytic(benchmark::State& state) {
  const footprints::Gaussian g;  // sigma 0.7, radius 2: the splatting preset's
  run_footprint(state, [&](const footprints::Vec2& q) { return g.footprint_r2(q[0] * q[0] + q[1] * q[1]); },
                g.radius, "truncated Gaussian, erf closed form, evaluations/s");
}
BENCHMARK(footprint_gaussian_analytic);

void footprint_radial_table(benchmark::State& state) {
  const footprints::Gaussian g;
  const footprints::RadialTable table([&](double r) { return g.footprint(r); }, g.radius, 256);
  run_footprint(state, table, g.radius, "radial table (256, by r^2), lookups/s");
}
BENCHMARK(footprint_radial_table);

void footprint_table_2d(benchmark::State& state) {
  const footprints::Gaussian g;
  const footprints::Table2D table([&](const footprints::Vec2& q) { return g.footprint(std::hypot(q[0], q[1])); },
                                  g.radius, 64);
  run_footprint(state, table, g.radius, "2-D table (64^2, bilinear), lookups/s");
}
BENCHMARK(footprint_table_2d);

void footprint_ewa_conic(benchmark::State& state) {
  const footprints::Mat2 v{{{4.0, 1.2}, {1.2, 2.5}}};  // pixels^2, an oblique splat
  const footprints::EwaEllipse e = footprints::ewa_ellipse(v);
  run_footprint(state, e, e.radius, "EWA ellipse, conic + exp, evaluations/s");
}
BENCHMARK(footprint_ewa_conic);

// ---- coherent projection: cells decomposed into polygons/s -----------------------------------
// footprints::project_cell, the general decomposition (perspective views and the non-template
// cells use it per cell; parallel regular grids project one template cell per frame). The
// scan conversion of the polygons is internal to splat/coherent_projection.cpp and timed in
// splat_bench's frames.

void project_cell(benchmark::State& state) {
  const bool oblique = state.range(0) != 0;
  ViewSpec view;
  if (oblique) {
    view.eye = {0.5 - 2.0 * 0.469846, 0.5 + 2.0 * 0.342020, 0.5 + 2.0 * 0.813798};
    view.up = {0.171010, 0.939693, -0.296198};
  }
  const Box box{{0, 0, 0}, {127, 127, 83}};
  const Camera camera(view, box, 512, 512);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> ci(0, 126), ck(0, 82);
  std::uniform_real_distribution<float> s(0.0f, 255.0f);
  struct Input {
    Box cell;
    std::array<float, 8> corners;
  };
  std::vector<Input> in(1024);
  for (auto& c : in) {
    const double i = ci(rng), j = ci(rng), k = ck(rng);
    c.cell = {{i, j, k}, {i + 1, j + 1, k + 1}};
    for (float& x : c.corners) x = s(rng);
  }
  std::size_t n = 0, polygons = 0;
  for (auto _ : state) {
    const Input& c = in[n++ & 1023];
    const auto p = footprints::project_cell(camera, c.cell, c.corners);
    polygons += p.size();
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["polygons_per_cell"] = double(polygons) / double(std::max<std::size_t>(n, 1));
  state.counters["polygons/s"] = benchmark::Counter(double(polygons), benchmark::Counter::kIsRate);
  state.SetLabel(oblique ? "oblique (rx 20, ry 30), cells/s" : "front, cells/s");
}
BENCHMARK(project_cell)->ArgName("oblique")->Arg(0)->Arg(1);

// ---- compositing: intervals/s, front to back ------------------------------------------------

template <class T, bool Quantize>
void composite(benchmark::State& state, ColorIntegration integration) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 0.05f);
  std::uniform_real_distribution<double> len(0.2, 1.8);
  std::vector<Material> m(kCount);
  std::vector<double> lengths(kCount);
  for (std::size_t i = 0; i < kCount; ++i) {
    const float a = u(rng);
    m[i] = {a, a, a, a};
    lengths[i] = len(rng);
  }
  IntervalRule rule;
  rule.integration = integration;
  rule.averaging = true;
  rule.correction = OpacityCorrection::Power;
  FrontToBack<T, Quantize> acc;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kCount - 1);
    acc.add(rule(m[k], m[(k + 1) & (kCount - 1)], lengths[k]));
    if (k == 0) acc = {};  // keep the accumulator away from saturation
    benchmark::DoNotOptimize(acc.a);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(integration == ColorIntegration::Integrated ? "INTEG" : "DISC") +
                 ", AVERAGING, power correction, intervals/s");
}
void (*const composite_float32)(benchmark::State&, ColorIntegration) = composite<float, false>;
void (*const composite_float64)(benchmark::State&, ColorIntegration) = composite<double, false>;
void (*const composite_uint8)(benchmark::State&, ColorIntegration) = composite<float, true>;
BENCHMARK_CAPTURE(composite_float32, INTEG, ColorIntegration::Integrated);
BENCHMARK_CAPTURE(composite_float64, INTEG, ColorIntegration::Integrated);
BENCHMARK_CAPTURE(composite_uint8, INTEG, ColorIntegration::Integrated);
BENCHMARK_CAPTURE(composite_float32, DISC, ColorIntegration::Discrete);
BENCHMARK_CAPTURE(composite_float64, DISC, ColorIntegration::Discrete);
BENCHMARK_CAPTURE(composite_uint8, DISC, ColorIntegration::Discrete);

}  // namespace
}  // namespace dvrdiff

int main(int argc, char** argv) {
  benchmark::AddCustomContext("hardware_threads", std::to_string(std::thread::hardware_concurrency()));
  benchmark::AddCustomContext("threads", "1");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
