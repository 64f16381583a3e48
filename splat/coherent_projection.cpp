// Coherent projection (Wilhelms & Van Gelder, SIGGRAPH 1991) in software. Every cell, in
// visibility order, is split into front/back-face polygons (footprints/cell_projection),
// each polygon is cut into a fan of triangles and scan-converted with a watertight rule
// (pixel centres, top-left ties), and the front and back depth and data (scalar and
// gradient, or classified colour) are interpolated across it (Gouraud, as the polygons were
// shaded in hardware). Each covered pixel gets one interval: its two ends classified (DATA)
// or taken as they are (COLOR pipelines), then composited as the spec's colour rules say
// (the coherent-projection preset: AVERAGING, INTEG over the thickness, Eq. 3, BF).
//
// Coherence: under a parallel view every cell of a regular grid projects to the same
// polygons up to a translation, so one template cell is decomposed once per frame and each
// cell only translates it (corners exactly where the grid point projects, which keeps shared
// edges watertight) and weighs its corner values with the template's trilinear weights.
// Perspective views and rectilinear grids decompose every cell; cells reaching a
// perspective eye plane (no bounded projection) are ray-cast per pixel instead.
#include "splat/coherent_projection.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "pipeline/volume_sampler.hpp"
#include "footprints/cell_projection.hpp"
#include "splat/engine_impl.hpp"

namespace dvrdiff::splat {
namespace {

using namespace detail;

constexpr int kValues = 4;  // scalar and gradient (DATA), or r, g, b, a (COLOR pipelines)

struct Vtx {
  double x = 0, y = 0, tf = 0, tb = 0;
  double f[kValues] = {0, 0, 0, 0}, b[kValues] = {0, 0, 0, 0};
};

struct Poly {
  std::uint32_t first = 0, count = 0;
  int front = -1, back = -1;
};

enum class Kind : std::uint8_t { Empty, Template, Polygons, Raycast };

struct CellItem {
  std::int64_t i = 0, j = 0, k = 0;
  std::uint32_t source = kNoSource;
  std::array<float, 8> corner{};
  Box box{};
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // screen box, pixels
  double t_lo = 0, t_hi = 0;              // perspective: bounds of any depth in the cell
  Kind kind = Kind::Empty;
  bool skipped = false;  // found empty and not projected
  std::uint32_t gradients = 0;
  std::vector<Vtx> vertices;  // Polygons
  std::vector<Poly> polys;
};

// The template cell of a parallel view of a regular grid.
struct TemplateVertex {
  int corner = -1;             // the cell corner it is (exactly), or -1: interior
  double dx = 0, dy = 0;       // interior: offset from corner 0's projection, pixels
  double dtf = 0, dtb = 0;     // depths minus corner 0's depth
  Vec3 uf{}, ub{};             // local (trilinear) coordinates of the entry and exit points
  std::array<double, 8> wf{}, wb{};  // their trilinear weights of the 8 corners
};

std::array<double, 8> trilinear_weights(const Vec3& u) {
  std::array<double, 8> w{};
  for (int c = 0; c < 8; ++c)
    w[std::size_t(c)] = ((c & 1) ? u[0] : 1 - u[0]) * ((c & 2) ? u[1] : 1 - u[1]) * ((c & 4) ? u[2] : 1 - u[2]);
  return w;
}

double weigh(const std::array<double, 8>& w, const std::array<float, 8>& s) {
  double v = 0;
  for (int c = 0; c < 8; ++c) v += s[std::size_t(c)] * w[std::size_t(c)];
  return v;
}

// Whether the pixel centre on an edge belongs to the triangle: exactly one of the two
// triangles sharing the edge (with opposite directions) takes it.
bool owns_tie(double dx, double dy) noexcept { return dy > 0 || (dy == 0 && dx < 0); }

struct TileState : TileBase {
  std::vector<Vtx> scratch;
};

class Projector : FrameParts {
 public:
  Projector(const Spec& spec, const Volume& volume, const RenderOptions& options, bool skip)
      : FrameParts(spec, volume, options), brick_(options.brick),
        whole_(options.brick ? options.brick->whole : volume.geometry()) {
    if (brick_)
      for (int a = 0; a < 3; ++a) off_[std::size_t(a)] = brick_->offset[std::size_t(a)];
    color_ = plan_.voxel_classification;
    gradients_ = !color_ && plan_.gradients;
    values_ = color_ || gradients_ ? 4 : 1;
    if (color_) sampler_.emplace(spec, volume, camera_, plan_, nullptr, brick_);
    const bool associated = color_ ? sampler_->colors_associated() : model_.classifier().output_associated();
    rule_ = IntervalRule::from(spec, associated, voxel_unit(volume));
    perspective_ = camera_.perspective();
    skip_ = skip;
    if (color_ && skip_) {
      // Cells are skipped by their grid points only where the interpolation stays near the
      // cell (the tent); a wider filter reads further.
      const Kernel& k = sampler_->kernel();
      if (k.pieces == 2 && k.start == -1.0 && k.degree == 1) build_visibility();
    }
    build_tables();
    if (!perspective_ && volume.grid() == GridKind::Regular) build_template();
  }

