#include "raycast/raycaster.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

#include "pipeline/composite.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/preintegrate.hpp"
#include "pipeline/shading.hpp"
#include "raycast/empty_space.hpp"
#include "raycast/macrocells.hpp"
#include "raycast/sampling.hpp"
#include "pipeline/volume_sampler.hpp"
#include "raycast/trace_stages_impl.hpp"

namespace dvrdiff::raycast {
namespace {

constexpr int kTile = 16;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// What one tile produced: records in tile-pixel order and per-pixel counts.
struct TileOutput {
  std::span<const SampleRecord> records;  // in the frame's RecordArena
  std::vector<std::uint32_t> counts;
  FrameStats stats;
};

// A ray ready to be traced: clipped to the domain, with its non-empty intervals when the
// frame has empty-space bounds (everything outside them is exactly transparent).
struct RayStart {
  dvrdiff::Ray ray;
  double t_in = 0, t_out = 0;
  bool hit = false;       // the ray meets the domain
  bool skipping = false;  // `intervals` holds the ray's non-empty intervals
  std::vector<Interval> intervals;
  // Keep recording past records_alpha until a record ends at or beyond this depth
  // (RenderOptions::records_until; -inf: no).
  double record_until = -INFINITY;
  // REG's jitter (reconstruction.sampling.jitter): the lattice starts at t_in + offset
  // (world units along the ray; 0 without jitter).
  double offset = 0;
  double lattice_start() const noexcept { return offset != 0 ? t_in + offset : t_in; }
  // Where the ray's compositing starts: zero, or for a brick rendered after the bricks in
  // front of it (BrickWindow::wait_for_front), their composite of the pixel.
  Rgba front{};
};

// Per-thread scratch buffers (reused from ray to ray).
struct Scratch {
  std::vector<RayStart> row;  // the rays of one pixel row of a tile
  std::vector<EmptySpaceBounds::Query> queries;
  std::vector<double> t;
  std::vector<PointSample> points;
  std::vector<std::uint8_t> evaluated;
  std::vector<Contribution> contributions;
  // The tile's records so far (warm from tile to tile); the current ray's start at ray_first.
  std::vector<SampleRecord> ray_records;
  std::size_t ray_first = 0;
};

// The cache, emptied first when it holds another volume's contents.
RaycastCache* prepared(RaycastCache* cache, const Volume& volume) {
  if (cache && cache->volume != &volume) {  // the counters go on
    RaycastCache fresh;
    fresh.volume = &volume;
    fresh.voxels.built = cache->voxels.built;
    fresh.voxels.reused = cache->voxels.reused;
    fresh.macrocell_count = cache->macrocell_count;
    fresh.scene_count = cache->scene_count;
    *cache = std::move(fresh);
  }
  return cache;
}

// The grid rays and positions are placed over: the whole volume's (a brick's share of a
// brick-parallel render places them as the whole render does).
GridGeometry whole_grid(const Volume& volume, const RenderOptions& options) {
  return options.brick ? options.brick->whole : volume.geometry();
}

class RayCaster {
 public:
  RayCaster(const Spec& spec, const Volume& volume, const RenderOptions& options, bool specialise,
            RaycastCache* cache)
      : spec_(spec), volume_(volume), plan_(make_plan(spec, options, volume.grid())),
        camera_(spec.view, grid_box(whole_grid(volume, options)), spec.image.width, spec.image.height),
        sampler_(spec, whole_grid(volume, options), camera_), cache_(prepared(cache, volume)),
        points_(spec, volume, camera_, plan_, cache_ ? &cache_->voxels : nullptr, options.brick),
        source_index_(spec, whole_grid(volume, options), options.brick), window_(options.brick) {
    rule_ = IntervalRule::from(spec, points_.colors_associated(), sampler_.voxel_unit());
    mip_ = spec.optical_model == OpticalModel::Mip;
    const ColorIntegration integration = spec.color_lighting.integration;
    const bool integrated = integration == ColorIntegration::Integrated ||
                            integration == ColorIntegration::PreIntegrated;
    if (integration == ColorIntegration::PreIntegrated) preintegrator_.emplace(spec, sampler_.voxel_unit());
    point_mode_ = mip_ || (!integrated && spec.color_lighting.composite_color == CompositeColor::Single);
    with_ends_ = integrated;
    back_to_front_ = spec.color_lighting.direction == CompositingDirection::BackToFront;
    if (spec.reconstruction.sampling.pattern == SamplingPattern::Regular) {
      jitter_ = spec.reconstruction.sampling.jitter;
      jitter_seed_ = spec.reconstruction.sampling.jitter_seed;
    }
    choose_kernel(specialise);
  }

  // The loop this frame runs ("general", or the typed loop's stages) and its tile function.
  const std::string& kernel() const noexcept { return kernel_; }
  void run_tile(int tx, int ty, Image& image, TileOutput& out, Scratch& s) const {
    tile_fn_(*this, tx, ty, image, out, s);
  }

  const Plan& plan() const noexcept { return plan_; }
  // Where the tiles charge their records (kept for the frame; null: not charged).
  void set_budget(RecordBudget* budget) noexcept { budget_ = budget; }
  // Where the tiles keep their records until the frame gathers them.
  void set_arena(RecordArena* arena) noexcept { arena_ = arena; }
  // A chained brick's start, known once the frame is set up (BrickWindow::wait_for_front).
  void set_front(const Image* front) noexcept { front_ = front; }

