#include "raycast/raycaster.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "core/composite.hpp"
#include "core/plan.hpp"
#include "core/preintegrate.hpp"
#include "core/shading.hpp"
#include "raycast/empty_space.hpp"
#include "raycast/macrocells.hpp"
#include "raycast/sampling.hpp"
#include "core/volume_sampler.hpp"

namespace dvrdiff::raycast {
namespace {

constexpr int kTile = 16;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// What one tile produced: records in tile-pixel order and per-pixel counts.
struct TileOutput {
  std::vector<SampleRecord> records;
  std::vector<std::uint32_t> counts;
  FrameStats stats;
};

// Per-thread scratch buffers (reused from ray to ray).
struct Scratch {
  std::vector<double> t;
  std::vector<Interval> intervals;
  std::vector<PointSample> points;
  std::vector<std::uint8_t> evaluated;
  std::vector<Contribution> contributions;
  std::vector<SampleRecord> ray_records;
};

class RayCaster {
 public:
  RayCaster(const Spec& spec, const Volume& volume, const RenderOptions& options, bool specialise)
      : spec_(spec), volume_(volume), plan_(make_plan(spec, options)),
        camera_(spec.view, grid_box(volume), spec.image.width, spec.image.height),
        sampler_(spec, volume, camera_), points_(spec, volume, camera_, plan_) {
    rule_ = IntervalRule::from(spec, points_.colors_associated(), sampler_.voxel_unit());
    mip_ = spec.optical_model == OpticalModel::Mip;
    const ColorIntegration integration = spec.color_lighting.integration;
    const bool integrated = integration == ColorIntegration::Integrated ||
                            integration == ColorIntegration::PreIntegrated;
    if (integration == ColorIntegration::PreIntegrated) preintegrator_.emplace(spec, sampler_.voxel_unit());
    point_mode_ = mip_ || (!integrated && spec.color_lighting.composite_color == CompositeColor::Single);
    with_ends_ = integrated;
    back_to_front_ = spec.color_lighting.direction == CompositingDirection::BackToFront;
    // The classified-colour point loop (levoy, shear-warp, voltx): one interpolated colour
    // per position, composited as it comes, without the general loop's bookkeeping.
    voxel_points_ = specialise && point_mode_ && !mip_ && !back_to_front_ && points_.voxel_pipeline() &&
                    spec.optical_model == OpticalModel::EmissionAbsorption &&
                    rule_.integration != ColorIntegration::Integrated && !rule_.averaging;
    if (volume.grid() == GridKind::Rectilinear && plan_.empty_space) {
      plan_.empty_space = false;
      plan_.empty_space_reason = "rectilinear grids are not mapped into the Embree scene yet";
    }
  }

  const Plan& plan() const noexcept { return plan_; }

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
    const MacrocellGrid grid = build_macrocells(volume_, mo);
    std::vector<std::uint8_t> occupied;
    if (plan_.voxel_classification && points_.classified_by_value()) {
      const bool with_color = plan_.empty_space_needs_zero_color;
      occupied = occupancy(grid, [&](float lo, float hi) { return points_.range_visible(lo, hi, with_color); });
    } else if (plan_.voxel_classification) {
      occupied = occupancy_from_opacity(grid, points_.voxel_visibility(plan_.empty_space_needs_zero_color),
                                        points_.outside_visibility(plan_.empty_space_needs_zero_color));
    } else {
      const bool need_zero_color = plan_.empty_space_needs_zero_color;
      occupied = occupancy(grid, [&](float lo, float hi) {
        return !points_.classifier().transparent_on(lo, hi) ||
               (need_zero_color && !points_.classifier().colorless_on(lo, hi));
      });
    }
    stats.macrocells = occupied.size();
    stats.macrocells_empty = std::size_t(std::count(occupied.begin(), occupied.end(), 0));
    if (stats.macrocells_empty == 0) return;  // nothing to skip: no scene, no queries
    const auto start = Clock::now();
    bounds_.emplace(grid, occupied);
    stats.embree_ms = ms_since(start);
  }

  template <class T, bool Quantize>
  void render_tile(int tx, int ty, Image& image, TileOutput& out, Scratch& s) const;

 private:
  struct Accumulated {
    double r = 0, g = 0, b = 0, a = 0;
  };
  template <class T, bool Quantize>
  Accumulated trace(const dvrdiff::Ray& ray, bool record, Scratch& s, FrameStats& stats) const;
  template <class T, bool Quantize>
  Accumulated trace_voxel_points(const dvrdiff::Ray& ray, bool record, bool skipping, Scratch& s,
                                 FrameStats& stats) const;
  std::uint32_t source_of(const dvrdiff::Ray& ray, double t) const noexcept;