  Frame render(ProjectionCounts* counts) {
    const auto start = std::chrono::steady_clock::now();
    const Traversal order(owned_items(cell_order(volume_, camera_), brick_, true), {2, 1, 0},
                          compositor_.back_to_front());
    const int threads = thread_count(options_);
    const auto allow = allow_threads(threads);
    tbb::task_arena arena(threads);
    std::vector<TileState> tiles(grid_.count());
    std::vector<CellItem> items;
    FrameStats totals;
    ProjectionCounts local;
    // Macrocells of cells that cannot contribute are never visited (see cells_empty()).
    MacrocellMask mask;
    const bool masked = skip_ && (!color_ || !near_.empty());
    if (masked) {
      const Dims& n = volume_.dims();
      mask.build(arena, {n[0] - 1, n[1] - 1, n[2] - 1},
                 [&](const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi) {
                   return cells_empty(lo, hi);
                 });
      totals.macrocells = mask.empty.size();
      totals.macrocells_empty = mask.empty_count;
    }
    start_from_front(options_, compositor_, grid_, tiles, skip_);  // a chained brick, set up now
    const std::size_t outside_rows = keep_to_rows(options_, grid_, tiles);
    PositionStream stream(order, masked ? &mask : nullptr);
    totals.items_skipped = std::uint64_t(order.size() - stream.total());
    const std::int64_t chunk = std::int64_t(1) << 13;
    const std::size_t chunks = std::size_t((stream.total() + chunk - 1) / chunk);
    RecordBudget budget(options_.max_record_bytes, chunks, "batches of cells");
    compositor_.set_budget(options_.records ? &budget : nullptr);
    drive(
        arena, stream, chunk, 1024, grid_, tiles, items, budget, options_, chunks,
        [&](std::int64_t position, CellItem& it) { prepare(order.at(position), it); },
        [&](const CellItem& it, double& x0, double& x1, double& y0, double& y1) {
          totals.gradient_evaluations += it.gradients;
          totals.items_skipped += it.skipped;
          if (it.kind == Kind::Empty) return false;
          ++local.cells;
          local.polygons += it.kind == Kind::Template ? template_polys_.size() : it.polys.size();
          local.raycast_cells += it.kind == Kind::Raycast;
          x0 = it.x0, x1 = it.x1, y0 = it.y0, y1 = it.y1;
          return true;
        },
        [&](std::size_t t, const std::vector<std::uint32_t>& bin) { render_tile(t, tiles[t], items, bin); });

    for (const TileState& tile : tiles) totals.tiles_terminated += tile.done;
    totals.tiles_terminated -= outside_rows;
    Frame frame = gather_frame(grid_, compositor_, tiles, totals, threads, options_.records);
    compositor_.set_budget(nullptr);  // the budget lives in this function
    compositor_.set_front(nullptr);
    if (color_) {
      totals.voxels_classified = std::uint64_t(volume_.sample_count());
      // COLOR pipelines take one gradient per grid point (VolumeSampler) when they need any.
      if (plan_.gradients) totals.gradient_evaluations += std::uint64_t(volume_.sample_count());
    }
    frame.stats = totals;
    // The cells' path: one template cell's polygons shifted per cell (parallel views of a
    // regular grid), or each cell projected; classified grid points or the data classified.
    frame.stats.kernel = std::string("cells/") + (template_ready_ ? "template" : "polygons") + "/" +
                         (perspective_ ? "perspective" : "parallel") + "/" + (color_ ? "voxels" : "data");
    if (counts) *counts = local;
    frame.stats.render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return frame;
  }

 private:
  // The world coordinate of (this volume's) grid line i on `axis`: the whole grid's line
  // i + offset for a brick's share, so that every cell is placed exactly as in the render of
  // the whole volume.
  double coord(int axis, std::int64_t i) const noexcept { return whole_.coordinate(axis, i + off_[std::size_t(axis)]); }
  // This volume's index-space coordinate of cell index c plus u in [0, 1]: computed in the
  // whole grid's index space and moved by the brick's offset, an exact step, so that the
  // filters read the same weights as in the render of the whole volume.
  double index_at(int axis, std::int64_t c, double u) const noexcept {
    const std::int64_t o = off_[std::size_t(axis)];
    return (double(c + o) + u) - double(o);
  }
  // Grid point projections for parallel views: each a sum of per-axis terms, so that a
  // grid point projects to exactly the same pixel position from every cell it belongs to.
  void build_tables() {
    const Ray r00 = camera_.ray(0.0, 0.0), r10 = camera_.ray(1.0, 0.0), r01 = camera_.ray(0.0, 1.0);
    Vec3d ex, ey;
    for (int a = 0; a < 3; ++a) ex[a] = r10.origin[a] - r00.origin[a], ey[a] = r01.origin[a] - r00.origin[a];
    const double ex2 = ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2];
    const double ey2 = ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2];
    for (int a = 0; a < 3; ++a) {
      const std::int64_t n = volume_.dims()[a];
      tx_[a].resize(std::size_t(n));
      ty_[a].resize(std::size_t(n));
      td_[a].resize(std::size_t(n));
      for (std::int64_t i = 0; i < n; ++i) {
        const double c = coord(a, i);
        tx_[a][std::size_t(i)] = (c - r00.origin[a]) * ex[a] / ex2;
        ty_[a][std::size_t(i)] = (c - r00.origin[a]) * ey[a] / ey2;
        td_[a][std::size_t(i)] = (c - camera_.eye()[a]) * camera_.forward()[a];
      }
    }
  }
  double gx(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return tx_[0][std::size_t(i)] + tx_[1][std::size_t(j)] + tx_[2][std::size_t(k)];
  }
  double gy(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return ty_[0][std::size_t(i)] + ty_[1][std::size_t(j)] + ty_[2][std::size_t(k)];
  }
  double gd(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return td_[0][std::size_t(i)] + td_[1][std::size_t(j)] + td_[2][std::size_t(k)];
  }