  void build_empty_space(FrameStats& stats) {
    if (!plan_.empty_space) return;
    MacrocellOptions mo;
    mo.size = spec_.reconstruction.macrocell_size;
    mo.kernel_radius = points_.kernel().radius();
    mo.data_location = spec_.reconstruction.data_location;
    mo.boundary = spec_.reconstruction.boundary;
    const Kernel& k = points_.kernel();
    mo.kernel_zero_at_radius = k.eval(-k.radius()) == 0 && k.eval(k.radius()) == 0;
    mo.overshoot = points_.kernel_has_negative_lobes()
                       ? kernel_overshoot([&k](double x) { return k.eval(x); }, k.radius())
                       : 0.0;
    const MacrocellGrid* grid = nullptr;
    std::optional<MacrocellGrid> own_grid;
    bool ranges_kept = false;
    if (cache_) {
      if (cache_->macrocells && cache_->macrocells->options == mo) {
        ++cache_->macrocell_count.reused;
        ranges_kept = true;
      } else {
        cache_->bounds.reset();  // its boxes came from the old ranges
        cache_->occupancy_valid = false;
        cache_->macrocells.reset();
        cache_->macrocells.emplace(build_macrocells(volume_, mo));
        ++cache_->macrocell_count.built;
      }
      grid = &*cache_->macrocells;
    } else {
      own_grid.emplace(build_macrocells(volume_, mo));
      grid = &*own_grid;
    }
    std::vector<std::uint8_t> occupied;
    // The occupancy of kept classified grid points over kept ranges is the one kept.
    const bool occupancy_kept = cache_ && ranges_kept && plan_.voxel_classification &&
                                !points_.classified_voxels() && cache_->occupancy_valid &&
                                cache_->occupancy_with_color == plan_.empty_space_needs_zero_color;
    if (occupancy_kept) {
      occupied = cache_->occupancy;
    } else if (plan_.voxel_classification && points_.classified_by_value()) {
      const bool with_color = plan_.empty_space_needs_zero_color;
      occupied = occupancy(*grid, [&](float lo, float hi) { return points_.range_visible(lo, hi, with_color); });
    } else if (plan_.voxel_classification) {
      occupied = occupancy_from_opacity(*grid, points_.voxel_visibility(plan_.empty_space_needs_zero_color),
                                        points_.outside_visibility(plan_.empty_space_needs_zero_color));
    } else {
      const bool need_zero_color = plan_.empty_space_needs_zero_color;
      occupied = occupancy(*grid, [&](float lo, float hi) {
        return !points_.classifier().transparent_on(lo, hi) ||
               (need_zero_color && !points_.classifier().colorless_on(lo, hi));
      });
    }
    if (cache_ && !occupancy_kept) {
      cache_->occupancy_valid = plan_.voxel_classification;
      if (plan_.voxel_classification) {
        cache_->occupancy = occupied;
        cache_->occupancy_with_color = plan_.empty_space_needs_zero_color;
      }
    }
    stats.macrocells = occupied.size();
    stats.macrocells_empty = std::size_t(std::count(occupied.begin(), occupied.end(), 0));
    if (stats.macrocells_empty == 0) return;  // nothing to skip: no scene, no queries
    if (cache_ && cache_->bounds && cache_->occupied == occupied) {
      ++cache_->scene_count.reused;
      bounds_ = &*cache_->bounds;
      return;
    }
    const auto start = Clock::now();
    if (cache_) {
      cache_->bounds.reset();
      cache_->bounds.emplace(*grid, occupied);
      cache_->occupied = std::move(occupied);
      ++cache_->scene_count.built;
      bounds_ = &*cache_->bounds;
    } else {
      own_bounds_.emplace(*grid, occupied);
      bounds_ = &*own_bounds_;
    }
    stats.embree_ms = ms_since(start);
  }

  bool classified_voxels() const noexcept { return points_.classified_voxels(); }

  template <class Trace>
  void render_tile(int tx, int ty, Image& image, TileOutput& out, Scratch& s, const Trace& trace) const;

 private:
  using TileFn = void (*)(const RayCaster&, int, int, Image&, TileOutput&, Scratch&);
  void choose_kernel(bool specialise);
  // Whether positions_near() may make the ray's positions: REG from the entry, and with
  // jitter only without the chord's ends (positions_near() does not add the ray's entry
  // before a moved lattice).
  bool near_lattice(const RayStart& r) const noexcept {
    return !window_ && sampler_.random_access() && (r.offset == 0 || !with_ends_);
  }
  // The positions the loop composites, from the first (a point each, or an interval each to
  // the next): n or n - 1 of n positions, and for a brick's share (RenderOptions::brick)
  // those of the owned run. keep_owned() leaves in `t` the run of positions inside the owned
  // box and the next one, which ends the run's last interval and gives its length: the
  // brick in front owns that interval. Positions are sorted and the box is convex, so the
  // owned ones are one run; every brick computes the same positions and the same points from
  // them, so each position has exactly one owner.
  std::size_t keep_owned(const dvrdiff::Ray& ray, std::vector<double>& t) const {
    if (!window_) return point_mode_ ? t.size() : (t.empty() ? 0 : t.size() - 1);
    std::size_t first = t.size(), last = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (owned(ray, t[k])) {
        if (first == t.size()) first = k;
        last = k;
      }
    if (first == t.size()) {
      t.clear();
      return 0;
    }
    const bool next = last + 1 < t.size();
    t.erase(t.begin() + std::ptrdiff_t(last + 1 + (next ? 1 : 0)), t.end());
    t.erase(t.begin(), t.begin() + std::ptrdiff_t(first));
    const std::size_t run = last + 1 - first;
    return next || point_mode_ ? run : run - 1;
  }
  // Whether ray(t) lies in the brick's owned box (RenderOptions::brick; set).
  bool owned(const dvrdiff::Ray& ray, double t) const noexcept {
    for (int a = 0; a < 3; ++a) {
      const double p = ray.origin[a] + t * ray.direction[a];
      if (!(p >= window_->lo[a] && p < window_->hi[a])) return false;
    }
    return true;
  }
  template <class T, bool Quantize>
  void choose_typed();
  template <class T, bool Quantize, class Source>
  void choose_rule(const Source& source, const char* source_name);
  template <class Source, class Rule, class T, bool Quantize, bool Lattice>
  void use_typed(const Source& source, const Rule& rule);

