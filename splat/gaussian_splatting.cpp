// Gaussian splatting (Westover 1990; Laur & Hanrahan 1991; EWA footprints after Zwicker et
// al. 2001). Voxels are visited in visibility order, sheet by sheet along the principal
// axis; each is classified at its grid point (and shaded there when the spec lights), and
// its footprint -- the truncated Gaussian's line integral along the pixel's ray, an ellipse
// on screen (footprints/splat_footprint.hpp) -- is the length of material it stands for at
// each pixel. That length corrects its opacity and colour as an interval's are (INTEG), and
// the splat is composited into the pixel ("composite every splat"), or added into the
// sheet's buffer, which is composited when the sheet is done (Westover's sheet buffers).
#include "splat/gaussian_splatting.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "footprints/splat_footprint.hpp"
#include "footprints/table.hpp"
#include "splat/engine_impl.hpp"
#include "splat/every_splat_lanes.hpp"

namespace dvrdiff::splat {
namespace {

using namespace detail;

constexpr std::int64_t kChunk = std::int64_t(1) << 13;  // traversal positions per chunk
constexpr std::int64_t kBlock = 2048;                   // positions per parallel task

struct VoxelItem {
  footprints::SplatShape shape;
  Vec3d world{};
  Material m;
  float scalar = 0;
  std::uint32_t source = kNoSource;
  std::int64_t sheet = 0;
  bool visible = false;
  bool gradient = false;
  bool skipped = false;  // found empty and not projected
  bool empty = false;    // without skipping: projected although empty
};

// A pixel's sheet buffer: the splats of one sheet added (Westover). Optical depth W (finite
// part) and the colour integrated with it; opaque splats (alpha 1 under the power law, an
// infinite extinction) are kept apart as lengths. Records: the chord's hull, the
// length-weighted scalar and raw opacity, and the voxel of the longest length.
struct SheetPixel {
  double w = 0, cw[3] = {0, 0, 0};
  double opaque = 0, co[3] = {0, 0, 0};
  double length = 0, scalar = 0, alpha_raw = 0, best = -1;
  double t0 = INFINITY, t1 = -INFINITY;
  std::uint32_t source = kNoSource;
  bool touched = false;
};

struct TileState : TileBase {
  std::vector<SheetPixel> sheet;
  std::vector<std::uint32_t> touched;
  std::int64_t current_sheet = -1;
  // The lane kernels' colour and opacity, plane by plane (lanes::Planes: r, g, b, a, each
  // kTile x kTile), written into `pixels` when the frame is done; empty otherwise.
  std::vector<double> planes;
};

class Splatter : FrameParts {
 public:
  Splatter(const Spec& spec, const Volume& volume, const RenderOptions& options, bool skip)
      : FrameParts(spec, volume, options),
        kernel_(footprints::gaussian(spec.reconstruction.footprint)),
        geometry_(camera_, kernel_, volume.spacing(), footprints::low_pass_variance(spec.reconstruction.footprint)),
        table_([this](double r) { return kernel_.footprint(r); }, kernel_.radius,
               spec.reconstruction.footprint.table_size) {
    unit_ = voxel_unit(volume);
    rule_ = IntervalRule::from(spec, model_.colors_associated(), unit_);
    sheets_ = spec.reconstruction.footprint.sheet_buffer;
    power_ = rule_.correction == OpacityCorrection::Power;
    radius2_ = kernel_.radius * kernel_.radius;
    if (camera_.perspective()) {
      // The exact direction factor of each pixel's ray (footprints/splat_footprint.hpp).
      // (kTile more: the lane kernels read whole groups of a tile's row past the image's edge.)
      inverse_ray_norm_.resize(std::size_t(grid_.width) * std::size_t(grid_.height) + std::size_t(kTile));
      for (int y = 0; y < grid_.height; ++y)
        for (int x = 0; x < grid_.width; ++x)
          inverse_ray_norm_[std::size_t(y) * std::size_t(grid_.width) + std::size_t(x)] =
              geometry_.inverse_ray_norm(camera_.ray(x + 0.5, y + 0.5).direction);
    }
    scalar_ = spec.pipeline_order == PipelineOrder::Data;
    skip_ = skip;
    choose_tile_loop();
  }

