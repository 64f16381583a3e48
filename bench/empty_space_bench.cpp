// Empty-space bounds: rays per second of EmptySpaceBounds::intervals() for each Embree
// method and box merge, on a 128x128x84 grid of macrocells of 8 cells (16x16x11) with
// random, sparse and clustered (spherical shell) occupancy, and the shell on a grid 4x
// larger per axis (512x512x336, 64x64x42 macrocells); one thread. The baseline is a
// 3-D DDA (Amanatides & Woo) over the macrocell grid, measured in the same run.
// Results: docs/empty-space.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <thread>

#include "raycast/empty_space.hpp"

namespace dvrdiff::raycast {
namespace {

constexpr Dims kDims{128, 128, 84};
constexpr int kSize = 8;
constexpr int kRays = 1 << 16;

enum Occupancy { Random50 = 0, Sparse5 = 1, Shell = 2, LargeShell = 3 };
const char* const kOccupancyNames[] = {"random50", "sparse5", "shell", "shell512"};

int scale_of(int kind) { return kind == LargeShell ? 4 : 1; }

MacrocellGrid grid(int kind) {
  const int scale = scale_of(kind);
  MacrocellGrid g;
  for (int a = 0; a < 3; ++a) g.volume_dims[a] = (kDims[a] - 1) * scale + 1;
  g.options.size = kSize;
  for (int a = 0; a < 3; ++a) g.count[a] = (g.volume_dims[a] - 1 + kSize - 1) / kSize;
  const auto n = static_cast<std::size_t>(g.count[0] * g.count[1] * g.count[2]);
  g.lo.assign(n, 0.0f);
  g.hi.assign(n, 0.0f);
  return g;
}

std::vector<std::uint8_t> occupancy_of(const MacrocellGrid& g, int kind) {
  std::mt19937_64 rng(42);
  std::bernoulli_distribution half(0.5), sparse(0.05);
  std::vector<std::uint8_t> occ(g.cell_count(), 0);
  for (std::int64_t k = 0; k < g.count[2]; ++k)
    for (std::int64_t j = 0; j < g.count[1]; ++j)
      for (std::int64_t i = 0; i < g.count[0]; ++i) {
        std::uint8_t o = 0;
        if (kind == Random50) o = half(rng);
        if (kind == Sparse5) o = sparse(rng);
        if (kind == Shell || kind == LargeShell) {  // macrocells meeting a sphere
          const Box b = g.box(i, j, k);
          double near = 0, far = 0;
          for (int a = 0; a < 3; ++a) {
            const double c = 0.5 * double(g.volume_dims[a] - 1);
            const double lo = b.lo[a] - c, hi = b.hi[a] - c;
            const double n = lo > 0 ? lo : hi < 0 ? -hi : 0.0;
            const double f = std::max(std::abs(lo), std::abs(hi));
            near += n * n;
            far += f * f;
          }
          const double r = 0.4 * double(g.volume_dims[2]);
          o = std::sqrt(near) <= r && r <= std::sqrt(far);
        }
        occ[g.index(i, j, k)] = o;
      }
  return occ;
}

// Parallel-projection rays from random directions, spread over the volume's silhouette.
std::vector<Ray> rays(double scale) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 centre{63.5 * scale, 63.5 * scale, 41.5 * scale};
  const double radius = 0.5 * scale * std::sqrt(127.0 * 127.0 * 2 + 83.0 * 83.0);
  std::vector<Ray> out;
  while (out.size() < kRays) {
    Vec3 d{normal(rng), normal(rng), normal(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& x : d) x /= len;
    // Two vectors perpendicular to d.
    Vec3 a = std::abs(d[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 e1{d[1] * a[2] - d[2] * a[1], d[2] * a[0] - d[0] * a[2], d[0] * a[1] - d[1] * a[0]};
    const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    const Vec3 u1{e1[0] / l1, e1[1] / l1, e1[2] / l1};
    const Vec3 u2{d[1] * u1[2] - d[2] * u1[1], d[2] * u1[0] - d[0] * u1[2],
                  d[0] * u1[1] - d[1] * u1[0]};
    const double s = u(rng) * radius, t = u(rng) * radius;
    Ray r;
    for (int k = 0; k < 3; ++k)
      r.origin[k] = centre[k] - 2.0 * radius * d[k] + s * u1[k] + t * u2[k];
    r.direction = d;
    out.push_back(r);
  }
  return out;
}

const std::vector<Ray>& shared_rays(int kind) {
  static const std::vector<Ray> small = rays(1.0), large = rays(4.0);
  return scale_of(kind) == 1 ? small : large;
}

void context(benchmark::State& state, const EmptySpaceBounds* esb) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["threads"] = 1;
  if (esb) state.counters["boxes"] = static_cast<double>(esb->boxes().size());
}

void BM_Intervals(benchmark::State& state) {
  const auto method = static_cast<EmptySpaceMethod>(state.range(0));
  const auto merge = static_cast<BoxMerge>(state.range(1));
  const int kind = static_cast<int>(state.range(2));
  const MacrocellGrid g = grid(kind);
  const auto occ = occupancy_of(g, kind);
  const EmptySpaceBounds esb(g, occ, {.method = method, .merge = merge});
  const auto& rs = shared_rays(kind);
  std::vector<Interval> out;
  out.reserve(256);
  std::size_t i = 0, intervals = 0;
  for (auto _ : state) {
    esb.intervals(rs[i], 0.0, std::numeric_limits<double>::infinity(), out);
    intervals += out.size();
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % rs.size();
  }
  context(state, &esb);
  state.counters["intervals/ray"] = double(intervals) / double(state.iterations());
  state.SetLabel(std::string(enum_name<EmptySpaceMethod>(kEmptySpaceMethods, method)) + "/" +
                 std::string(enum_name<BoxMerge>(kBoxMerges, merge)) + "/" +
                 kOccupancyNames[state.range(2)]);
}

// The baseline: march the macrocell grid cell by cell (docs/formulas.md §11, with macrocells
// for cells) and join runs of occupied macrocells. Not part of the library: it has no
// epsilon and no tie rules, it is here only for the speed ratio.
void dda(const MacrocellGrid& g, const std::vector<std::uint8_t>& occ, const Ray& r,
         std::vector<Interval>& out) {
  out.clear();
  const Box dom = g.domain();
  double t_in, t_out;
  if (!slab_interval(dom, r.origin, r.direction, t_in, t_out) || t_out < 0) return;
  t_in = std::max(t_in, 0.0);
  std::array<std::int64_t, 3> c, step;
  std::array<double, 3> t_max;
  for (int a = 0; a < 3; ++a) {
    const double p = r.origin[a] + t_in * r.direction[a];
    c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(p / kSize)), 0,
                                    g.count[a] - 1);
    step[a] = r.direction[a] > 0 ? 1 : r.direction[a] < 0 ? -1 : 0;
    const double plane = double((c[a] + (step[a] > 0)) * kSize);
    t_max[a] =
        step[a] ? (plane - r.origin[a]) / r.direction[a] : std::numeric_limits<double>::infinity();
  }
  double t = t_in;
  bool open = false;
  for (;;) {
    const double t_next = std::min({t_max[0], t_max[1], t_max[2], t_out});
    const bool o = occ[g.index(c[0], c[1], c[2])] != 0;
    if (o && !open) out.push_back({t, t_next});
    if (o) out.back().t1 = t_next;
    open = o;
    if (t_next >= t_out) return;
    for (int a = 0; a < 3; ++a)
      if (t_max[a] == t_next) {
        c[a] += step[a];
        if (c[a] < 0 || c[a] >= g.count[a]) return;
        t_max[a] = (double((c[a] + (step[a] > 0)) * kSize) - r.origin[a]) / r.direction[a];
      }
    t = t_next;
  }
}

void BM_MacrocellDda(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const MacrocellGrid g = grid(kind);
  const auto occ = occupancy_of(g, kind);
  const auto& rs = shared_rays(kind);
  std::vector<Interval> out;
  out.reserve(256);
  std::size_t i = 0;
  for (auto _ : state) {
    dda(g, occ, rs[i], out);
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % rs.size();
  }
  context(state, nullptr);
  state.SetLabel(std::string("dda/") + kOccupancyNames[state.range(0)]);
}

void BM_Build(benchmark::State& state) {
  const auto method = static_cast<EmptySpaceMethod>(state.range(0));
  const auto merge = static_cast<BoxMerge>(state.range(1));
  const MacrocellGrid g = grid(Random50);
  const auto occ = occupancy_of(g, Random50);
  for (auto _ : state) {
    EmptySpaceBounds esb(g, occ, {.method = method, .merge = merge});
    benchmark::DoNotOptimize(esb.boxes().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(std::string(enum_name<EmptySpaceMethod>(kEmptySpaceMethods, method)) + "/" +
                 std::string(enum_name<BoxMerge>(kBoxMerges, merge)) + "/random50");
}

// Building the ranges of a 128x128x84 volume (trilinear, 8-cell macrocells).
void BM_BuildMacrocells(benchmark::State& state) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> value(0.0f, 255.0f);
  std::vector<float> values(static_cast<std::size_t>(kDims[0] * kDims[1] * kDims[2]));
  for (float& v : values) v = value(rng);
  const Volume volume(kDims, std::move(values));
  for (auto _ : state) {
    const MacrocellGrid g = build_macrocells(
        volume, {.size = kSize, .kernel_radius = 1.0, .kernel_zero_at_radius = true});
    benchmark::DoNotOptimize(g.lo.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kDims[0] * kDims[1] *
                          kDims[2]);
  state.SetLabel("voxels/s, TBB threads");
}

void intervals_args(benchmark::internal::Benchmark* b) {
  for (int occ : {Random50, Sparse5, Shell, LargeShell})
    for (int method : {0, 1})
      for (int merge : {0, 1, 2}) b->Args({method, merge, occ});
}

BENCHMARK(BM_Intervals)->Apply(intervals_args);
BENCHMARK(BM_MacrocellDda)->Arg(Random50)->Arg(Sparse5)->Arg(Shell)->Arg(LargeShell);
BENCHMARK(BM_BuildMacrocells)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Build)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(
    benchmark::kMillisecond);

}  // namespace
}  // namespace dvrdiff::raycast

int main(int argc, char** argv) {
  benchmark::AddCustomContext("intervals() threads", "1");
  benchmark::AddCustomContext("hardware threads",
                              std::to_string(std::thread::hardware_concurrency()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