  struct Accumulated {
    double r = 0, g = 0, b = 0, a = 0;
  };
  // What a ray with nothing (more) to composite gives: where it started.
  static Accumulated unchanged(const RayStart& start) noexcept {
    return {double(start.front.r), double(start.front.g), double(start.front.b), double(start.front.a)};
  }
  template <class T, bool Quantize>
  Accumulated trace(const RayStart& start, bool record, Scratch& s, FrameStats& stats) const;
  // Brick: a brick's share (RenderOptions::brick), its positions moved by the brick's
  // offset, its rays starting from the bricks in front and kept to the owned box; a type,
  // so that a render of the whole volume runs the loop without any of it.
  template <class Source, class Rule, class T, bool Quantize, bool Lattice, bool Brick>
  Accumulated trace_typed(const RayStart& start, bool record, Scratch& s, FrameStats& stats,
                          const Source& source, const Rule& rule) const;
  // The record's source: the cell (CELL) or nearest voxel (VOXEL) at t, numbered as
  // SampleRecord::source says. The frame's constants are made once (SourceIndex).
  struct SourceIndex {
    SourceIndex(const Spec& spec, const GridGeometry& whole, const BrickWindow* brick) noexcept;
    std::int64_t offset[3] = {0, 0, 0};  // a brick's place in the whole grid
    double shift = 0;  // VOXEL: 0.5 (the nearest voxel, floor(p + 0.5)); CELL: 0 (the cell, floor(p))
    std::int64_t top[3] = {0, 0, 0};  // the largest cell or voxel index per axis
    std::int64_t nx = 1, ny = 1;      // cells or voxels per row and per column
  };
  [[gnu::always_inline]] std::uint32_t source_of(const dvrdiff::Ray& ray, double t) const noexcept {
    const Vec3 p = points_.index_position(ray, t);
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a) {
      // (p + 0 turns -0 into +0, whose floor converts to the same integer 0.)
      const double x = std::floor(p[a] + source_index_.shift);
      c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(x) + source_index_.offset[a], 0,
                                      source_index_.top[a]);
    }
    const std::int64_t id = c[0] + source_index_.nx * (c[1] + source_index_.ny * c[2]);
    return id < std::int64_t(kNoSource) ? static_cast<std::uint32_t>(id) : kNoSource;
  }
  void begin_rays(std::size_t n, Scratch& s, FrameStats& stats) const;

  const Spec& spec_;
  const Volume& volume_;
  const Plan plan_;  // as make_plan() gives it, so `dvrdiff plan` says what a render does
  Camera camera_;
  Sampler sampler_;
  RaycastCache* cache_ = nullptr;
  VolumeSampler points_;
  IntervalRule rule_;
  std::optional<PreIntegrator> preintegrator_;  // PREINT: both ends' scalars make the interval
  std::optional<EmptySpaceBounds> own_bounds_;
  const EmptySpaceBounds* bounds_ = nullptr;  // own_bounds_ or the cache's; null: no skipping
  bool mip_ = false, point_mode_ = false, with_ends_ = true, back_to_front_ = false;
  TileFn tile_fn_ = nullptr;
  RecordBudget* budget_ = nullptr;
  RecordArena* arena_ = nullptr;
  SourceIndex source_index_;
  const BrickWindow* window_ = nullptr;  // a brick's share, or null
  const Image* front_ = nullptr;  // a chained brick's start (BrickWindow::wait_for_front), or null
  std::string kernel_ = "general";
  double jitter_ = 0;  // REG's jitter and seed (reconstruction.sampling)
  int jitter_seed_ = 0;
  // The typed loop's stages, made once per frame (one of each is used).
  std::variant<std::monostate, stages::VoxelSource<stages::CodedVoxels<std::uint8_t>, true>,
               stages::VoxelSource<stages::CodedVoxels<std::uint16_t>, true>,
               stages::VoxelSource<stages::StoredVoxels, true>, stages::GeneralSource>
      source_;
  std::variant<std::monostate, stages::PointRule<true, true>, stages::PointRule<false, true>,
               stages::PointRule<true, false>, stages::PointRule<false, false>,
               stages::SegmentRule<true, false>, stages::SegmentRule<true, true>,
               stages::SegmentRule<false, true>>
      stage_rule_;
};

RayCaster::SourceIndex::SourceIndex(const Spec& spec, const GridGeometry& whole,
                                    const BrickWindow* brick) noexcept {
  const bool voxel = spec.reconstruction.data_location == DataLocation::Voxel;
  shift = voxel ? 0.5 : 0.0;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = whole.dims[a];
    top[a] = voxel ? n - 1 : std::max<std::int64_t>(n - 2, 0);
    if (brick) offset[a] = brick->offset[a];
  }
  nx = voxel ? whole.dims[0] : std::max<std::int64_t>(whole.dims[0] - 1, 1);
  ny = voxel ? whole.dims[1] : std::max<std::int64_t>(whole.dims[1] - 1, 1);
}

// What every loop needs first, for the first n rays of s.row: counts them, clips each to
// the domain, and asks the empty-space bounds for the non-empty intervals of those that
// meet it, in one Embree stream query for the row.
void RayCaster::begin_rays(std::size_t n, Scratch& s, FrameStats& stats) const {
  s.queries.clear();
  for (std::size_t i = 0; i < n; ++i) {
    RayStart& r = s.row[i];
    ++stats.rays;
    r.skipping = false;
    r.intervals.clear();
    r.hit = sampler_.clip(r.ray, r.t_in, r.t_out);
    if (!r.hit) continue;
    ++stats.rays_hit;
    if (bounds_) {
      ++stats.empty_space_queries;
      r.skipping = true;
      s.queries.push_back({{points_.index_position(r.ray, 0.0), points_.index_direction(r.ray)},
                           r.t_in, r.t_out, &r.intervals});
    }
  }
  if (!s.queries.empty()) bounds_->intervals(s.queries);
}