  Frame render() {
    const auto start = std::chrono::steady_clock::now();
    const int axis = principal_axis(camera_.forward(), volume_.spacing());
    std::array<int, 3> nesting{axis, 0, 0};
    // The other two axes, z before y before x, so that x runs innermost when it can.
    int n = 1;
    for (int a = 2; a >= 0; --a)
      if (a != axis) nesting[std::size_t(n++)] = a;
    // (A brick's share: the voxels it owns. Bricks of Gaussian splatting are slabs across this
    // axis, render/bricks.hpp, so that each holds whole sheets.)
    const Traversal order(owned_items(voxel_order(volume_, camera_), options_.brick, false), nesting,
                          compositor_.back_to_front());

    const int threads = thread_count(options_);
    const auto allow = allow_threads(threads);
    tbb::task_arena arena(threads);
    std::vector<TileState> tiles(grid_.count());
    std::vector<VoxelItem> items;
    FrameStats totals;
    // Macrocells of voxels whose value range is empty (MaterialModel::empty_on) are never
    // visited; a NaN voxel (transparent and colourless) leaves its macrocell to the voxels.
    MacrocellMask mask;
    if (skip_) {
      mask.build(arena, {volume_.dims()[0], volume_.dims()[1], volume_.dims()[2]},
                 [&](const std::array<std::int64_t, 3>& lo, const std::array<std::int64_t, 3>& hi) {
                   float a = INFINITY, b = -INFINITY;
                   for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
                     for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
                       for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
                         const float f = volume_.at(i, j, k);
                         if (std::isnan(f)) return false;
                         a = std::min(a, f), b = std::max(b, f);
                       }
                   return model_.empty_on(a, b);
                 });
      totals.macrocells = mask.empty.size();
      totals.macrocells_empty = mask.empty_count;
    }
    start_from_front(options_, compositor_, grid_, tiles, skip_);  // a chained brick, set up now
    const std::size_t outside_rows = keep_to_rows(options_, grid_, tiles);
    PositionStream stream(order, skip_ ? &mask : nullptr);
    totals.items_skipped = std::uint64_t(order.size() - stream.total());
    const std::size_t chunks = std::size_t((stream.total() + kChunk - 1) / kChunk);
    RecordBudget budget(options_.max_record_bytes, chunks, "batches of splats");
    compositor_.set_budget(options_.records ? &budget : nullptr);
    drive(
        arena, stream, kChunk, kBlock, grid_, tiles, items, budget, options_, chunks,
        [&](std::int64_t position, VoxelItem& it) { prepare(order, position, it); },
        [&](const VoxelItem& it, double& x0, double& x1, double& y0, double& y1) {
          totals.gradient_evaluations += it.gradient;
          totals.items_skipped += it.skipped;
          if (!it.visible) return false;
          ++totals.samples;
          const auto& s = it.shape;
          x0 = s.x - s.half_width, x1 = s.x + s.half_width;
          y0 = s.y - s.half_height, y1 = s.y + s.half_height;
          return true;
        },
        [&](std::size_t t, const std::vector<std::uint32_t>& bin) {
          (this->*tile_loop_)(t, tiles[t], items, bin);
        });
    if (sheets_)
      parallel(arena, tiles.size(), [&](std::size_t t) {
        if (!tiles[t].pixels.empty()) resolve_sheet(tiles[t]);
      });
    if (lanes_.kernel)
      parallel(arena, tiles.size(), [&](std::size_t t) { planes_to_pixels(t, tiles[t]); });

    for (const TileState& tile : tiles) totals.tiles_terminated += tile.done;
    totals.tiles_terminated -= outside_rows;
    Frame frame = gather_frame(grid_, compositor_, tiles, totals, threads, options_.records);
    compositor_.set_budget(nullptr);  // the budget lives in this function
    compositor_.set_front(nullptr);
    totals.voxels_classified = plan_.voxel_classification ? std::uint64_t(volume_.sample_count()) : 0;
    frame.stats = totals;
    frame.stats.kernel = loop_name_;
    frame.stats.render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return frame;
  }

 private:
  void prepare(const Traversal& order, std::int64_t n, VoxelItem& it) const {
    it.visible = it.gradient = it.skipped = it.empty = false;
    const auto ijk = order.at(n, &it.sheet);
    std::uint64_t gradients = 0;
    const bool live = model_.grid_material(ijk[0], ijk[1], ijk[2], it.m, gradients, skip_);
    it.gradient = gradients != 0;
    if (!live) {
      it.skipped = true;
      return;
    }
    it.empty = !skip_ && model_.empty(it.m);
    it.world = model_.world(ijk[0], ijk[1], ijk[2]);
    it.shape = geometry_.shape(it.world);
    if (!it.shape.visible) return;
    it.visible = true;
    it.scalar = scalar_ ? volume_.at(ijk[0], ijk[1], ijk[2]) : std::numeric_limits<float>::quiet_NaN();
    // The voxel's number in the whole grid (a brick's share numbers its voxels so too).
    std::size_t id = volume_.index(ijk[0], ijk[1], ijk[2]);
    if (const BrickWindow* b = options_.brick) {
      const Dims& n = b->whole.dims;
      id = std::size_t((ijk[0] + b->offset[0]) + n[0] * ((ijk[1] + b->offset[1]) + n[1] * (ijk[2] + b->offset[2])));
    }
    it.source = id < std::size_t(kNoSource) ? std::uint32_t(id) : kNoSource;
  }

