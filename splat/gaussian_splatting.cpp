// Gaussian splatting (Westover 1990; Laur & Hanrahan 1991), composite-every-splat variant:
// each voxel, in front-to-back visibility order, is classified and splatted with the
// footprint of its truncated Gaussian kernel (the exact line integral, tabulated by r^2 as
// reconstruction.footprint.table_size says). The footprint divided by the kernel's 3-D
// integral is the length of material the splat stands for at that pixel, so its opacity is
// corrected for that length as an interval's is: a constant field splats to the same
// opacity as a ray through it (up to the lattice ripple of the kernel).
#include "splat/gaussian_splatting.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>

#include "core/classify.hpp"
#include "core/composite.hpp"
#include "core/plan.hpp"
#include "footprints/cell_projection.hpp"
#include "footprints/gaussian.hpp"
#include "footprints/table.hpp"
#include "splat/visibility.hpp"

namespace dvrdiff::splat {
namespace {

constexpr int kTile = 16;

struct Splat {
  double x, y, t;      // screen centre (pixels) and depth of the voxel centre
  Material m;          // classified
  float scalar;
  std::uint32_t source;
};

struct Pixel {
  double r = 0, g = 0, b = 0, a = 0;
  std::vector<SampleRecord> records;
};

}  // namespace

Frame render_gaussian_splatting(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const FootprintSpec& fp = spec.reconstruction.footprint;
  if (spec.view.projection != Projection::Parallel)
    throw Error(ErrorKind::Spec, "view.projection: perspective (expected parallel for Gaussian splatting in this version)");
  if (fp.sheet_buffer)
    throw Error(ErrorKind::Spec, "reconstruction.footprint.sheet_buffer: true (sheet buffers are not in this version; expected false)");
  if (spec.pipeline_order != PipelineOrder::Data)
    throw Error(ErrorKind::Spec, "pipeline_order: expected DATA for Gaussian splatting (a voxel is classified as it is splatted)");
  const auto& sp = volume.spacing();
  if (volume.grid() != GridKind::Regular || sp[0] != sp[1] || sp[1] != sp[2])
    throw Error(ErrorKind::Spec, "scene.volume: Gaussian splatting in this version needs a regular grid with equal spacings");
  const Plan plan = make_plan(spec, options);
  if (plan.gradients)
    throw Error(ErrorKind::Spec, "color_lighting.lighting / classification.surface: Gaussian splatting in this version has no gradients");

  const int w = spec.image.width, h = spec.image.height;
  const Camera camera(spec.view, grid_box(volume), w, h);
  const Classifier classifier(spec);
  const double spacing = sp[0];
  const footprints::Gaussian kernel = footprints::gaussian(fp);
  const footprints::RadialTable table([&](double r) { return kernel.footprint(r); }, kernel.radius, fp.table_size);
  const double volume_integral = kernel.integral();
  // Pixels per world unit, from the projection of a unit step along the image's x axis.
  const auto p0 = footprints::project_point(camera, camera.eye());
  const auto p1 = footprints::project_point(
      camera, {camera.eye()[0] + camera.right()[0], camera.eye()[1] + camera.right()[1], camera.eye()[2] + camera.right()[2]});
  const double pixels_per_unit = std::hypot(p1.p.x - p0.p.x, p1.p.y - p0.p.y);
  const double radius_px = kernel.radius * spacing * pixels_per_unit;
  const IntervalRule rule = IntervalRule::from(spec, classifier.output_associated(), 1.0);
  const bool need_zero_color = plan.empty_space_needs_zero_color;

  // Classify the voxels in visibility order and bin the visible ones to tiles.
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  std::vector<std::vector<Splat>> bins(std::size_t(tiles_x) * std::size_t(tiles_y));
  const AxisOrder order = voxel_order(volume, camera);
  FrameStats frame_stats;
  for (std::int64_t k : order[2])
    for (std::int64_t j : order[1])
      for (std::int64_t i : order[0]) {
        const float f = volume.at(i, j, k);
        const Material m = classifier.classify(f, 0.0);
        if (m.a == 0 && (!need_zero_color || (m.r == 0 && m.g == 0 && m.b == 0))) continue;  // transparent
        ++frame_stats.samples;
        const auto p = footprints::project_point(camera, {volume.coordinate(0, i), volume.coordinate(1, j), volume.coordinate(2, k)});
        const Splat s{p.p.x, p.p.y, p.depth, m, f, static_cast<std::uint32_t>(volume.index(i, j, k))};
        const int tx0 = std::max(0, int(std::floor((s.x - radius_px - 0.5) / kTile)));
        const int ty0 = std::max(0, int(std::floor((s.y - radius_px - 0.5) / kTile)));
        const int tx1 = std::min(tiles_x - 1, int(std::floor((s.x + radius_px - 0.5) / kTile)));
        const int ty1 = std::min(tiles_y - 1, int(std::floor((s.y + radius_px - 0.5) / kTile)));
        for (int ty = ty0; ty <= ty1; ++ty)
          for (int tx = tx0; tx <= tx1; ++tx) bins[std::size_t(ty) * std::size_t(tiles_x) + std::size_t(tx)].push_back(s);
      }

  Frame frame;
  frame.image = Image(w, h);
  std::vector<std::vector<SampleRecord>> tile_records(bins.size());
  std::vector<std::vector<std::uint32_t>> tile_counts(bins.size());
  std::vector<FrameStats> stats(bins.size());
  const int threads = options.threads > 0 ? options.threads : int(tbb::this_task_arena::max_concurrency());
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bins.size(), 1), [&](const auto& range) {
      for (std::size_t t = range.begin(); t != range.end(); ++t) {
        const int x0 = int(t % std::size_t(tiles_x)) * kTile, y0 = int(t / std::size_t(tiles_x)) * kTile;
        const int x1 = std::min(x0 + kTile, w), y1 = std::min(y0 + kTile, h), tw = x1 - x0;
        std::vector<Pixel> px(std::size_t(tw) * std::size_t(y1 - y0));
        for (const Splat& s : bins[t]) {
          const int bx0 = std::max(x0, int(std::ceil(s.x - radius_px - 0.5)));
          const int bx1 = std::min(x1 - 1, int(std::floor(s.x + radius_px - 0.5)));
          const int by0 = std::max(y0, int(std::ceil(s.y - radius_px - 0.5)));
          const int by1 = std::min(y1 - 1, int(std::floor(s.y + radius_px - 0.5)));
          for (int y = by0; y <= by1; ++y)
            for (int x = bx0; x <= bx1; ++x) {
              Pixel& p = px[std::size_t(y - y0) * std::size_t(tw) + std::size_t(x - x0)];
              if (plan.early_termination && p.a >= plan.termination) continue;  // culled
              const double dx = (x + 0.5 - s.x) / (pixels_per_unit * spacing);
              const double dy = (y + 0.5 - s.y) / (pixels_per_unit * spacing);
              const double r2 = dx * dx + dy * dy;
              const double footprint = table.lookup_r2(r2);
              if (footprint <= 0) continue;
              // The length of material (voxel units) this splat stands for at the pixel.
              const double length = footprint / volume_integral;
              Contribution c = rule(s.m, s.m, length);
              if (c.empty()) continue;
              ++stats[t].intervals_composited;
              const double keep = 1.0 - p.a;
              p.r += keep * c.r, p.g += keep * c.g, p.b += keep * c.b;
              const double before = p.a;
              p.a += keep * c.alpha;
              if (options.records && before < plan.records_alpha) {
                const double half = std::sqrt(std::max(0.0, kernel.radius * kernel.radius - r2)) * spacing;
                p.records.push_back({float(s.t - half), float(s.t + half), s.scalar, float(c.r), float(c.g),
                                     float(c.b), float(c.alpha), float(c.alpha_raw), float(p.a), s.source});
              }
            }
        }
        tile_counts[t].assign(px.size(), 0);
        std::size_t q = 0;
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x, ++q) {
            const Pixel& p = px[q];
            frame.image.at(x, y) = {float(p.r), float(p.g), float(p.b), float(p.a)};
            tile_records[t].insert(tile_records[t].end(), p.records.begin(), p.records.end());
            tile_counts[t][q] = std::uint32_t(p.records.size());
            stats[t].records += p.records.size();
          }
      }
    });
  });
  for (const FrameStats& s : stats) frame_stats.add_counters(s);
  frame_stats.threads = threads;
  frame_stats.rays = std::uint64_t(w) * std::uint64_t(h);
  frame.stats = frame_stats;
  if (options.records) frame.records = SampleRecords::from_tiles(w, h, kTile, tile_records, tile_counts);
  frame.stats.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return frame;
}

}  // namespace dvrdiff::splat