template <class T, bool Quantize>
RayCaster::Accumulated RayCaster::trace(const RayStart& start, bool record, Scratch& s,
                                        FrameStats& stats) const {
  s.ray_first = s.ray_records.size();
  // (A chained brick's ray that the bricks in front stopped has nothing to add.)
  if (!start.hit || (plan_.early_termination && double(start.front.a) >= plan_.termination)) return unchanged(start);
  const dvrdiff::Ray& ray = start.ray;
  const double t_in = start.t_in, t_out = start.t_out;
  const bool skipping = start.skipping;
  const std::vector<Interval>& ray_intervals = start.intervals;
  // With a REG lattice from the entry only the positions near the intervals are made (the
  // same values; runs separated by NaN); otherwise all of them.
  if (skipping && !mip_ && near_lattice(start))
    stats.samples_skipped += sampler_.positions_near(start.lattice_start(), t_out, with_ends_, ray_intervals, s.t);
  else
    sampler_.positions(ray, t_in, t_out, with_ends_, s.t, start.offset);
  const std::size_t segments = keep_owned(ray, s.t);
  const std::size_t n = s.t.size();
  if (n == 0) return unchanged(start);
  s.points.resize(n);
  s.evaluated.assign(n, 0);
  auto point = [&](std::size_t k) -> const PointSample& {
    if (!s.evaluated[k]) {
      s.points[k] = points_.evaluate(ray, s.t[k], stats);
      s.evaluated[k] = 1;
      ++stats.samples;
    }
    return s.points[k];
  };

  FrontToBack<T, Quantize> acc{T(start.front.r), T(start.front.g), T(start.front.b), T(start.front.a)};
  double covered = -INFINITY;  // the deepest end of a kept record
  std::size_t next_interval = 0;
  s.contributions.clear();
  const bool emission_only = spec_.optical_model == OpticalModel::Emission;
  const bool absorption_only = spec_.optical_model == OpticalModel::Absorption;

  if (mip_) {
    std::size_t best = n;
    float best_key = -INFINITY;
    for (std::size_t k = 0; k < n; ++k) {
      const PointSample& p = point(k);
      const float key = points_.has_scalar() ? p.scalar : p.m.a;
      if (key > best_key) {
        best_key = key;
        best = k;
      }
    }
    if (best == n) return {};
    const PointSample& p = s.points[best];
    const double k = points_.colors_associated() ? 1.0 : p.m.a;
    Contribution c{p.m.r * k, p.m.g * k, p.m.b * k, p.m.a, p.m.a};
    acc.add(c);
    if (record && !c.empty()) {
      s.ray_records.push_back({float(s.t[best]), float(s.t[best]), p.scalar, float(c.r), float(c.g),
                               float(c.b), float(c.alpha), float(c.alpha_raw), float(acc.a),
                               source_of(ray, s.t[best])});
    }
    ++stats.intervals_composited;
    return {double(acc.r), double(acc.g), double(acc.b), double(acc.a)};
  }

  for (std::size_t k = 0; k < segments; ++k) {
    const double t0 = s.t[k];
    const double t1 = k + 1 < n ? s.t[k + 1] : t0;
    if (std::isnan(t0) || std::isnan(t1)) continue;  // between two runs of positions
    if (skipping) {
      // Intervals are sorted and disjoint: advance past those ending before this segment.
      while (next_interval < ray_intervals.size() && ray_intervals[next_interval].t1 < t0) ++next_interval;
      const bool live = next_interval < ray_intervals.size() && ray_intervals[next_interval].t0 <= t1;
      if (!live) {
        ++stats.samples_skipped;
        continue;
      }
    }
    const PointSample& front = point(k);
    const PointSample& back = (rule_.averaging || preintegrator_) && k + 1 < n ? point(k + 1) : front;
    Contribution c = preintegrator_ ? (*preintegrator_)(front.scalar, back.scalar, t1 - t0)
                                    : rule_(front.m, back.m, t1 - t0);
    if (absorption_only) c.r = c.g = c.b = 0;
    if (c.empty()) continue;
    ++stats.intervals_composited;
    const double before = double(acc.a);
    if (emission_only) {
      acc.r += T(c.r);
      acc.g += T(c.g);
      acc.b += T(c.b);
      acc.a += (T(1) - acc.a) * T(c.alpha);
      if constexpr (Quantize) acc.a = quantize_opacity(acc.a);
    } else {
      acc.add(c);
    }
    if (back_to_front_) s.contributions.push_back(c);
    if (record && (before < plan_.records_alpha || covered < start.record_until)) {
      const float scalar = rule_.averaging ? 0.5f * (front.scalar + back.scalar) : front.scalar;
      s.ray_records.push_back({float(t0), float(t1), scalar, float(c.r), float(c.g), float(c.b),
                               float(c.alpha), float(c.alpha_raw), float(acc.a),
                               source_of(ray, 0.5 * (t0 + t1))});
      covered = std::max(covered, double(float(t1)));
    }
    if (plan_.early_termination && double(acc.a) >= plan_.termination) {
      ++stats.early_terminations;
      break;
    }
  }

  if (back_to_front_) {
    // The same contributions, composited from the back: C = c + (1 - a_c) C (emission
    // only: C = c + C, nothing occludes, as front to back).
    T r = 0, g = 0, b = 0, a = 0;
    for (auto it = s.contributions.rbegin(); it != s.contributions.rend(); ++it) {
      const T w = T(1) - T(it->alpha);
      const T wc = emission_only ? T(1) : w;
      r = T(it->r) + wc * r;
      g = T(it->g) + wc * g;
      b = T(it->b) + wc * b;
      a = T(it->alpha) + w * a;
      if constexpr (Quantize) a = quantize_opacity(a);
    }
    return {double(r), double(g), double(b), double(a)};
  }
  return {double(acc.r), double(acc.g), double(acc.b), double(acc.a)};
}