  // Tile t's pixels: [x0, x1) x [y0, y1), tw = x1 - x0 wide.
  struct TileBox {
    int x0, y0, x1, y1, tw;
  };
  TileBox tile_box(std::size_t t) const noexcept {
    const int x0 = int(t % std::size_t(grid_.tiles_x)) * kTile, y0 = int(t / std::size_t(grid_.tiles_x)) * kTile;
    const int x1 = std::min(x0 + kTile, grid_.width), y1 = std::min(y0 + kTile, grid_.height);
    return {x0, y0, x1, y1, x1 - x0};
  }

  // Tile t's box, its pixels made on first use (and its sheet buffer with `sheet`).
  TileBox begin_tile(std::size_t t, TileState& tile, bool sheet) const {
    const TileBox box = tile_box(t);
    compositor_.make_pixels(tile, box.x0, box.y0, box.x1, box.y1);  // (when it has none)
    if (sheet && tile.sheet.empty()) tile.sheet.resize(tile.pixels.size());
    return box;
  }

  // visit(item, xs, ys) for each splat of the bin whose box reaches the tile's pixels (xs, ys:
  // that part of the box), in the bin's order, until the tile is done.
  template <class Visit>
  [[gnu::always_inline]] static void each_splat(const TileState& tile, const TileBox& b,
                                                const std::vector<VoxelItem>& items,
                                                const std::vector<std::uint32_t>& bin, Visit&& visit) {
    for (std::uint32_t q : bin) {
      if (tile.done) return;
      const VoxelItem& it = items[q];
      Span xs, ys;
      if (box_in_tile(it.shape, b.x0, b.y0, b.x1, b.y1, xs, ys)) visit(it, xs, ys);
    }
  }

  // The typed loops' footprint at pixel (x, y) of a row: splat_tile's r^2 (SplatShape::r2
  // with the row's term taken once) and length of material, 0 outside the kernel's support.
  template <bool Perspective>
  [[gnu::always_inline]] double row_length(const footprints::SplatShape& s, double m00, double cross, double dy,
                                           double row_term, int x, int y, double& r2) const noexcept {
    const double dx = x + 0.5 - s.x;
    r2 = m00 * dx * dx + cross * dx * dy + row_term;
    if (!(r2 < radius2_)) return 0.0;
    double length = s.scale * table_.lookup_r2(r2);
    if constexpr (Perspective)
      length *= s.ray_norm * inverse_ray_norm_[std::size_t(y) * std::size_t(grid_.width) + std::size_t(x)];
    return length;
  }

  // The pixels of the splat's bounding box inside the tile [x0, x1) x [y0, y1); false when
  // there are none.
  static bool box_in_tile(const footprints::SplatShape& s, int x0, int y0, int x1, int y1, Span& xs,
                          Span& ys) noexcept {
    xs = pixel_span(s.x - s.half_width, s.x + s.half_width, x0, x1 - 1);
    ys = pixel_span(s.y - s.half_height, s.y + s.half_height, y0, y1 - 1);
    return !xs.empty() && !ys.empty();
  }

  // The pixels of the row at offset dy inside the ellipse r^2 < R^2 (m00 dx^2 + 2 m01 dy dx +
  // m11 dy^2 < R^2), within xs; empty when the row misses it.
  Span ellipse_row(const footprints::SplatShape& s, double m00, double m01, double m11, double dy,
                   const Span& xs) const noexcept {
    const double b = m01 * dy, disc = b * b - m00 * (m11 * dy * dy - radius2_);
    if (!(disc > 0)) return {};
    const double root = std::sqrt(disc);
    return pixel_span(s.x + (-b - root) / m00, s.x + (-b + root) / m00, xs.lo, xs.hi);
  }

  void splat_tile(std::size_t t, TileState& tile, const std::vector<VoxelItem>& items,
                  const std::vector<std::uint32_t>& bin) const {
    const TileBox box = begin_tile(t, tile, sheets_);
    const int x0 = box.x0, y0 = box.y0, x1 = box.x1, y1 = box.y1, tw = box.tw;
    for (std::uint32_t q : bin) {
      if (tile.done) break;  // no pixel takes more (the sheet buffer is resolved: see below)
      const VoxelItem& it = items[q];
      if (sheets_ && it.sheet != tile.current_sheet) {
        resolve_sheet(tile);
        tile.current_sheet = it.sheet;
      }
      const auto& s = it.shape;
      Span xs, ys;
      if (!box_in_tile(s, x0, y0, x1, y1, xs, ys)) continue;
      const SplatRule rule(rule_, it.m);
      const SheetTerms terms = sheets_ ? sheet_terms(it.m) : SheetTerms{};
      const double m00 = s.form[0][0], m01 = 0.5 * (s.form[0][1] + s.form[1][0]), m11 = s.form[1][1];
      for (int y = ys.lo; y <= ys.hi; ++y) {
        const double dy = y + 0.5 - s.y;
        const Span row = ellipse_row(s, m00, m01, m11, dy, xs);
        for (int x = row.lo; x <= row.hi; ++x) {
          const std::size_t p = std::size_t(y - y0) * std::size_t(tw) + std::size_t(x - x0);
          if (compositor_.culled(tile.pixels[p])) continue;
          const double dx = x + 0.5 - s.x;
          const double r2 = s.r2(dx, dy);
          if (!(r2 < radius2_)) continue;
          double length = s.scale * table_.lookup_r2(r2);
          if (!inverse_ray_norm_.empty())
            length *= s.ray_norm * inverse_ray_norm_[std::size_t(y) * std::size_t(grid_.width) + std::size_t(x)];
          if (!(length > 0)) continue;
          if (sheets_) {
            // A sheet holds the splats of its non-empty voxels: an empty one would add 0 to
            // W and to the colour, and only blur the sheet's record.
            if (!it.empty) add_to_sheet(tile, p, it, terms, length, x, y, r2);
            continue;
          }
          const Contribution c = rule(length);
          Pixel& px = tile.pixels[p];
          if (compositor_.add(px, c, compositor_.wants_record(px) ? record(it, x, y, r2) : SampleRecord{})) {
            ++tile.stats.intervals_composited;
            count_culled(tile, px);
          }
        }
      }
    }
  }