  const Spec& spec_;
  const Volume& volume_;
  Plan plan_;
  Camera camera_;
  Sampler sampler_;
  VolumeSampler points_;
  IntervalRule rule_;
  std::optional<PreIntegrator> preintegrator_;  // PREINT: both ends' scalars make the interval
  std::optional<EmptySpaceBounds> bounds_;
  bool mip_ = false, point_mode_ = false, with_ends_ = true, back_to_front_ = false;
  bool voxel_points_ = false;
};

std::uint32_t RayCaster::source_of(const dvrdiff::Ray& ray, double t) const noexcept {
  const Vec3 p = points_.index_position(ray, t);
  const bool voxel = spec_.reconstruction.data_location == DataLocation::Voxel;
  std::int64_t c[3];
  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = volume_.dims()[a];
    const std::int64_t top = voxel ? n - 1 : std::max<std::int64_t>(n - 2, 0);
    const double x = voxel ? std::floor(p[a] + 0.5) : std::floor(p[a]);
    c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(x), 0, top);
  }
  const std::int64_t nx = voxel ? volume_.dims()[0] : std::max<std::int64_t>(volume_.dims()[0] - 1, 1);
  const std::int64_t ny = voxel ? volume_.dims()[1] : std::max<std::int64_t>(volume_.dims()[1] - 1, 1);
  const std::int64_t id = c[0] + nx * (c[1] + ny * c[2]);
  return id < std::int64_t(kNoSource) ? static_cast<std::uint32_t>(id) : kNoSource;
}

template <class T, bool Quantize>
RayCaster::Accumulated RayCaster::trace(const dvrdiff::Ray& ray, bool record, Scratch& s,
                                        FrameStats& stats) const {
  ++stats.rays;
  s.ray_records.clear();
  double t_in = 0, t_out = 0;
  if (!sampler_.clip(ray, t_in, t_out)) return {};
  ++stats.rays_hit;
  // Non-empty intervals of the ray; everything outside them is exactly transparent.
  bool skipping = false;
  if (bounds_) {
    ++stats.empty_space_queries;
    const Vec3 o = points_.index_position(ray, 0.0);
    const Vec3 d = points_.index_direction(ray);
    bounds_->intervals({o, d}, t_in, t_out, s.intervals);
    skipping = true;
  }
  // With a REG lattice from the entry only the positions near the intervals are made (the
  // same values; runs separated by NaN); otherwise all of them.
  if (skipping && !mip_ && sampler_.random_access())
    stats.samples_skipped += sampler_.positions_near(t_in, t_out, with_ends_, s.intervals, s.t);
  else
    sampler_.positions(ray, t_in, t_out, with_ends_, s.t);
  const std::size_t n = s.t.size();
  if (n == 0) return {};
  if (voxel_points_) return trace_voxel_points<T, Quantize>(ray, record, skipping, s, stats);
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

  const std::size_t segments = point_mode_ ? n : n - 1;
  FrontToBack<T, Quantize> acc;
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
      while (next_interval < s.intervals.size() && s.intervals[next_interval].t1 < t0) ++next_interval;
      const bool live = next_interval < s.intervals.size() && s.intervals[next_interval].t0 <= t1;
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
      if constexpr (Quantize) acc.a = std::nearbyint(acc.a * T(255)) / T(255);
    } else {
      acc.add(c);
    }
    if (back_to_front_) s.contributions.push_back(c);
    if (record && before < plan_.records_alpha) {
      const float scalar = rule_.averaging ? 0.5f * (front.scalar + back.scalar) : front.scalar;
      s.ray_records.push_back({float(t0), float(t1), scalar, float(c.r), float(c.g), float(c.b),
                               float(c.alpha), float(c.alpha_raw), float(acc.a),
                               source_of(ray, 0.5 * (t0 + t1))});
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
      if constexpr (Quantize) a = std::nearbyint(a * T(255)) / T(255);
    }
    return {double(r), double(g), double(b), double(a)};
  }
  return {double(acc.r), double(acc.g), double(acc.b), double(acc.a)};
}

// The general loop of trace() specialised to SINGLE DISC / CONST front-to-back compositing
// of interpolated classified colours: the same positions, skipping, contributions, records
// and termination, in the same order and arithmetic, so the image is bit-identical to it
// (tested against the general loop).
template <class T, bool Quantize>
RayCaster::Accumulated RayCaster::trace_voxel_points(const dvrdiff::Ray& ray, bool record,
                                                     bool skipping, Scratch& s,
                                                     FrameStats& stats) const {
  const std::size_t n = s.t.size();
  const double* t = s.t.data();
  const Interval* intervals = s.intervals.data();
  const std::size_t interval_count = skipping ? s.intervals.size() : 0;
  const double constant = rule_.integration == ColorIntegration::Constant ? rule_.constant : 1.0;
  const bool associated = rule_.equation_associated;
  const bool terminate = plan_.early_termination;
  const double termination = plan_.termination;
  FrontToBack<T, Quantize> acc;
  std::size_t next_interval = 0;
  std::uint64_t samples = 0, composited = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t0 = t[k];
    const double t1 = k + 1 < n ? t[k + 1] : t0;
    if (std::isnan(t0) || std::isnan(t1)) continue;  // between two runs of positions
    if (skipping) {
      while (next_interval < interval_count && intervals[next_interval].t1 < t0) ++next_interval;
      if (!(next_interval < interval_count && intervals[next_interval].t0 <= t1)) {
        ++stats.samples_skipped;
        continue;
      }
    }
    const Material m = points_.voxel_material(ray, t0);
    ++samples;
    // IntervalRule for SINGLE DISC / CONST.
    const double a = std::clamp(double(m.a), 0.0, 1.0);
    const double w = (associated ? 1.0 : a) * constant;
    const Contribution c{m.r * w, m.g * w, m.b * w, a, a};
    if (c.empty()) continue;
    ++composited;
    const double before = double(acc.a);
    acc.add(c);
    if (record && before < plan_.records_alpha)
      s.ray_records.push_back({float(t0), float(t1), std::numeric_limits<float>::quiet_NaN(),
                               float(c.r), float(c.g), float(c.b), float(c.alpha),
                               float(c.alpha_raw), float(acc.a), source_of(ray, 0.5 * (t0 + t1))});
    if (terminate && double(acc.a) >= termination) {
      ++stats.early_terminations;
      break;
    }
  }
  stats.samples += samples;
  stats.intervals_composited += composited;
  return {double(acc.r), double(acc.g), double(acc.b), double(acc.a)};
}