  // Decomposes cell (0, 0, 0) once (of the whole grid: a brick's share builds the same
  // template); every vertex becomes a corner (exact) or an offset from corner 0, with the
  // depths and trilinear coordinates of its entry and exit points.
  void build_template() {
    const Box box = cell_box(-off_[0], -off_[1], -off_[2]);
    const auto polys = footprints::project_cell(camera_, box, {});
    if (polys.empty()) return;
    std::array<std::vector<footprints::ProjectedPolygon>, 3> coords;
    for (int a = 0; a < 3; ++a) {
      std::array<float, 8> s{};
      for (int c = 0; c < 8; ++c) s[std::size_t(c)] = float((c >> a) & 1);
      coords[std::size_t(a)] = footprints::project_cell(camera_, box, s);
      if (coords[std::size_t(a)].size() != polys.size()) return;
    }
    std::array<footprints::ScreenDepth, 8> corner{};
    double size = 0;
    for (int c = 0; c < 8; ++c) {
      corner[std::size_t(c)] = footprints::project_point(
          camera_, {c & 1 ? box.hi[0] : box.lo[0], c & 2 ? box.hi[1] : box.lo[1], c & 4 ? box.hi[2] : box.lo[2]});
      size = std::max({size, std::fabs(corner[std::size_t(c)].p.x - corner[0].p.x),
                       std::fabs(corner[std::size_t(c)].p.y - corner[0].p.y)});
    }
    const double eps = 1e-9 * size;
    // Corners that project onto one point (the near and far corner of a view along a
    // diagonal, the front and back corners of an axis view) are one vertex: the lowest.
    std::array<int, 8> alias{};
    for (int c = 0; c < 8; ++c) {
      alias[std::size_t(c)] = c;
      for (int e = 0; e < c; ++e)
        if (std::hypot(corner[std::size_t(c)].p.x - corner[std::size_t(e)].p.x,
                       corner[std::size_t(c)].p.y - corner[std::size_t(e)].p.y) <= eps) {
          alias[std::size_t(c)] = alias[std::size_t(e)];
          break;
        }
    }
    const double d0 = corner[0].depth;
    double depth_range = 0;
    for (int c = 0; c < 8; ++c) depth_range = std::max(depth_range, std::fabs(corner[std::size_t(c)].depth - d0));
    const double eps_t = 1e-9 * depth_range;
    for (std::size_t p = 0; p < polys.size(); ++p) {
      std::vector<int> ids;
      const auto& vs = polys[p].vertices;
      if (coords[0][p].vertices.size() != vs.size() || coords[1][p].vertices.size() != vs.size() ||
          coords[2][p].vertices.size() != vs.size())
        return;
      for (std::size_t q = 0; q < vs.size(); ++q) {
        const auto& v = vs[q];
        // Its position: the nearest corner within eps, else its own offset. Vertices of one
        // position and the same depths (to rounding) are one vertex of the template, so that
        // polygons sharing it share it exactly; a sliver's vertices at one position with
        // different depths (a silhouette vertex and one 1e-9 px inside it) stay apart.
        int match = -1;
        double best = eps;
        for (int c = 0; c < 8; ++c) {
          const double d = std::hypot(v.x - corner[std::size_t(c)].p.x, v.y - corner[std::size_t(c)].p.y);
          if (d <= best) best = d, match = c;
        }
        if (match >= 0) match = alias[std::size_t(match)];
        int id = -1;
        for (std::size_t t = 0; t < template_vertices_.size() && id < 0; ++t) {
          const TemplateVertex& tv = template_vertices_[t];
          const bool here = match >= 0 ? tv.corner == match
                                       : tv.corner < 0 && std::hypot(v.x - corner[0].p.x - tv.dx, v.y - corner[0].p.y - tv.dy) <= eps;
          if (here && std::fabs(v.t_front - d0 - tv.dtf) <= eps_t && std::fabs(v.t_back - d0 - tv.dtb) <= eps_t)
            id = int(t);
        }
        if (id < 0) {
          TemplateVertex tv;
          tv.corner = match;
          tv.dx = v.x - corner[0].p.x;
          tv.dy = v.y - corner[0].p.y;
          tv.dtf = v.t_front - d0;
          tv.dtb = v.t_back - d0;
          for (int a = 0; a < 3; ++a) {
            tv.uf[a] = coords[std::size_t(a)][p].vertices[q].s_front;
            tv.ub[a] = coords[std::size_t(a)][p].vertices[q].s_back;
          }
          tv.wf = trilinear_weights(tv.uf);
          tv.wb = trilinear_weights(tv.ub);
          id = int(template_vertices_.size());
          template_vertices_.push_back(tv);
        }
        ids.push_back(id);
      }
      template_polys_.push_back({std::move(ids), polys[p].front_face, polys[p].back_face});
    }
    template_ready_ = true;
  }

  Box cell_box(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return {{coord(0, i), coord(1, j), coord(2, k)}, {coord(0, i + 1), coord(1, j + 1), coord(2, k + 1)}};
  }