// The typed loop: the general loop of trace() with its frame-constant choices made types
// (raycast/trace_stages_impl.hpp): the same positions, skipping, contributions, records and
// termination, in the same order and arithmetic, so the image and the records are
// bit-identical to it (tested against the general loop for every preset and variant).
template <class Source, class Rule, class T, bool Quantize, bool Lattice, bool Brick>
RayCaster::Accumulated RayCaster::trace_typed(const RayStart& start, bool record, Scratch& s,
                                              FrameStats& stats, const Source& source,
                                              const Rule& rule) const {
  s.ray_first = s.ray_records.size();
  if constexpr (Brick) {
    if (!start.hit || (plan_.early_termination && double(start.front.a) >= plan_.termination)) return unchanged(start);
  } else {
    if (!start.hit) return {};
  }
  const dvrdiff::Ray& ray = start.ray;
  const double t_in = start.t_in, t_out = start.t_out;
  const bool skipping = start.skipping;
  const std::vector<Interval>& ray_intervals = start.intervals;
  const Interval* intervals = ray_intervals.data();
  const std::size_t interval_count = skipping ? ray_intervals.size() : 0;
  // Index-space position of ray(t) (the typed loops run on regular grids only).
  auto position = [&](double t) noexcept __attribute__((always_inline)) {
    if constexpr (Brick)
      return points_.brick_index_position(ray, t);
    else
      return points_.regular_index_position(ray, t);
  };
  FrontToBack<T, Quantize> acc;
  if constexpr (Brick) acc = {T(start.front.r), T(start.front.g), T(start.front.b), T(start.front.a)};
  std::uint64_t samples = 0, composited = 0;
  // The frame's termination and recording as thresholds, so that no flag is tested per
  // sample: +inf never terminates (opacities are at most 1, a NaN compares false), and
  // -inf records nothing (as `record && before < records_alpha` with record false).
  const double termination = plan_.early_termination ? plan_.termination : INFINITY;
  const double records_alpha = record ? plan_.records_alpha : -INFINITY;
  // Past records_alpha, records are kept while the deepest kept one ends before `until`.
  const double until = record ? start.record_until : -INFINITY;
  double covered = -INFINITY;
  // Composites one contribution; false when the ray terminates.
  auto composite = [&](const Contribution& c, double t0, double t1, float scalar) noexcept
      __attribute__((always_inline)) {
    if (c.empty()) return true;
    ++composited;
    const double before = double(acc.a);
    acc.add(c);
    if (before < records_alpha || covered < until) {
      s.ray_records.push_back({float(t0), float(t1), scalar, float(c.r), float(c.g), float(c.b),
                               float(c.alpha), float(c.alpha_raw), float(acc.a),
                               source_of(ray, 0.5 * (t0 + t1))});
      covered = std::max(covered, double(float(t1)));
    }
    if (double(acc.a) >= termination) {
      ++stats.early_terminations;
      return false;
    }
    return true;
  };

  if constexpr (Lattice) {
    static_assert(!Rule::kSegments, "the lattice walk is the point mode's");
    [[maybe_unused]] bool entered = false;  // a brick's share: the walk has reached the owned run
    stages::lattice_walk(start.lattice_start(), t_out, sampler_.nominal_step(), intervals, interval_count, skipping,
                         stats, [&](double t0, double t1) __attribute__((always_inline)) {
                           if constexpr (Brick) {  // only the owned run, which is one (keep_owned)
                             if (!owned(ray, t0)) return !entered;
                             entered = true;
                           }
                           bool skippable;
                           const PointSample p = source.at(ray, t0, position(t0), stats, skippable);
                           ++samples;
                           if (skippable) return true;  // an empty contribution
                           if constexpr (Rule::kUnit && std::is_same_v<T, float> && !Quantize) {
                             // FrontToBack<float, false>::add on the float contribution
                             const auto c = rule.in_float(p.m);
                             if (c.empty()) return true;
                             ++composited;
                             const float before = acc.a;
                             const float w = 1.0f - acc.a;
                             acc.r += w * c.r;
                             acc.g += w * c.g;
                             acc.b += w * c.b;
                             acc.a += w * c.a;
                             if (double(before) < records_alpha || covered < until) {
                               s.ray_records.push_back({float(t0), float(t1), p.scalar, c.r, c.g, c.b, c.a, c.a,
                                                        acc.a, source_of(ray, 0.5 * (t0 + t1))});
                               covered = std::max(covered, double(float(t1)));
                             }
                             if (double(acc.a) >= termination) {
                               ++stats.early_terminations;
                               return false;
                             }
                             return true;
                           } else {
                             return composite(rule(p.m, p.m, t1 - t0), t0, t1, p.scalar);
                           }
                         });
  } else {
    if (skipping && near_lattice(start))
      stats.samples_skipped += sampler_.positions_near(start.lattice_start(), t_out, with_ends_, ray_intervals, s.t);
    else
      sampler_.positions(ray, t_in, t_out, with_ends_, s.t, start.offset);
    std::size_t segments;
    if constexpr (Brick)
      segments = keep_owned(ray, s.t);
    else
      segments = Rule::kSegments ? (s.t.empty() ? 0 : s.t.size() - 1) : s.t.size();
    const std::size_t n = s.t.size();
    const double* t = s.t.data();
    // The last evaluated position: with AVERAGING a segment's back is the next one's front.
    std::size_t cached = std::numeric_limits<std::size_t>::max();
    PointSample cache;
    auto point = [&](std::size_t k) noexcept -> const PointSample& {
      if (k != cached) {
        bool skippable;  // a segment's rule reads more than this sample: composite it anyway
        cache = source.at(ray, t[k], position(t[k]), stats, skippable);
        cached = k;
        ++samples;
      }
      return cache;
    };
    std::size_t next_interval = 0;
    for (std::size_t k = 0; k < segments; ++k) {
      const double t0 = t[k];
      const double t1 = k + 1 < n ? t[k + 1] : t0;
      if (std::isnan(t0) || std::isnan(t1)) continue;  // between two runs of positions
      if (skipping && !stages::live(intervals, interval_count, next_interval, t0, t1)) {
        ++stats.samples_skipped;
        continue;
      }
      const PointSample front = point(k);
      Contribution c;
      float scalar = front.scalar;
      if constexpr (Rule::kNeedsBack) {
        const PointSample& back = point(k + 1);
        c = rule(front.m, back.m, t1 - t0);
        scalar = 0.5f * (front.scalar + back.scalar);
      } else {
        c = rule(front.m, front.m, t1 - t0);
      }
      if (!composite(c, t0, t1, scalar)) break;
    }
  }
  stats.samples += samples;
  stats.intervals_composited += composited;
  return {double(acc.r), double(acc.g), double(acc.b), double(acc.a)};
}