  // The per-pixel loop for composite-every-splat with INTEG under the power or the
  // exponential correction, composited front to back by "over" (the splatting preset and
  // most of its variants), typed on what is fixed for the frame: perspective, records, the
  // correction and whether colours are associated. It does splat_tile()'s arithmetic in
  // the same order -- the row's r^2 term and the splat's logarithm taken once, SplatRule's
  // contribution and Compositor::add()'s "over" inlined -- without the frame-constant tests
  // and without building an empty record per pixel, so the image, the records and the
  // counters are bit-identical to splat_tile()'s (tests/splat/skipping_test.cpp renders
  // every variant both ways). Only used with skipping on; the reference renders
  // (detail::render_without_skipping) run splat_tile().
  template <class T, bool Quantize, bool Perspective, bool Records, bool Power, bool Associated>
  void splat_tile_typed(std::size_t t, TileState& tile, const std::vector<VoxelItem>& items,
                        const std::vector<std::uint32_t>& bin) const {
    const TileBox box = tile_box(t);
    const int x0 = box.x0, y0 = box.y0, x1 = box.x1, y1 = box.y1, tw = box.tw;
    compositor_.make_pixels(tile, x0, y0, x1, y1);
    Pixel* const pixels = tile.pixels.data();
    const std::size_t pixel_count = tile.pixels.size();
    const double cull = compositor_.cull_threshold(), unit = rule_.unit;
    const bool unit_one = unit == 1.0;
    std::uint64_t composited = 0;
    each_splat(tile, box, items, bin, [&](const VoxelItem& it, const Span& xs, const Span& ys) {
      const auto& s = it.shape;
      // SplatRule's per-material terms.
      const double a = std::clamp(double(it.m.a), 0.0, 1.0);
      const double log_keep = Power && a > 0.0 && a < 1.0 ? std::log1p(-a) : 0.0;
      const double mr = it.m.r, mg = it.m.g, mb = it.m.b;
      const double m00 = s.form[0][0], m01 = 0.5 * (s.form[0][1] + s.form[1][0]), m11 = s.form[1][1];
      const double cross = s.form[0][1] + s.form[1][0];  // SplatShape::r2's dx dy coefficient
      for (int y = ys.lo; y <= ys.hi; ++y) {
        const double dy = y + 0.5 - s.y;
        const Span row = ellipse_row(s, m00, m01, m11, dy, xs);
        if (row.empty()) continue;
        const double row_term = m11 * dy * dy;  // SplatShape::r2's last term
        Pixel* const line = pixels + std::size_t(y - y0) * std::size_t(tw) - std::size_t(x0);
        for (int x = row.lo; x <= row.hi; ++x) {
          Pixel& px = line[x];
          if (px.a >= cull) continue;
          double r2;
          const double length = row_length<Perspective>(s, m00, cross, dy, row_term, x, y, r2);
          if (!(length > 0)) continue;
          // SplatRule::operator()
          const double ratio = unit_one ? length : length / unit;  // x / 1 is x
          double ac;
          if (!(a > 0.0) || !(ratio > 0.0)) ac = 0.0;
          else if constexpr (!Power) ac = one_minus_exp(-a * ratio);
          else if (a >= 1.0) ac = 1.0;
          else if (ratio == 1.0) ac = a;
          else ac = one_minus_exp(ratio * log_keep);
          double k = ac;
          if constexpr (Associated) {
            if (Power && ratio == 1.0) k = 1.0;
            else if (a > 1e-8) k = ac / a;
            else k = Power ? ratio * (1.0 + (1.0 - ratio) * a / 2.0) : ratio * (1.0 - a * ratio / 2.0);
          }
          const Contribution c{mr * k, mg * k, mb * k, ac, a};
          // Compositor::add(), front to back "over"
          if (c.empty()) continue;
          if constexpr (Records) {
            compositor_.add(px, c, compositor_.wants_record(px) ? record(it, x, y, r2) : SampleRecord{});
          } else {
            over<T, Quantize>(px, c);
          }
          ++composited;
          if (px.a >= cull) tile.done = ++tile.culled == pixel_count;  // count_culled()
        }
      }
    });
    tile.stats.intervals_composited += composited;
  }