  // Index-space position of a world point inside cell (i, j, k), clamped to the cell.
  Vec3 index_in_cell(const CellItem& it, const Vec3d& w) const noexcept {
    const std::int64_t c[3] = {it.i, it.j, it.k};
    Vec3 p;
    for (int a = 0; a < 3; ++a) {
      const double u = (w[a] - it.box.lo[a]) / (it.box.hi[a] - it.box.lo[a]);
      p[a] = index_at(a, c[a], std::clamp(u, 0.0, 1.0));
    }
    return p;
  }
  Vec3d world_of(const Vec3& p) const noexcept {
    Vec3d w;
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor(p[a]);
      const std::int64_t i = std::clamp<std::int64_t>(std::int64_t(f), 0, volume_.dims()[a] - 2);
      const double c0 = coord(a, i), c1 = coord(a, i + 1);
      w[a] = c0 + (p[a] - double(i)) * (c1 - c0);
    }
    return w;
  }

  // The data at an index-space point beside the scalar: the gradient (DATA) or the
  // classified colour (COLOR pipelines).
  void point_values(const Vec3& p, double* out, std::uint32_t& gradients) const {
    if (color_) {
      FrameStats unused;
      const PointSample s = sampler_->evaluate(Ray{world_of(p), camera_.forward()}, 0.0, unused);
      out[0] = s.m.r, out[1] = s.m.g, out[2] = s.m.b, out[3] = s.m.a;
    } else if (gradients_) {
      const Vec3 g = model_.gradient(p);
      out[1] = g[0], out[2] = g[1], out[3] = g[2];
      ++gradients;
    }
  }

  void prepare(const std::array<std::int64_t, 3>& ijk, CellItem& it) const {
    it.kind = Kind::Empty;
    it.skipped = false;
    it.gradients = 0;
    it.i = ijk[0], it.j = ijk[1], it.k = ijk[2];
    const std::int64_t i = it.i, j = it.j, k = it.k;
    for (int m = 0; m < 8; ++m)
      it.corner[std::size_t(m)] = volume_.at(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1));
    if (skip_ && (!color_ || !near_.empty()) && cells_empty({i, j, k}, {i, j, k})) {
      it.skipped = true;
      return;
    }
    // The cell's number in the whole grid (a brick's share numbers its cells so too).
    const Dims& n = whole_.dims;
    const std::int64_t id = (i + off_[0]) + (n[0] - 1) * ((j + off_[1]) + (n[1] - 1) * (k + off_[2]));
    it.source = id < std::int64_t(kNoSource) ? std::uint32_t(id) : kNoSource;
    if (template_ready_) {
      it.x0 = it.y0 = INFINITY, it.x1 = it.y1 = -INFINITY;
      for (int m = 0; m < 8; ++m) {
        const double x = gx(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1));
        const double y = gy(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1));
        it.x0 = std::min(it.x0, x), it.x1 = std::max(it.x1, x);
        it.y0 = std::min(it.y0, y), it.y1 = std::max(it.y1, y);
      }
      it.kind = Kind::Template;
      return;
    }
    it.box = cell_box(i, j, k);
    if (perspective_ && !in_frustum(it.box)) return;
    const auto polys = footprints::project_cell(camera_, it.box, it.corner);
    it.vertices.clear();
    it.polys.clear();
    if (polys.empty()) {
      if (perspective_) raycast_box(it);
      return;
    }
    it.x0 = it.y0 = INFINITY, it.x1 = it.y1 = -INFINITY;
    // Bounds of any depth in the cell (as project_cell clamps): the nearest corner's
    // eye-plane depth and the farthest corner's distance.
    it.t_lo = INFINITY, it.t_hi = -INFINITY;
    for (int m = 0; m < 8; ++m) {
      const Vec3d d{(m & 1 ? it.box.hi[0] : it.box.lo[0]) - camera_.eye()[0],
                    (m & 2 ? it.box.hi[1] : it.box.lo[1]) - camera_.eye()[1],
                    (m & 4 ? it.box.hi[2] : it.box.lo[2]) - camera_.eye()[2]};
      const double z = d[0] * camera_.forward()[0] + d[1] * camera_.forward()[1] + d[2] * camera_.forward()[2];
      it.t_lo = std::min(it.t_lo, z);
      it.t_hi = std::max(it.t_hi, perspective_ ? std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) : z);
    }
    for (const auto& poly : polys) {
      it.polys.push_back({std::uint32_t(it.vertices.size()), std::uint32_t(poly.vertices.size()), poly.front_face,
                          poly.back_face});
      for (const auto& v : poly.vertices) {
        Vtx x;
        x.x = v.x, x.y = v.y, x.tf = v.t_front, x.tb = v.t_back;
        x.f[0] = v.s_front, x.b[0] = v.s_back;
        if (values_ > 1) {
          const Ray r = camera_.ray(v.x, v.y);
          auto at = [&](double t) {
            return Vec3d{r.origin[0] + t * r.direction[0], r.origin[1] + t * r.direction[1],
                         r.origin[2] + t * r.direction[2]};
          };
          point_values(index_in_cell(it, at(v.t_front)), x.f, it.gradients);
          point_values(index_in_cell(it, at(v.t_back)), x.b, it.gradients);
        }
        it.vertices.push_back(x);
        it.x0 = std::min(it.x0, v.x), it.x1 = std::max(it.x1, v.x);
        it.y0 = std::min(it.y0, v.y), it.y1 = std::max(it.y1, v.y);
      }
    }
    snap_vertices(it);
    it.kind = Kind::Polygons;
  }

  // The skipping rule for cells (docs/splat.md). DATA: every value interpolated anywhere in
  // the cells [lo, hi] (per axis, inclusive) lies in their grid points' range, widened by
  // kInterpolationPad; the cells add nothing when MaterialModel::empty_on() says so for it
  // (all of its values transparent, and colourless where that counts, at every gradient
  // magnitude, shaded or not). A NaN grid point leaves the decision to rendering. COLOR
  // pipelines with the tent: when no grid point the cells' interpolation can read is
  // visible (near_, below).
  bool cells_empty(const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi) const noexcept {
    if (color_) {
      for (std::int64_t k = lo[2]; k <= hi[2] + 1; ++k)
        for (std::int64_t j = lo[1]; j <= hi[1] + 1; ++j)
          for (std::int64_t i = lo[0]; i <= hi[0] + 1; ++i)
            if (near_[volume_.index(i, j, k)]) return false;
      return true;
    }
    double a = INFINITY, b = -INFINITY;
    for (std::int64_t k = lo[2]; k <= hi[2] + 1; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1] + 1; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0] + 1; ++i) {
          const double f = volume_.at(i, j, k);
          if (std::isnan(f)) return false;
          a = std::min(a, f), b = std::max(b, f);
        }
    const double pad = kInterpolationPad * std::max(std::fabs(a), std::fabs(b));
    return model_.empty_on(a - pad, b + pad);
  }

  // COLOR pipelines with the tent: per grid point, whether it or a neighbour (3 x 3 x 3,
  // and the outside of the grid under the zero boundary for points on its border) is
  // visible. The interpolation of a cell's points reads its 8 corners, but a point on a
  // face is mapped to world coordinates and back (VolumeSampler::evaluate), which may land
  // an ulp into the neighbouring cell and read the grid points beyond the face with a
  // weight of about 1e-16. Visible: opacity, or colour where it counts without opacity
  // (needs_zero_color) or where classified colours may be unbounded (colour times 0 must
  // stay 0).
  void build_visibility() {
    const bool with_color = model_.needs_zero_color() || !model_.colours_bounded();
    const std::vector<float> visible = sampler_->voxel_visibility(with_color);
    const bool outside = sampler_->outside_visibility(with_color) != 0.0f;
    const Dims& n = volume_.dims();
    near_.assign(visible.size(), 0);
    for (std::size_t p = 0; p < visible.size(); ++p) near_[p] = visible[p] != 0.0f;
    // Three passes of a 3-wide maximum, one per axis.
    std::vector<std::uint8_t> next(near_.size());
    for (int a = 0; a < 3; ++a) {
      const std::int64_t stride = a == 0 ? 1 : a == 1 ? n[0] : n[0] * n[1];
      for (std::int64_t k = 0; k < n[2]; ++k)
        for (std::int64_t j = 0; j < n[1]; ++j)
          for (std::int64_t i = 0; i < n[0]; ++i) {
            const std::int64_t c = a == 0 ? i : a == 1 ? j : k;
            const std::size_t p = volume_.index(i, j, k);
            std::uint8_t v = near_[p];
            if (c > 0) v |= near_[p - std::size_t(stride)];
            if (c + 1 < n[a]) v |= near_[p + std::size_t(stride)];
            if (outside && (c == 0 || c + 1 == n[a])) v = 1;
            next[p] = v;
          }
      near_.swap(next);
    }
  }

  // Polygons of one cell meet at vertices that the clipping computed separately: vertices
  // within 1e-9 of the cell's size of a projected corner become that corner exactly (as
  // every cell sharing it computes it), and of an earlier vertex that vertex, so shared
  // edges are bitwise shared and the edge functions decide them exactly once.
  void snap_vertices(CellItem& it) const {
    std::array<footprints::ScreenPoint, 8> corner{};
    double size = 0;
    for (int m = 0; m < 8; ++m) {
      corner[std::size_t(m)] = footprints::project_point(
          camera_, {m & 1 ? it.box.hi[0] : it.box.lo[0], m & 2 ? it.box.hi[1] : it.box.lo[1], m & 4 ? it.box.hi[2] : it.box.lo[2]}).p;
      size = std::max({size, std::fabs(corner[std::size_t(m)].x - corner[0].x), std::fabs(corner[std::size_t(m)].y - corner[0].y)});
    }
    const double eps = 1e-9 * size;
    for (std::size_t q = 0; q < it.vertices.size(); ++q) {
      Vtx& v = it.vertices[q];
      bool snapped = false;
      for (int m = 0; m < 8 && !snapped; ++m)
        if (std::hypot(v.x - corner[std::size_t(m)].x, v.y - corner[std::size_t(m)].y) <= eps)
          v.x = corner[std::size_t(m)].x, v.y = corner[std::size_t(m)].y, snapped = true;
      for (std::size_t r = 0; r < q && !snapped; ++r)
        if (std::hypot(v.x - it.vertices[r].x, v.y - it.vertices[r].y) <= eps)
          v.x = it.vertices[r].x, v.y = it.vertices[r].y, snapped = true;
    }
  }

  // Perspective: whether the cell can reach the image (not wholly beyond one side plane of
  // the view frustum; the planes pass through the eye).
  bool in_frustum(const Box& b) const noexcept {
    const double s = camera_.pixel_scale(), hw = 0.5 * grid_.width, hh = 0.5 * grid_.height;
    const Vec3d& e = camera_.eye();
    bool out[4] = {true, true, true, true};
    for (int m = 0; m < 8; ++m) {
      const Vec3d d{(m & 1 ? b.hi[0] : b.lo[0]) - e[0], (m & 2 ? b.hi[1] : b.lo[1]) - e[1], (m & 4 ? b.hi[2] : b.lo[2]) - e[2]};
      const double x = d[0] * camera_.right()[0] + d[1] * camera_.right()[1] + d[2] * camera_.right()[2];
      const double y = -(d[0] * camera_.up()[0] + d[1] * camera_.up()[1] + d[2] * camera_.up()[2]);
      const double z = d[0] * camera_.forward()[0] + d[1] * camera_.forward()[1] + d[2] * camera_.forward()[2];
      out[0] = out[0] && s * x > hw * z;
      out[1] = out[1] && -s * x > hw * z;
      out[2] = out[2] && s * y > hh * z;
      out[3] = out[3] && -s * y > hh * z;
    }
    return !(out[0] || out[1] || out[2] || out[3]);
  }

  // A perspective cell on or across the eye plane: ray-cast per pixel over the screen box of
  // its part in front of the eye (corners in front, and directions to infinity where an
  // edge crosses the eye plane).
  void raycast_box(CellItem& it) const {
    const Vec3d& e = camera_.eye();
    const double s = camera_.pixel_scale(), cx = 0.5 * grid_.width, cy = 0.5 * grid_.height;
    it.x0 = it.y0 = INFINITY, it.x1 = it.y1 = -INFINITY;
    std::array<Vec3d, 8> p{};
    bool any = false;
    for (int m = 0; m < 8; ++m) {
      const Vec3d d{(m & 1 ? it.box.hi[0] : it.box.lo[0]) - e[0], (m & 2 ? it.box.hi[1] : it.box.lo[1]) - e[1],
                    (m & 4 ? it.box.hi[2] : it.box.lo[2]) - e[2]};
      auto dot = [&](const Vec3d& v) { return d[0] * v[0] + d[1] * v[1] + d[2] * v[2]; };
      p[std::size_t(m)] = {dot(camera_.right()), -dot(camera_.up()), dot(camera_.forward())};
      const Vec3d& q = p[std::size_t(m)];
      if (q[2] > 0) {
        any = true;
        const double x = cx + s * q[0] / q[2], y = cy + s * q[1] / q[2];
        it.x0 = std::min(it.x0, x), it.x1 = std::max(it.x1, x);
        it.y0 = std::min(it.y0, y), it.y1 = std::max(it.y1, y);
      }
    }
    if (!any) return;  // wholly behind the eye
    for (int m = 0; m < 8; ++m)
      for (int a = 0; a < 3; ++a) {
        const int n = m | (1 << a);
        if (n == m) continue;
        const Vec3d& u = p[std::size_t(m)];
        const Vec3d& v = p[std::size_t(n)];
        if ((u[2] > 0) == (v[2] > 0)) continue;
        const double t = u[2] / (u[2] - v[2]);
        const double x = u[0] + t * (v[0] - u[0]), y = u[1] + t * (v[1] - u[1]);
        if (!(x < 0)) it.x1 = INFINITY;
        if (!(x > 0)) it.x0 = -INFINITY;
        if (!(y < 0)) it.y1 = INFINITY;
        if (!(y > 0)) it.y0 = -INFINITY;
      }
    it.kind = Kind::Raycast;
  }

  void render_tile(std::size_t t, TileState& tile, const std::vector<CellItem>& items,
                   const std::vector<std::uint32_t>& bin) const {
    const int x0 = int(t % std::size_t(grid_.tiles_x)) * kTile, y0 = int(t / std::size_t(grid_.tiles_x)) * kTile;
    const int x1 = std::min(x0 + kTile, grid_.width), y1 = std::min(y0 + kTile, grid_.height);
    const Window win{x0, y0, x1, y1, x1 - x0};
    compositor_.make_pixels(tile, win.x0, win.y0, win.x1, win.y1);
    for (std::uint32_t q : bin) {
      if (tile.done) break;  // no pixel takes more
      const CellItem& it = items[q];
      switch (it.kind) {
        case Kind::Template: {
          if (pixel_span(it.x0, it.x1, win.x0, win.x1 - 1).empty() || pixel_span(it.y0, it.y1, win.y0, win.y1 - 1).empty())
            break;  // the cell's pixels are in other tiles
          expand(it, tile.scratch, tile.stats);
          for (const auto& tp : template_polys_) {
            const auto& v = tp.vertices;
            if (!covers_pixel(tile.scratch, v, win)) continue;
            for (std::size_t m = 1; m + 1 < v.size(); ++m)
              rasterize(tile.scratch[std::size_t(v[0])], tile.scratch[std::size_t(v[m])],
                        tile.scratch[std::size_t(v[m + 1])], win, tile, it, nullptr);
          }
          break;
        }
        case Kind::Polygons:
          for (const Poly& poly : it.polys) {
            const Vtx* v = it.vertices.data() + poly.first;
            for (std::uint32_t m = 1; m + 1 < poly.count; ++m) rasterize(v[0], v[m], v[m + 1], win, tile, it, &poly);
          }
          break;
        case Kind::Raycast: raycast(it, win, tile); break;
        case Kind::Empty: break;
      }
    }
  }

  struct Window {
    int x0, y0, x1, y1, tw;
  };

  // Whether the polygon's box holds a pixel centre of the window (most polygons of cells a
  // few pixels wide hold none).
  static bool covers_pixel(const std::vector<Vtx>& vs, const std::vector<int>& ids, const Window& w) noexcept {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int id : ids) {
      const Vtx& v = vs[std::size_t(id)];
      x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    }
    return !pixel_span(x0, x1, w.x0, w.x1 - 1).empty() && !pixel_span(y0, y1, w.y0, w.y1 - 1).empty();
  }

  // The template translated to the cell, with its corner values weighed.
  void expand(const CellItem& it, std::vector<Vtx>& out, FrameStats& stats) const {
    const std::int64_t i = it.i, j = it.j, k = it.k;
    double cxs[8], cys[8];
    for (int m = 0; m < 8; ++m) {
      cxs[m] = gx(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1));
      cys[m] = gy(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1));
    }
    const double d0 = gd(i, j, k);
    out.resize(template_vertices_.size());
    for (std::size_t q = 0; q < template_vertices_.size(); ++q) {
      const TemplateVertex& tv = template_vertices_[q];
      Vtx& v = out[q];
      v.x = tv.corner >= 0 ? cxs[tv.corner] : cxs[0] + tv.dx;
      v.y = tv.corner >= 0 ? cys[tv.corner] : cys[0] + tv.dy;
      v.tf = d0 + tv.dtf;
      v.tb = d0 + tv.dtb;
      v.f[0] = weigh(tv.wf, it.corner);
      v.b[0] = weigh(tv.wb, it.corner);
      if (values_ > 1) {
        std::uint32_t g = 0;
        point_values({index_at(0, i, tv.uf[0]), index_at(1, j, tv.uf[1]), index_at(2, k, tv.uf[2])}, v.f, g);
        point_values({index_at(0, i, tv.ub[0]), index_at(1, j, tv.ub[1]), index_at(2, k, tv.ub[2])}, v.b, g);
        stats.gradient_evaluations += g;
      }
    }
  }

  // An edge function computed from the edge's lexicographically smaller end, so that the
  // two triangles sharing an edge evaluate exactly opposite values at every point (and
  // exactly 0 at both ends): with the tie rule, a pixel centre on a shared edge or vertex is
  // covered exactly once, whatever the rounding.
  struct Edge {
    double x0, y0, dx, dy, sign;
    bool owns;
    Edge(const Vtx& p, const Vtx& q) noexcept {
      const bool forward = p.x < q.x || (p.x == q.x && p.y < q.y);
      const Vtx& a = forward ? p : q;
      const Vtx& b = forward ? q : p;
      x0 = a.x, y0 = a.y, dx = b.x - a.x, dy = b.y - a.y, sign = forward ? 1.0 : -1.0;
      owns = owns_tie(sign * dx, sign * dy);
    }
    double operator()(double cx, double cy) const noexcept { return sign * (dx * (cy - y0) - dy * (cx - x0)); }
  };

  void rasterize(const Vtx& a, const Vtx& b, const Vtx& c, const Window& w, TileState& tile,
                 const CellItem& item, const Poly* poly) const {
    const Edge edges[3] = {Edge(a, b), Edge(b, c), Edge(c, a)};
    // Twice the signed area, as the edge functions sum to it at any point.
    const double area = edges[0](c.x, c.y);
    if (!(area > 0)) return;  // polygons are counter-clockwise; degenerate fans contribute nothing
    const Span xs = pixel_span(std::min({a.x, b.x, c.x}), std::max({a.x, b.x, c.x}), w.x0, w.x1 - 1);
    const Span ys = pixel_span(std::min({a.y, b.y, c.y}), std::max({a.y, b.y, c.y}), w.y0, w.y1 - 1);
    if (xs.empty() || ys.empty()) return;
    for (int y = ys.lo; y <= ys.hi; ++y)
      for (int x = xs.lo; x <= xs.hi; ++x) {
        const double cx = x + 0.5, cy = y + 0.5;
        double e[3];
        bool inside = true;
        for (int m = 0; m < 3 && inside; ++m) {
          e[m] = edges[m](cx, cy);  // > 0 inside (counter-clockwise)
          inside = e[m] > 0 || (e[m] == 0 && edges[m].owns);
        }
        if (!inside) continue;
        // Barycentric weights: e[m] belongs to the edge opposite vertex (m + 2) % 3.
        const double sum = e[0] + e[1] + e[2];
        if (!(sum > 0)) continue;
        const double wa = e[1] / sum, wb = e[2] / sum, wc = e[0] / sum;
        Sample s;
        s.tf = wa * a.tf + wb * b.tf + wc * c.tf;
        s.tb = wa * a.tb + wb * b.tb + wc * c.tb;
        for (int n = 0; n < values_; ++n) {
          s.f[n] = wa * a.f[n] + wb * b.f[n] + wc * c.f[n];
          s.b[n] = wa * a.b[n] + wb * b.b[n] + wc * c.b[n];
        }
        Pixel& px = tile.pixels[std::size_t(y - w.y0) * std::size_t(w.tw) + std::size_t(x - w.x0)];
        if (compositor_.culled(px)) continue;  // the pixel is already opaque enough
        double cosine = 1.0;
        if (perspective_ && poly) per_pixel_depths(item, *poly, cx, cy, s, cosine);
        composite(px, s, cosine, item.source, tile);
      }
  }

  struct Sample {
    double tf = 0, tb = 0;
    double f[kValues] = {0, 0, 0, 0}, b[kValues] = {0, 0, 0, 0};
  };

  // Perspective: depth along the pixel's own ray is not affine in the pixel position, so
  // the entry and exit come from the polygon's front and back face planes.
  void per_pixel_depths(const CellItem& it, const Poly& poly, double px, double py, Sample& s, double& cosine) const {
    const Ray r = camera_.ray(px, py);
    cosine = r.direction[0] * camera_.forward()[0] + r.direction[1] * camera_.forward()[1] +
             r.direction[2] * camera_.forward()[2];
    auto plane = [&](int face, double fallback) {
      const int a = face / 2;
      const double t = ((face % 2 ? it.box.hi[a] : it.box.lo[a]) - r.origin[a]) / r.direction[a];
      return std::isfinite(t) ? t : fallback;
    };
    s.tf = std::clamp(plane(poly.front, s.tf), it.t_lo, it.t_hi);
    s.tb = std::clamp(plane(poly.back, s.tb), s.tf, it.t_hi);
  }

  // Exact per-pixel intervals of a cell that has no bounded projection.
  void raycast(const CellItem& it, const Window& w, TileState& tile) const {
    const Span xs = pixel_span(it.x0, it.x1, w.x0, w.x1 - 1), ys = pixel_span(it.y0, it.y1, w.y0, w.y1 - 1);
    if (xs.empty() || ys.empty()) return;
    for (int y = ys.lo; y <= ys.hi; ++y)
      for (int x = xs.lo; x <= xs.hi; ++x) {
        Pixel& px = tile.pixels[std::size_t(y - w.y0) * std::size_t(w.tw) + std::size_t(x - w.x0)];
        if (compositor_.culled(px)) continue;
        const Ray r = camera_.ray(x + 0.5, y + 0.5);
        double t0 = 0, t1 = INFINITY;
        for (int a = 0; a < 3 && t0 <= t1; ++a) {
          if (r.direction[a] == 0) {
            if (r.origin[a] < it.box.lo[a] || r.origin[a] > it.box.hi[a]) t1 = -INFINITY;
            continue;
          }
          double u = (it.box.lo[a] - r.origin[a]) / r.direction[a], v = (it.box.hi[a] - r.origin[a]) / r.direction[a];
          if (u > v) std::swap(u, v);
          t0 = std::max(t0, u), t1 = std::min(t1, v);
        }
        if (!(t1 > t0)) continue;
        Sample s;
        s.tf = t0, s.tb = t1;
        auto at = [&](double t) {
          return Vec3d{r.origin[0] + t * r.direction[0], r.origin[1] + t * r.direction[1], r.origin[2] + t * r.direction[2]};
        };
        const Vec3 pf = index_in_cell(it, at(t0)), pb = index_in_cell(it, at(t1));
        auto scalar = [&](const Vec3& p) {
          return weigh(trilinear_weights({p[0] - double(it.i), p[1] - double(it.j), p[2] - double(it.k)}), it.corner);
        };
        s.f[0] = scalar(pf), s.b[0] = scalar(pb);
        if (values_ > 1) {
          std::uint32_t g = 0;
          point_values(pf, s.f, g);
          point_values(pb, s.b, g);
          tile.stats.gradient_evaluations += g;
        }
        const double cosine = r.direction[0] * camera_.forward()[0] + r.direction[1] * camera_.forward()[1] +
                              r.direction[2] * camera_.forward()[2];
        composite(px, s, cosine, it.source, tile);
      }
  }

  void composite(Pixel& px, const Sample& s, double cosine, std::uint32_t source, TileState& tile) const {
    FrameStats& stats = tile.stats;
    const double t0 = std::max(s.tf, 0.0), t1 = std::max(s.tb, t0);
    // The back end is read only by AVERAGING (IntervalRule): SINGLE neither classifies nor
    // shades it.
    const bool averaging = rule_.averaging;
    Material front, back;
    if (color_) {
      front = {float(s.f[0]), float(s.f[1]), float(s.f[2]), std::clamp(float(s.f[3]), 0.0f, 1.0f)};
      if (averaging) back = {float(s.b[0]), float(s.b[1]), float(s.b[2]), std::clamp(float(s.b[3]), 0.0f, 1.0f)};
    } else if (gradients_) {
      front = model_.material(s.f[0], {s.f[1], s.f[2], s.f[3]}, t0 * cosine);
      if (averaging) back = model_.material(s.b[0], {s.b[1], s.b[2], s.b[3]}, t1 * cosine);
    } else {
      front = model_.classifier().classify(s.f[0], 0.0);
      if (averaging) back = model_.classifier().classify(s.b[0], 0.0);
    }
    ++stats.samples;
    const Contribution c = rule_(front, back, t1 - t0);
    SampleRecord rec;
    if (compositor_.wants_record(px)) {
      rec.t0 = float(t0);
      rec.t1 = float(t1);
      rec.scalar = color_ ? std::numeric_limits<float>::quiet_NaN()
                          : float(rule_.averaging ? 0.5 * (s.f[0] + s.b[0]) : s.f[0]);
      rec.source = source;
    }
    if (compositor_.add(px, c, rec)) {
      ++stats.intervals_composited;
      count_culled(px, tile);
    }
  }

  // Front to back with termination < 1: a pixel that has just passed the threshold (it was
  // not past it, or it would have been culled); when all of a tile's pixels have, the tile
  // takes no more cells: they would all be culled, so the output is the same bits.
  void count_culled(const Pixel& px, TileState& tile) const noexcept {
    if (!skip_ || !compositor_.culled(px)) return;
    tile.done = ++tile.culled == tile.pixels.size();
  }

  const BrickWindow* brick_ = nullptr;  // a brick's share (RenderOptions::brick), or null
  GridGeometry whole_;                   // the whole volume's grid (this one's without a brick)
  std::array<std::int64_t, 3> off_{0, 0, 0};  // the brick's place in it
  std::optional<VolumeSampler> sampler_;
  std::vector<std::uint8_t> near_;  // COLOR pipelines with the tent: see build_visibility()
  IntervalRule rule_;
  bool color_ = false, gradients_ = false, perspective_ = false, template_ready_ = false;
  bool skip_ = true;  // skip what adds nothing (empty cells, macrocells, finished tiles)
  int values_ = 1;
  std::array<std::vector<double>, 3> tx_, ty_, td_;
  struct TemplatePoly {
    std::vector<int> vertices;
    int front = -1, back = -1;
  };
  std::vector<TemplateVertex> template_vertices_;
  std::vector<TemplatePoly> template_polys_;
};

}  // namespace

Frame detail::render_coherent_projection(const Spec& spec, const Volume& volume, const RenderOptions& options,
                                         ProjectionCounts* counts, bool skip) {
  for (int a = 0; a < 3; ++a)
    if (volume.dims()[a] < 2)
      throw Error(ErrorKind::Input, "coherent projection needs at least 2 samples per axis (dims " +
                                        std::to_string(volume.dims()[0]) + "x" + std::to_string(volume.dims()[1]) +
                                        "x" + std::to_string(volume.dims()[2]) + ")");
  check_engine_rules(spec, Engine::Splat);  // specs/spec.hpp: as validate() applies them
  check_volume_rules(spec, volume);
  check_brick(spec, volume, options);
  Projector projector(spec, volume, options, skip);
  return projector.render(counts);
}

Frame render_coherent_projection(const Spec& spec, const Volume& volume, const RenderOptions& options,
                                 ProjectionCounts* counts) {
  return detail::render_coherent_projection(spec, volume, options, counts, true);
}

}  // namespace dvrdiff::splat
