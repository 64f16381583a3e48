// Coherent projection (Wilhelms & Van Gelder, SIGGRAPH 1991) in software: every cell, in
// visibility order, is split into front/back-face polygons (footprints/cell_projection),
// each polygon is cut into a fan of triangles and scan-converted with a watertight rule
// (pixel centres, top-left ties), and the front and back depth and scalar are interpolated
// across it (Gouraud, as the polygons were shaded in hardware). Each covered pixel gets
// one interval: the two scalars classified, then composited as the spec's colour rules say
// (the coherent-projection preset: AVERAGING, INTEG over the thickness, Eq. 3, BF).
#include "splat/coherent_projection.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/classify.hpp"
#include "core/composite.hpp"
#include "core/plan.hpp"
#include "footprints/cell_projection.hpp"
#include "splat/visibility.hpp"

namespace dvrdiff::splat {
namespace {

constexpr int kTile = 16;

struct Interp {
  double t_front, t_back, s_front, s_back;
};

// Whether the pixel centre on an edge belongs to the triangle: exactly one of the two
// triangles sharing the edge (with opposite directions) takes it.
bool owns_tie(double dx, double dy) noexcept { return dy > 0 || (dy == 0 && dx < 0); }

struct PixelState {
  std::vector<Contribution> stack;  // BF: contributions front to back
  std::vector<SampleRecord> records;
  double r = 0, g = 0, b = 0, a = 0;
};

class Projector {
 public:
  Projector(const Spec& spec, const Volume& volume, const RenderOptions& options)
      : spec_(spec), volume_(volume), options_(options), plan_(make_plan(spec, options)),
        camera_(spec.view, grid_box(volume), spec.image.width, spec.image.height),
        classifier_(spec) {
    if (spec.pipeline_order != PipelineOrder::Data)
      throw Error(ErrorKind::Spec, "pipeline_order: " +
                                       std::string(enum_name<PipelineOrder>(kPipelineOrders, spec.pipeline_order)) +
                                       " (expected DATA for coherent projection in this version)");
    if (plan_.gradients)
      throw Error(ErrorKind::Spec,
                  "color_lighting.lighting / classification.surface: coherent projection in this "
                  "version has no gradients (expected no lighting and no ISO/RB classification)");
    if (spec.optical_model == OpticalModel::Mip)
      throw Error(ErrorKind::Spec, "optical_model: mip (expected a compositing model for coherent projection)");
    unit_ = INFINITY;
    for (int a = 0; a < 3; ++a)
      for (std::int64_t i = 0; i + 1 < volume.dims()[a]; ++i)
        unit_ = std::min(unit_, volume.coordinate(a, i + 1) - volume.coordinate(a, i));
    if (!std::isfinite(unit_)) unit_ = 1.0;
    rule_ = IntervalRule::from(spec, classifier_.output_associated(), unit_);
    back_to_front_ = spec.color_lighting.direction == CompositingDirection::BackToFront;
    need_zero_color_ = plan_.empty_space_needs_zero_color;
  }