  // splat_tile's sheet-buffer path without records, typed on the projection: the same
  // arithmetic in the same order (SplatShape::r2 with the row's term taken once, the length
  // not divided by a unit length of 1, add_to_sheet inlined), without the frame-constant
  // tests per pixel, so the sheets, the image and the counters are bit-identical to
  // splat_tile's (tests/splat/skipping_test.cpp). Only with skipping on, where no voxel is
  // empty.
  template <bool Perspective>
  void splat_tile_sheets(std::size_t t, TileState& tile, const std::vector<VoxelItem>& items,
                         const std::vector<std::uint32_t>& bin) const {
    const TileBox box = begin_tile(t, tile, true);
    const int x0 = box.x0, y0 = box.y0, x1 = box.x1, y1 = box.y1, tw = box.tw;
    const double cull = compositor_.cull_threshold(), unit = rule_.unit;
    const bool unit_one = unit == 1.0;
    for (std::uint32_t q : bin) {
      if (tile.done) break;
      const VoxelItem& it = items[q];
      if (it.sheet != tile.current_sheet) {
        resolve_sheet(tile);
        tile.current_sheet = it.sheet;
      }
      const auto& s = it.shape;
      Span xs, ys;
      if (!box_in_tile(s, x0, y0, x1, y1, xs, ys) || it.empty) continue;
      const SheetTerms terms = sheet_terms(it.m);
      const double cr = it.m.r, cg = it.m.g, cb = it.m.b, scalar = double(it.scalar);
      const double m00 = s.form[0][0], m01 = 0.5 * (s.form[0][1] + s.form[1][0]), m11 = s.form[1][1];
      const double cross = s.form[0][1] + s.form[1][0];
      Pixel* const pixels = tile.pixels.data();
      SheetPixel* const sheet = tile.sheet.data();
      for (int y = ys.lo; y <= ys.hi; ++y) {
        const double dy = y + 0.5 - s.y;
        const Span row = ellipse_row(s, m00, m01, m11, dy, xs);
        if (row.empty()) continue;
        const double row_term = m11 * dy * dy;
        const std::size_t line = std::size_t(y - y0) * std::size_t(tw);
        for (int x = row.lo; x <= row.hi; ++x) {
          const std::size_t p = line + std::size_t(x - x0);
          if (pixels[p].a >= cull) continue;
          double r2;
          const double length = row_length<Perspective>(s, m00, cross, dy, row_term, x, y, r2);
          if (!(length > 0)) continue;
          // add_to_sheet()
          SheetPixel& sp = sheet[p];
          if (!sp.touched) {
            sp.touched = true;
            tile.touched.push_back(std::uint32_t(p));
          }
          const double ratio = unit_one ? length : length / unit;  // x / 1 is x
          if (terms.opaque) {
            sp.opaque += ratio;
            sp.co[0] += cr * ratio, sp.co[1] += cg * ratio, sp.co[2] += cb * ratio;
          } else {
            sp.w += terms.tau * ratio;
            const double colour = terms.colour * ratio;
            sp.cw[0] += cr * colour, sp.cw[1] += cg * colour, sp.cw[2] += cb * colour;
          }
          sp.length += length;
          sp.scalar += length * scalar;
          sp.alpha_raw += length * terms.a;
          if (length > sp.best) sp.best = length, sp.source = it.source;
        }
      }
    }
  }