template <class Trace>
void RayCaster::render_tile(int tx, int ty, Image& image, TileOutput& out, Scratch& s,
                            const Trace& trace) const {
  const int w = spec_.image.width, h = spec_.image.height;
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(x0 + kTile, w), y1 = std::min(y0 + kTile, h);
  const int ss = spec_.image.supersampling;
  const bool record = plan_.records;
  const std::vector<float>& until = plan_.records_until;
  out.counts.assign(std::size_t(x1 - x0) * std::size_t(y1 - y0), 0);
  s.ray_records.clear();
  s.ray_first = 0;
  const std::size_t per_pixel = std::size_t(ss) * std::size_t(ss);
  const std::size_t row_rays = std::size_t(x1 - x0) * per_pixel;
  if (s.row.size() < row_rays) s.row.resize(row_rays);
  std::size_t p = 0;
  for (int y = y0; y < y1; ++y) {
    // The row's rays first, so that Embree answers their intervals in one query.
    for (int x = x0, i = 0; x < x1; ++x)
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx, ++i) {
          s.row[std::size_t(i)].ray = camera_.ray(x, y, sx, sy, ss);
          s.row[std::size_t(i)].offset =
              jitter_ > 0 ? jitter_ * jitter_unit(jitter_seed_, x, y, sx, sy) * sampler_.nominal_step() : 0.0;
          s.row[std::size_t(i)].record_until =
              until.empty() ? -INFINITY : double(until[std::size_t(y) * std::size_t(w) + std::size_t(x)]);
          s.row[std::size_t(i)].front = front_ ? front_->at(x, y) : Rgba{};
        }
    begin_rays(row_rays, s, out.stats);
    for (int x = x0; x < x1; ++x, ++p) {
      Accumulated sum;
      for (std::size_t k = 0; k < per_pixel; ++k) {
        const Accumulated a = trace(s.row[std::size_t(x - x0) * per_pixel + k], record, s, out.stats);
        sum.r += a.r;
        sum.g += a.g;
        sum.b += a.b;
        sum.a += a.a;
      }
      const double inv = 1.0 / double(ss * ss);
      image.at(x, y) = {float(sum.r * inv), float(sum.g * inv), float(sum.b * inv), float(sum.a * inv)};
      if (record) {
        out.counts[p] = static_cast<std::uint32_t>(s.ray_records.size() - s.ray_first);
      }
    }
  }
  if (record) {
    if (budget_) budget_->charge_records(s.ray_records.size());
    SampleRecord* kept = arena_->take(s.ray_records.size());  // one exact piece of the frame's arena
    std::uninitialized_copy(s.ray_records.begin(), s.ray_records.end(), kept);
    out.records = {kept, s.ray_records.size()};
  }
  out.stats.records += out.records.size();
}

// One dispatch per frame: the typed loop when every stage of the frame has a type (front
// to back emission-absorption on a regular grid, no pre-integration), the general loop
// otherwise or when asked for (detail::render_general_loop).
void RayCaster::choose_kernel(bool specialise) {
  const OpacityPrecision precision = spec_.color_lighting.opacity_precision;
  const bool typed = specialise && !mip_ && !back_to_front_ && !preintegrator_ &&
                     spec_.optical_model == OpticalModel::EmissionAbsorption &&
                     volume_.grid() == GridKind::Regular;
  auto general = [&]<class T, bool Quantize>() {
    tile_fn_ = [](const RayCaster& rc, int tx, int ty, Image& image, TileOutput& out, Scratch& s) {
      rc.render_tile(tx, ty, image, out, s, [&rc](const RayStart& ray, bool record, Scratch& sc,
                                                  FrameStats& stats) {
        return rc.trace<T, Quantize>(ray, record, sc, stats);
      });
    };
    kernel_ = "general";
  };
  switch (precision) {
    case OpacityPrecision::Float32:
      typed ? choose_typed<float, false>() : general.template operator()<float, false>();
      break;
    case OpacityPrecision::Float64:
      typed ? choose_typed<double, false>() : general.template operator()<double, false>();
      break;
    case OpacityPrecision::Uint8:
      typed ? choose_typed<float, true>() : general.template operator()<float, true>();
      break;
  }
  if (kernel_ != "general") {
    kernel_ += precision == OpacityPrecision::Float32   ? "/fb_float32"
               : precision == OpacityPrecision::Float64 ? "/fb_float64"
                                                        : "/fb_uint8";
  }
}