  Frame render() {
    const auto start = std::chrono::steady_clock::now();
    const int w = spec_.image.width, h = spec_.image.height;
    const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
    bin_cells(tiles_x, tiles_y);
    Frame frame;
    frame.image = Image(w, h);
    std::vector<FrameStats> stats(bins_.size());
    std::vector<std::vector<SampleRecord>> tile_records(bins_.size());
    std::vector<std::vector<std::uint32_t>> tile_counts(bins_.size());
    const int threads = options_.threads > 0 ? options_.threads
                                             : int(tbb::this_task_arena::max_concurrency());
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bins_.size(), 1), [&](const auto& range) {
        for (std::size_t t = range.begin(); t != range.end(); ++t)
          render_tile(int(t % std::size_t(tiles_x)), int(t / std::size_t(tiles_x)), frame.image,
                      tile_records[t], tile_counts[t], stats[t]);
      });
    });
    frame.stats.threads = threads;
    for (const FrameStats& s : stats) frame.stats.add_counters(s);
    frame.stats.rays = std::uint64_t(w) * std::uint64_t(h);
    if (options_.records) frame.records = SampleRecords::from_tiles(w, h, kTile, tile_records, tile_counts);
    frame.stats.render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return frame;
  }

 private:
  Box cell_box(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return {{volume_.coordinate(0, i), volume_.coordinate(1, j), volume_.coordinate(2, k)},
            {volume_.coordinate(0, i + 1), volume_.coordinate(1, j + 1), volume_.coordinate(2, k + 1)}};
  }
  std::array<float, 8> corners(std::int64_t i, std::int64_t j, std::int64_t k) const {
    std::array<float, 8> c;
    for (int m = 0; m < 8; ++m) c[std::size_t(m)] = volume_.at(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1));
    return c;
  }

  // Cells in visibility order, binned to the tiles their projected corners reach.
  void bin_cells(int tiles_x, int tiles_y) {
    bins_.assign(std::size_t(tiles_x) * std::size_t(tiles_y), {});
    const AxisOrder order = cell_order(volume_, camera_);
    const Dims& n = volume_.dims();
    for (std::int64_t k : order[2])
      for (std::int64_t j : order[1])
        for (std::int64_t i : order[0]) {
          const auto c = corners(i, j, k);
          const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
          if (classifier_.transparent_on(*lo, *hi) && (!need_zero_color_ || classifier_.colorless_on(*lo, *hi)))
            continue;  // transparent over its whole corner range
          const Box box = cell_box(i, j, k);
          double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
          bool behind = false;
          for (int m = 0; m < 8; ++m) {
            const auto p = footprints::project_point(
                camera_, {m & 1 ? box.hi[0] : box.lo[0], m & 2 ? box.hi[1] : box.lo[1], m & 4 ? box.hi[2] : box.lo[2]});
            if (camera_.perspective() && !(p.depth > 0)) behind = true;
            x0 = std::min(x0, p.p.x), x1 = std::max(x1, p.p.x);
            y0 = std::min(y0, p.p.y), y1 = std::max(y1, p.p.y);
          }
          if (behind) continue;
          const int tx0 = std::max(0, int(std::floor((x0 - 0.5) / kTile)));
          const int ty0 = std::max(0, int(std::floor((y0 - 0.5) / kTile)));
          const int tx1 = std::min(tiles_x - 1, int(std::floor((x1 - 0.5) / kTile)));
          const int ty1 = std::min(tiles_y - 1, int(std::floor((y1 - 0.5) / kTile)));
          const std::int64_t id = i + (n[0] - 1) * (j + (n[1] - 1) * k);
          for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) bins_[std::size_t(ty) * std::size_t(tiles_x) + std::size_t(tx)].push_back(id);
        }
  }

  void render_tile(int tx, int ty, Image& image, std::vector<SampleRecord>& records,
                   std::vector<std::uint32_t>& counts, FrameStats& stats) const {
    const int w = spec_.image.width, h = spec_.image.height;
    const int x0 = tx * kTile, y0 = ty * kTile, x1 = std::min(x0 + kTile, w), y1 = std::min(y0 + kTile, h);
    const int tw = x1 - x0;
    std::vector<PixelState> px(std::size_t(tw) * std::size_t(y1 - y0));
    const Dims& n = volume_.dims();
    const std::size_t tile = std::size_t(ty) * std::size_t((w + kTile - 1) / kTile) + std::size_t(tx);
    for (std::int64_t id : bins_[tile]) {
      const std::int64_t i = id % (n[0] - 1), j = (id / (n[0] - 1)) % (n[1] - 1), k = id / ((n[0] - 1) * (n[1] - 1));
      const auto polygons = footprints::project_cell(camera_, cell_box(i, j, k), corners(i, j, k));
      for (const auto& poly : polygons) {
        const auto& v = poly.vertices;
        for (std::size_t q = 1; q + 1 < v.size(); ++q)
          rasterize(v[0], v[q], v[q + 1], x0, y0, x1, y1, tw, px, std::uint32_t(id), stats);
      }
    }
    std::size_t p = 0;
    counts.assign(px.size(), 0);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x, ++p) {
        PixelState& s = px[p];
        if (back_to_front_) {
          double r = 0, g = 0, b = 0, a = 0;
          for (auto it = s.stack.rbegin(); it != s.stack.rend(); ++it) {
            const double keep = 1.0 - it->alpha;
            r = it->r + keep * r, g = it->g + keep * g, b = it->b + keep * b, a = it->alpha + keep * a;
          }
          image.at(x, y) = {float(r), float(g), float(b), float(a)};
        } else {
          image.at(x, y) = {float(s.r), float(s.g), float(s.b), float(s.a)};
        }
        records.insert(records.end(), s.records.begin(), s.records.end());
        counts[p] = std::uint32_t(s.records.size());
      }
    stats.records += records.size();
  }

  void rasterize(const footprints::ProjectedVertex& a, const footprints::ProjectedVertex& b,
                 const footprints::ProjectedVertex& c, int x0, int y0, int x1, int y1, int tw,
                 std::vector<PixelState>& px, std::uint32_t source, FrameStats& stats) const {
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (!(area > 0)) return;  // polygons are counter-clockwise; degenerate fans contribute nothing
    const int bx0 = std::max(x0, int(std::ceil(std::min({a.x, b.x, c.x}) - 0.5)));
    const int bx1 = std::min(x1 - 1, int(std::floor(std::max({a.x, b.x, c.x}) - 0.5)));
    const int by0 = std::max(y0, int(std::ceil(std::min({a.y, b.y, c.y}) - 0.5)));
    const int by1 = std::min(y1 - 1, int(std::floor(std::max({a.y, b.y, c.y}) - 0.5)));
    const footprints::ProjectedVertex* v[3] = {&a, &b, &c};
    for (int y = by0; y <= by1; ++y)
      for (int x = bx0; x <= bx1; ++x) {
        const double cx = x + 0.5, cy = y + 0.5;
        double e[3];
        bool inside = true;
        for (int m = 0; m < 3 && inside; ++m) {
          const auto& p = *v[m];
          const auto& q = *v[(m + 1) % 3];
          const double dx = q.x - p.x, dy = q.y - p.y;
          e[m] = dx * (cy - p.y) - dy * (cx - p.x);  // > 0 inside (counter-clockwise)
          inside = e[m] > 0 || (e[m] == 0 && owns_tie(dx, dy));
        }
        if (!inside) continue;
        // Barycentric weights: e[m] belongs to the edge opposite vertex (m + 2) % 3.
        const double wa = e[1] / area, wb = e[2] / area, wc = e[0] / area;
        const Interp it{wa * a.t_front + wb * b.t_front + wc * c.t_front,
                        wa * a.t_back + wb * b.t_back + wc * c.t_back,
                        wa * a.s_front + wb * b.s_front + wc * c.s_front,
                        wa * a.s_back + wb * b.s_back + wc * c.s_back};
        composite(px[std::size_t(y - y0) * std::size_t(tw) + std::size_t(x - x0)], it, source, stats);
      }
  }

  void composite(PixelState& s, const Interp& it, std::uint32_t source, FrameStats& stats) const {
    const bool terminated = plan_.early_termination && s.a >= plan_.termination;
    if (terminated) return;  // culled: the pixel is already opaque enough
    const double t0 = std::max(it.t_front, 0.0), t1 = std::max(it.t_back, t0);
    const Material front = classifier_.classify(it.s_front, 0.0);
    const Material back = classifier_.classify(it.s_back, 0.0);
    ++stats.samples;
    Contribution c = rule_(front, back, t1 - t0);
    if (spec_.optical_model == OpticalModel::Absorption) c.r = c.g = c.b = 0;
    if (c.empty()) return;
    ++stats.intervals_composited;
    const double before = s.a;
    if (back_to_front_) {
      s.stack.push_back(c);
      s.a += (1 - s.a) * c.alpha;  // for the records' accumulated opacity
    } else if (spec_.optical_model == OpticalModel::Emission) {
      s.r += c.r, s.g += c.g, s.b += c.b;
      s.a += (1 - s.a) * c.alpha;
    } else {
      const double keep = 1 - s.a;
      s.r += keep * c.r, s.g += keep * c.g, s.b += keep * c.b, s.a += keep * c.alpha;
    }
    if (options_.records && before < plan_.records_alpha) {
      const float scalar = float(rule_.averaging ? 0.5 * (it.s_front + it.s_back) : it.s_front);
      s.records.push_back({float(t0), float(t1), scalar, float(c.r), float(c.g), float(c.b),
                           float(c.alpha), float(c.alpha_raw), float(s.a), source});
    }
  }

  const Spec& spec_;
  const Volume& volume_;
  const RenderOptions& options_;
  Plan plan_;
  Camera camera_;
  Classifier classifier_;
  IntervalRule rule_;
  double unit_ = 1.0;
  bool back_to_front_ = false, need_zero_color_ = false;
  std::vector<std::vector<std::int64_t>> bins_;
};

}  // namespace

Frame render_coherent_projection(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  for (int a = 0; a < 3; ++a)
    if (volume.dims()[a] < 2)
      throw Error(ErrorKind::Input, "coherent projection needs at least 2 samples per axis (dims " +
                                        std::to_string(volume.dims()[0]) + "x" + std::to_string(volume.dims()[1]) +
                                        "x" + std::to_string(volume.dims()[2]) + ")");
  Projector projector(spec, volume, options);
  return projector.render();
}

}  // namespace dvrdiff::splat