  // splat_tile_typed, the pixels of each footprint row in SIMD lanes
  // (splat/every_splat_lanes.hpp): the same bits, with the tile's colour and opacity kept
  // in planes until the frame is done (planes_to_pixels), and the same records.
  void splat_tile_lanes(std::size_t t, TileState& tile, const std::vector<VoxelItem>& items,
                        const std::vector<std::uint32_t>& bin) const {
    const TileBox box = tile_box(t);
    const int x0 = box.x0, y0 = box.y0;
    if (tile.planes.empty()) {  // from the pixels (zero, or a chained brick's start)
      compositor_.make_pixels(tile, x0, y0, box.x1, box.y1);
      tile.planes.assign(4 * std::size_t(kTile) * std::size_t(kTile), 0.0);
      const std::size_t plane = std::size_t(kTile) * std::size_t(kTile);
      for (int y = 0; y < box.y1 - y0; ++y)
        for (int x = 0; x < box.tw; ++x) {
          const Pixel& px = tile.pixels[std::size_t(y) * std::size_t(box.tw) + std::size_t(x)];
          const std::size_t q = std::size_t(y) * std::size_t(kTile) + std::size_t(x);
          tile.planes[q] = px.r, tile.planes[plane + q] = px.g, tile.planes[2 * plane + q] = px.b;
          tile.planes[3 * plane + q] = px.a;
        }
    }
    double* const p = tile.planes.data();
    const std::size_t plane = std::size_t(kTile) * std::size_t(kTile);
    const lanes::Planes planes{p, p + plane, p + 2 * plane, p + 3 * plane};
    const std::size_t pixel_count = tile.pixels.size();
    lanes::Counts counts;
    // With records, the kernel lists what it composited; the records are kept from that as
    // Compositor::add() keeps them, pixel by pixel (each pixel's in the splats' order).
    std::array<lanes::Taken, std::size_t(kTile) * std::size_t(kTile)> taken;
    const bool records = compositor_.recording();
    if (records) counts.taken = taken.data();
    each_splat(tile, box, items, bin, [&](const VoxelItem& it, const Span& xs, const Span& ys) {
      const auto& s = it.shape;
      lanes::SplatTerms terms;
      terms.a = std::clamp(double(it.m.a), 0.0, 1.0);
      terms.log_keep = power_ && terms.a > 0.0 && terms.a < 1.0 ? std::log1p(-terms.a) : 0.0;
      terms.mr = it.m.r, terms.mg = it.m.g, terms.mb = it.m.b;
      const double m00 = s.form[0][0], m01 = 0.5 * (s.form[0][1] + s.form[1][0]), m11 = s.form[1][1];
      terms.sx = s.x, terms.sy = s.y;
      terms.m00 = m00, terms.cross = s.form[0][1] + s.form[1][0], terms.m11 = m11;
      terms.scale = s.scale, terms.ray_norm = s.ray_norm;
      terms.m01 = m01, terms.ellipse_r2 = radius2_;
      terms.x0 = x0, terms.y0 = y0, terms.x_lo = xs.lo, terms.x_hi = xs.hi, terms.y_lo = ys.lo, terms.y_hi = ys.hi;
      lanes_.kernel(lane_frame_, terms, planes, counts);
      if (records) {
        for (int k = 0; k < counts.taken_count; ++k) {
          const lanes::Taken& e = taken[std::size_t(k)];
          const int x = e.offset % kTile, y = e.offset / kTile;
          Pixel& px = tile.pixels[std::size_t(y) * std::size_t(box.tw) + std::size_t(x)];
          const Contribution c{e.r, e.g, e.b, e.alpha, terms.a};
          compositor_.keep_record(px, c, e.before, e.after,
                                  compositor_.wants_record_at(px, e.before) ? record(it, x0 + x, y0 + y, e.r2)
                                                                            : SampleRecord{});
        }
        counts.taken_count = 0;
      }
      tile.culled += std::size_t(counts.culled);
      counts.culled = 0;
      tile.done = tile.culled == pixel_count;
    });
    tile.stats.intervals_composited += counts.composited;
  }

  // The lane kernels' planes written into the tile's pixels.
  void planes_to_pixels(std::size_t t, TileState& tile) const {
    if (tile.planes.empty()) return;
    const TileBox box = tile_box(t);
    const int tw = box.tw, th = box.y1 - box.y0;
    const std::size_t plane = std::size_t(kTile) * std::size_t(kTile);
    const double* const p = tile.planes.data();
    for (int y = 0; y < th; ++y)
      for (int x = 0; x < tw; ++x) {
        const std::size_t q = std::size_t(y) * std::size_t(kTile) + std::size_t(x);
        Pixel& px = tile.pixels[std::size_t(y) * std::size_t(tw) + std::size_t(x)];
        px.r = p[q], px.g = p[plane + q], px.b = p[2 * plane + q], px.a = p[3 * plane + q];
      }
    tile.planes.clear();
  }

  using TileLoop = void (Splatter::*)(std::size_t, TileState&, const std::vector<VoxelItem>&,
                                      const std::vector<std::uint32_t>&) const;