template <class T, bool Quantize>
void RayCaster::render_tile(int tx, int ty, Image& image, TileOutput& out, Scratch& s) const {
  const int w = spec_.image.width, h = spec_.image.height;
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(x0 + kTile, w), y1 = std::min(y0 + kTile, h);
  const int ss = spec_.image.supersampling;
  const bool record = plan_.records;
  out.counts.assign(std::size_t(x1 - x0) * std::size_t(y1 - y0), 0);
  std::size_t p = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++p) {
      Accumulated sum;
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const dvrdiff::Ray ray = camera_.ray(x, y, sx, sy, ss);
          const Accumulated a = trace<T, Quantize>(ray, record, s, out.stats);
          sum.r += a.r;
          sum.g += a.g;
          sum.b += a.b;
          sum.a += a.a;
        }
      const double inv = 1.0 / double(ss * ss);
      image.at(x, y) = {float(sum.r * inv), float(sum.g * inv), float(sum.b * inv), float(sum.a * inv)};
      if (record) {
        out.records.insert(out.records.end(), s.ray_records.begin(), s.ray_records.end());
        out.counts[p] = static_cast<std::uint32_t>(s.ray_records.size());
      }
    }
  out.stats.records += out.records.size();
}

Frame render_with(const Spec& spec, const Volume& volume, const RenderOptions& options,
                  bool specialise) {
  if (spec.algorithm.engine != Engine::Raycast)
    throw Error(ErrorKind::Spec, "algorithm.engine: splat (expected raycast for the ray caster)");
  if (options.records && spec.image.supersampling != 1)
    throw Error(ErrorKind::Spec, "image.supersampling: " + std::to_string(spec.image.supersampling) +
                                     " (expected 1 when sample records are kept: a record "
                                     "belongs to one ray)");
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
    caster.emplace(spec, volume, options, specialise);
    caster->build_empty_space(frame.stats);
  });
  frame.stats.voxels_classified = caster->plan().voxel_classification ? std::uint64_t(volume.sample_count()) : 0;
  frame.stats.setup_ms = ms_since(start);

  const int w = spec.image.width, h = spec.image.height;
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  const std::size_t tiles = std::size_t(tiles_x) * std::size_t(tiles_y);
  frame.image = Image(w, h);
  std::vector<TileOutput> outputs(tiles);
  std::atomic<std::size_t> done{0};
  const OpacityPrecision precision = spec.color_lighting.opacity_precision;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles, 1), [&](const auto& range) {
      Scratch scratch;
      for (std::size_t t = range.begin(); t != range.end(); ++t) {
        const int tx = int(t % std::size_t(tiles_x)), ty = int(t / std::size_t(tiles_x));
        switch (precision) {
          case OpacityPrecision::Float32:
            caster->render_tile<float, false>(tx, ty, frame.image, outputs[t], scratch);
            break;
          case OpacityPrecision::Float64:
            caster->render_tile<double, false>(tx, ty, frame.image, outputs[t], scratch);
            break;
          case OpacityPrecision::Uint8:
            caster->render_tile<float, true>(tx, ty, frame.image, outputs[t], scratch);
            break;
        }
        const std::size_t finished = ++done;
        if (options.progress) options.progress(finished, tiles);
      }
    });
  });

  // Counters add up in tile order; records are gathered in pixel order.
  for (const TileOutput& o : outputs) frame.stats.add_counters(o.stats);
  if (options.records) {
    std::vector<std::vector<SampleRecord>> records(tiles);
    std::vector<std::vector<std::uint32_t>> counts(tiles);
    for (std::size_t t = 0; t < tiles; ++t) {
      records[t] = std::move(outputs[t].records);
      counts[t] = std::move(outputs[t].counts);
    }
    frame.records = SampleRecords::from_tiles(w, h, kTile, records, counts);
  }
  frame.stats.render_ms = ms_since(start);
  return frame;
}

}  // namespace

Frame render(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  return render_with(spec, volume, options, true);
}

Frame detail::render_general_loop(const Spec& spec, const Volume& volume,
                                  const RenderOptions& options) {
  return render_with(spec, volume, options, false);
}

}  // namespace dvrdiff::raycast