template <class T, bool Quantize>
void RayCaster::choose_typed() {
  if (points_.voxel_pipeline() && points_.trilinear()) {
    const Dims& n = volume_.dims();
    const VolumeSampler::VoxelColors colors = points_.voxel_colors();
    const std::uint8_t* flags =
        point_mode_ && !rule_.equation_associated ? colors.table_opaque : colors.table_nonzero;
    auto voxel_source = [&](auto voxels) {
      return stages::VoxelSource<decltype(voxels), true>{voxels, &points_, n[0], n[1], n[2],
                                                         std::size_t(n[0]), std::size_t(n[0] * n[1])};
    };
    if (colors.codes8)
      choose_rule<T, Quantize>(voxel_source(stages::CodedVoxels<std::uint8_t>{colors.codes8, colors.table, flags}),
                               "voxels_u8");
    else if (colors.codes16)
      choose_rule<T, Quantize>(voxel_source(stages::CodedVoxels<std::uint16_t>{colors.codes16, colors.table, flags}),
                               "voxels_u16");
    else
      choose_rule<T, Quantize>(voxel_source(stages::StoredVoxels{colors.stored}), "voxels_rgba");
  } else {
    choose_rule<T, Quantize>(stages::GeneralSource{&points_}, "evaluate");
  }
}

template <class T, bool Quantize, class Source>
void RayCaster::choose_rule(const Source& source, const char* source_name) {
  // The lattice walk: REG from the entry, whose positions are never closer than the
  // position list's merge tolerance (a billionth of a voxel).
  const bool lattice = sampler_.random_access() && sampler_.nominal_step() > 1e-6 * sampler_.voxel_unit();
  const std::string walk = lattice ? "lattice" : "list";
  if (point_mode_) {
    const double constant = rule_.integration == ColorIntegration::Constant ? rule_.constant : 1.0;
    auto point = [&](auto rule) {
      if (lattice)
        use_typed<Source, decltype(rule), T, Quantize, true>(source, rule);
      else
        use_typed<Source, decltype(rule), T, Quantize, false>(source, rule);
      kernel_ = walk + "/" + source_name + "/" + decltype(rule)::name();
    };
    if (constant == 1.0) {
      if (rule_.equation_associated)
        point(stages::PointRule<true, true>{constant});
      else
        point(stages::PointRule<false, true>{constant});
    } else {
      if (rule_.equation_associated)
        point(stages::PointRule<true, false>{constant});
      else
        point(stages::PointRule<false, false>{constant});
    }
    return;
  }
  auto segment = [&](auto rule) {
    use_typed<Source, decltype(rule), T, Quantize, false>(source, rule);
    kernel_ = std::string("list/") + source_name + "/" + decltype(rule)::name();
  };
  if (rule_.integration == ColorIntegration::Integrated) {
    if (rule_.averaging)
      segment(stages::SegmentRule<true, true>{rule_});
    else
      segment(stages::SegmentRule<true, false>{rule_});
  } else {
    segment(stages::SegmentRule<false, true>{rule_});  // not SINGLE, so AVERAGING
  }
}

template <class Source, class Rule, class T, bool Quantize, bool Lattice>
void RayCaster::use_typed(const Source& source, const Rule& rule) {
  source_ = source;
  stage_rule_ = rule;
  auto tiles = []<bool Brick>() -> TileFn {
    return [](const RayCaster& rc, int tx, int ty, Image& image, TileOutput& out, Scratch& s) {
      const Source& src = std::get<Source>(rc.source_);
      const Rule& r = std::get<Rule>(rc.stage_rule_);
      rc.render_tile(tx, ty, image, out, s, [&](const RayStart& ray, bool record, Scratch& sc,
                                               FrameStats& stats) {
        return rc.trace_typed<Source, Rule, T, Quantize, Lattice, Brick>(ray, record, sc, stats, src, r);
      });
    };
  };
  tile_fn_ = window_ ? tiles.template operator()<true>() : tiles.template operator()<false>();
}

// A frame whose records may pass their limit first renders a sample of its tiles, spread
// evenly over the image (1 in 64, at least 16), and estimates the frame's records from them,
// so that a frame needing far more than the limit is refused at once instead of after it
// has filled the limit. The sample's tiles are not rendered again: every tile's output is
// the same whenever it runs. Empty when there is no limit or too few tiles to sample.
std::vector<std::size_t> pilot_tiles(const RenderOptions& options, std::size_t tiles) {
  if (!options.records || options.max_record_bytes == 0 || tiles < 256) return {};
  const std::size_t count = std::max<std::size_t>(16, tiles / 64);
  std::vector<std::size_t> pilot;
  for (std::size_t i = 0; i < count; ++i) pilot.push_back((2 * i + 1) * tiles / (2 * count));
  return pilot;
}

// Refuses the frame when the sample's estimate of its records is over the limit: since the
// budget charges the tiles' lists and the gathered frame together, twice the records, the
// frame would pass its limit at half that, so the estimate may be off by a factor of two
// before a frame that fits is refused. Otherwise the render goes on, and the budget stops it
// if it does pass the limit.
void check_pilot_estimate(const RecordBudget& budget, const std::vector<std::size_t>& pilot,
                          const std::vector<TileOutput>& outputs, std::size_t tiles) {
  std::uint64_t records = 0;
  for (std::size_t t : pilot) records += outputs[t].records.size();
  const double estimate = double(records) * double(sizeof(SampleRecord)) * double(tiles) / double(pilot.size());
  if (estimate <= double(budget.limit())) return;
  budget.refuse_estimate(estimate, std::to_string(pilot.size()) + " of " + std::to_string(tiles) +
                                       " tiles spread over the image");
}