  // One loop per frame: the typed one where it applies, splat_tile() otherwise.
  void choose_tile_loop() {
    tile_loop_ = &Splatter::splat_tile;
    loop_name_ = "general";
    const bool integ = rule_.integration == ColorIntegration::Integrated &&
                       (rule_.correction == OpacityCorrection::Power || rule_.correction == OpacityCorrection::Exponential);
    if (skip_ && sheets_ && !compositor_.recording()) {
      const bool perspective = !inverse_ray_norm_.empty();
      tile_loop_ = perspective ? &Splatter::splat_tile_sheets<true> : &Splatter::splat_tile_sheets<false>;
      loop_name_ = std::string("sheets/") + (perspective ? "perspective" : "parallel");
      return;
    }
    if (!skip_ || sheets_ || !integ || !compositor_.plain_over()) return;
    const bool perspective = !inverse_ray_norm_.empty(), records = compositor_.recording();
    const bool associated = rule_.colors_associated;
    const int index = (perspective ? 8 : 0) + (records ? 4 : 0) + (power_ ? 2 : 0) + (associated ? 1 : 0);
    const OpacityPrecision precision = compositor_.precision();
    switch (precision) {
      case OpacityPrecision::Float32: tile_loop_ = typed_loop<float, false>(index); break;
      case OpacityPrecision::Float64: tile_loop_ = typed_loop<double, false>(index); break;
      case OpacityPrecision::Uint8: tile_loop_ = typed_loop<float, true>(index); break;
    }
    loop_name_ = std::string("every_splat/") + (perspective ? "perspective" : "parallel") + "/" +
              (power_ ? "integ_power" : "integ_exponential") + "/" + (associated ? "as" : "nas") + "/over_" +
              std::string(enum_name<OpacityPrecision>(kOpacityPrecisions, precision)) + (records ? "/records" : "");
    // The same loop in SIMD lanes (float32 or float64 opacity), the records kept from what
    // the lanes composited.
    if (precision == OpacityPrecision::Uint8) return;
    lanes_ = lanes::choose(options_.simd_lanes, perspective, power_, associated,
                           precision == OpacityPrecision::Float32);
    tile_loop_ = &Splatter::splat_tile_lanes;
    loop_name_ += "/lanes" + std::to_string(lanes_.lanes) + "_" + lanes_.isa;
    const double table_r2 = table_.radius2();
    lane_frame_ = {table_.data(), table_.index_scale(), std::min(radius2_, table_r2), rule_.unit,
                   compositor_.cull_threshold(), perspective ? inverse_ray_norm_.data() : nullptr, grid_.width};
  }

  // The 16 instantiations of splat_tile_typed at one opacity precision, indexed by
  // perspective, records, power and associated (8, 4, 2, 1).
  template <class T, bool Quantize>
  static TileLoop typed_loop(int index) {
    static constexpr TileLoop loops[16] = {
        &Splatter::splat_tile_typed<T, Quantize, false, false, false, false>,
        &Splatter::splat_tile_typed<T, Quantize, false, false, false, true>,
        &Splatter::splat_tile_typed<T, Quantize, false, false, true, false>,
        &Splatter::splat_tile_typed<T, Quantize, false, false, true, true>,
        &Splatter::splat_tile_typed<T, Quantize, false, true, false, false>,
        &Splatter::splat_tile_typed<T, Quantize, false, true, false, true>,
        &Splatter::splat_tile_typed<T, Quantize, false, true, true, false>,
        &Splatter::splat_tile_typed<T, Quantize, false, true, true, true>,
        &Splatter::splat_tile_typed<T, Quantize, true, false, false, false>,
        &Splatter::splat_tile_typed<T, Quantize, true, false, false, true>,
        &Splatter::splat_tile_typed<T, Quantize, true, false, true, false>,
        &Splatter::splat_tile_typed<T, Quantize, true, false, true, true>,
        &Splatter::splat_tile_typed<T, Quantize, true, true, false, false>,
        &Splatter::splat_tile_typed<T, Quantize, true, true, false, true>,
        &Splatter::splat_tile_typed<T, Quantize, true, true, true, false>,
        &Splatter::splat_tile_typed<T, Quantize, true, true, true, true>};
    return loops[index];
  }

  SampleRecord record(const VoxelItem& it, int x, int y, double r2) const {
    const auto chord = geometry_.chord(camera_.ray(x + 0.5, y + 0.5), it.world, r2);
    SampleRecord rec;
    rec.t0 = float(chord.t_mid - chord.half);
    rec.t1 = float(chord.t_mid + chord.half);
    rec.scalar = it.scalar;
    rec.source = it.source;
    return rec;
  }

  // A splat's terms in the sheet buffer per unit of length / u: its extinction tau (power:
  // -log(1 - a); exponential: a) and its colour's weight, C tau for an unassociated colour
  // C, S tau / a for an associated S (tau / a -> 1 as a -> 0). Opaque splats (a = 1 under
  // the power law: infinite extinction) are kept apart.
  struct SheetTerms {
    double a = 0, tau = 0, colour = 0;
    bool opaque = false;
  };
  SheetTerms sheet_terms(const Material& m) const noexcept {
    SheetTerms t;
    t.a = std::clamp(double(m.a), 0.0, 1.0);
    t.opaque = power_ && t.a >= 1.0;
    if (t.opaque) return t;
    t.tau = power_ ? -std::log1p(-t.a) : t.a;
    const double per_alpha = !power_ ? 1.0 : t.a > 1e-8 ? t.tau / t.a : 1.0 + 0.5 * t.a;
    t.colour = rule_.colors_associated ? per_alpha : t.tau;
    return t;
  }

  // Westover: the splat's optical depth (and the colour integrated with it) is added to the
  // sheet's buffer. For one splat the sheet gives exactly the composite-every-splat
  // contribution (see resolve_sheet).
  void add_to_sheet(TileState& tile, std::size_t p, const VoxelItem& it, const SheetTerms& terms, double length,
                    int x, int y, double r2) const {
    SheetPixel& sp = tile.sheet[p];
    if (!sp.touched) {
      sp.touched = true;
      tile.touched.push_back(std::uint32_t(p));
    }
    const double ratio = length / rule_.unit;
    const double c[3] = {it.m.r, it.m.g, it.m.b};
    if (terms.opaque) {
      sp.opaque += ratio;
      for (int k = 0; k < 3; ++k) sp.co[k] += c[k] * ratio;
    } else {
      sp.w += terms.tau * ratio;
      const double colour = terms.colour * ratio;
      for (int k = 0; k < 3; ++k) sp.cw[k] += c[k] * colour;
    }
    sp.length += length;
    sp.scalar += length * double(it.scalar);
    sp.alpha_raw += length * terms.a;
    if (length > sp.best) sp.best = length, sp.source = it.source;
    if (compositor_.recording()) {
      const auto chord = geometry_.chord(camera_.ray(x + 0.5, y + 0.5), it.world, r2);
      sp.t0 = std::min(sp.t0, chord.t_mid - chord.half);
      sp.t1 = std::max(sp.t1, chord.t_mid + chord.half);
    }
  }

  // Front to back with termination < 1: a pixel that has just passed the threshold (it was
  // not past it, or it would have been culled); when all of a tile's pixels have, the tile
  // takes no more splats. Its pixels would cull every later splat, so the output is the
  // same bits; in a sheet buffer a pixel's opacity changes only when the sheet is resolved,
  // so a tile is only done right after a resolve, with nothing of the sheet pending.
  void count_culled(TileState& tile, const Pixel& px) const noexcept {
    if (!skip_ || !compositor_.culled(px)) return;
    tile.done = ++tile.culled == tile.pixels.size();
  }

  // The sheet's contribution: alpha = 1 - exp(-W), colour = (sum C tau l) alpha / W.
  void resolve_sheet(TileState& tile) const {
    for (std::uint32_t p : tile.touched) {
      SheetPixel& sp = tile.sheet[p];
      Contribution c;
      if (sp.opaque > 0) {
        c.alpha = 1.0;
        c.r = sp.co[0] / sp.opaque, c.g = sp.co[1] / sp.opaque, c.b = sp.co[2] / sp.opaque;
      } else {
        c.alpha = -std::expm1(-sp.w);
        const double k = sp.w > 1e-8 ? c.alpha / sp.w : 1.0 - 0.5 * sp.w;
        c.r = sp.cw[0] * k, c.g = sp.cw[1] * k, c.b = sp.cw[2] * k;
      }
      c.alpha_raw = sp.alpha_raw / sp.length;
      SampleRecord rec;
      if (compositor_.recording()) {
        rec.t0 = float(sp.t0);
        rec.t1 = float(sp.t1);
        rec.scalar = float(sp.scalar / sp.length);
        rec.source = sp.source;
      }
      if (compositor_.add(tile.pixels[p], c, rec)) {
        ++tile.stats.intervals_composited;
        count_culled(tile, tile.pixels[p]);
      }
      sp = SheetPixel{};
    }
    tile.touched.clear();
  }

  footprints::Gaussian kernel_;
  footprints::SplatGeometry geometry_;
  footprints::RadialTable table_;
  IntervalRule rule_;
  double unit_ = 1, radius2_ = 4;
  std::vector<double> inverse_ray_norm_;  // perspective: 1 / |S^-1 r| per pixel
  bool sheets_ = false, power_ = true, scalar_ = true;
  bool skip_ = true;  // skip what adds nothing (empty voxels, macrocells, finished tiles)
  TileLoop tile_loop_ = nullptr;
  lanes::Choice lanes_;          // the lane kernel, when it runs
  lanes::FrameTerms lane_frame_{};
  std::string loop_name_;  // FrameStats::kernel
};

}  // namespace

Frame detail::render_gaussian_splatting(const Spec& spec, const Volume& volume, const RenderOptions& options,
                                        bool skip) {
  check_engine_rules(spec, Engine::Splat);  // specs/spec.hpp: as validate() applies them
  check_volume_rules(spec, volume);
  if (volume.grid() != GridKind::Regular)
    throw Error(ErrorKind::Spec, "scene.volume: a rectilinear grid (Gaussian splatting needs a regular grid: "
                                 "the Gaussians are no partition of unity on uneven spacings)");
  check_brick(spec, volume, options);
  Splatter splatter(spec, volume, options, skip);
  return splatter.render();
}

Frame render_gaussian_splatting(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  return detail::render_gaussian_splatting(spec, volume, options, true);
}

}  // namespace dvrdiff::splat