Frame render_with(const Spec& spec, const Volume& volume, const RenderOptions& options,
                  bool specialise, RaycastCache* cache) {
  if (spec.algorithm.engine != Engine::Raycast)
    throw Error(ErrorKind::Spec, "algorithm.engine: " + std::string(enum_name<Engine>(kEngines, spec.algorithm.engine)) +
                                     " (expected raycast for the ray caster)");
  check_volume_rules(spec, volume);
  if (options.records && spec.image.supersampling != 1)
    throw Error(ErrorKind::Spec, "image.supersampling: " + std::to_string(spec.image.supersampling) +
                                     " (expected 1 when sample records are kept: a record "
                                     "belongs to one ray)");
  if (options.brick) {
    if (spec.optical_model == OpticalModel::Mip)
      throw Error(ErrorKind::Spec, "optical_model: MIP (expected an optical model that composites: a brick "
                                   "of a brick-parallel render keeps no maximum to combine)");
    if (spec.image.supersampling != 1)
      throw Error(ErrorKind::Spec, "image.supersampling: " + std::to_string(spec.image.supersampling) +
                                       " (expected 1 in a brick-parallel render: bricks composite rays, "
                                       "and a pixel's mean of rays does not composite)");
    if (!options.records_until.empty())
      throw Error(ErrorKind::Usage, "records_until: set (expected none in a brick-parallel render)");
    if (options.brick->wait_for_front && (spec.color_lighting.direction != CompositingDirection::FrontToBack ||
                                          spec.optical_model != OpticalModel::EmissionAbsorption))
      throw Error(ErrorKind::Spec, "color_lighting.direction: bricks chained front to back need front-to-back "
                                   "emission-absorption (each ray continues from the bricks in front)");
  }
  const auto start = Clock::now();
  const int threads = options.threads > 0 ? options.threads
                                          : static_cast<int>(tbb::this_task_arena::max_concurrency());
  // Allow more workers than cores when asked (tests run 8 threads on 2 cores).
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism,
                            std::max<std::size_t>(std::size_t(threads),
                                                  tbb::global_control::active_value(
                                                      tbb::global_control::max_allowed_parallelism)));
  tbb::task_arena arena(threads);
  Frame frame;
  frame.stats.threads = threads;
  std::optional<RayCaster> caster;
  arena.execute([&] {
    caster.emplace(spec, volume, options, specialise, cache);
    caster->build_empty_space(frame.stats);
  });
  frame.stats.voxels_classified = caster->classified_voxels() ? std::uint64_t(volume.sample_count()) : 0;
  frame.stats.setup_ms = ms_since(start);
  if (options.brick && options.brick->wait_for_front)
    caster->set_front(&options.brick->front_image(spec.image.width, spec.image.height));
  frame.stats.kernel = caster->kernel();

  const int w = spec.image.width, h = spec.image.height;
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  const std::size_t tiles = std::size_t(tiles_x) * std::size_t(tiles_y);
  // The tiles of the rows asked for (RenderOptions::rows): [first, end) in row-major order.
  static_assert(kRowAlign % kTile == 0);
  const auto [first, end] = row_window_tiles(options, h, kTile, tiles_x);
  const std::size_t window = end - first;
  frame.image = Image(w, h);
  RecordArena kept_records;  // the tiles' records, until they are gathered
  std::vector<TileOutput> outputs(tiles);
  RecordBudget budget(options.max_record_bytes, window);
  caster->set_budget(&budget);
  caster->set_arena(&kept_records);
  std::atomic<std::size_t> done{0};
  // The tiles to render: `pilot` (ascending) first, then the others.
  std::vector<std::size_t> pilot = pilot_tiles(options, window);
  for (std::size_t& t : pilot) t += first;
  tbb::enumerable_thread_specific<Scratch> scratches;  // warm from tile to tile
  const auto run = [&](std::size_t t, Scratch& scratch) {
    const int tx = int(t % std::size_t(tiles_x)), ty = int(t / std::size_t(tiles_x));
    caster->run_tile(tx, ty, frame.image, outputs[t], scratch);
    budget.unit_done();
    const std::size_t finished = ++done;
    if (options.progress) options.progress(finished, window);
  };
  if (!pilot.empty()) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pilot.size(), 1), [&](const auto& range) {
        Scratch& scratch = scratches.local();
        for (std::size_t i = range.begin(); i != range.end(); ++i) run(pilot[i], scratch);
      });
    });
    check_pilot_estimate(budget, pilot, outputs, window);
  }
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, end, 1), [&](const auto& range) {
      Scratch& scratch = scratches.local();
      for (std::size_t t = range.begin(); t != range.end(); ++t)
        if (!std::binary_search(pilot.begin(), pilot.end(), t)) run(t, scratch);
    });
  });

  // Counters add up in tile order; records are gathered in pixel order.
  for (const TileOutput& o : outputs) frame.stats.add_counters(o.stats);
  if (options.records) {
    std::vector<std::span<const SampleRecord>> records(tiles);
    std::vector<std::vector<std::uint32_t>> counts(tiles);
    std::size_t total = 0;
    for (const TileOutput& o : outputs) total += o.records.size();
    budget.charge_records(total);  // the frame's list, beside the tiles' until it is made
    for (std::size_t t = 0; t < tiles; ++t) {
      records[t] = outputs[t].records;
      counts[t] = std::move(outputs[t].counts);
      if (t < first || t >= end) {  // outside the rows: no records
        const int tx = int(t % std::size_t(tiles_x)), ty = int(t / std::size_t(tiles_x));
        counts[t].assign(std::size_t(std::min(kTile, w - tx * kTile)) * std::size_t(std::min(kTile, h - ty * kTile)), 0);
      }
    }
    frame.records = SampleRecords::from_tiles(w, h, kTile, records, counts);
  }
  frame.stats.render_ms = ms_since(start);
  return frame;
}

}  // namespace

Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options,
             RaycastCache* cache) {
  return render_with(spec, volume, options, true, cache);
}

Frame detail::render_general_loop(const Spec& spec, const Volume& volume,
                                  const RenderOptions& options) {
  return render_with(spec, volume, options, false, nullptr);
}

}  // namespace dvrdiff::raycast
