// What the two object-order renderers share (internal to splat/, not installed): the 16 x 16
// tile grid, pixel bounds of a screen box, the nested visibility-order traversal cut into chunks, the
// per-pixel compositor (FB or BF, records), grid-point and sample shading, and the parallel
// driver (drive()) that keeps the output bit-identical for any thread count.
//
// The driver streams the traversal in chunks: each chunk's items (voxels or cells) are
// prepared in parallel (classified, projected), binned to the tiles their screen boxes reach
// in traversal order, and then every tile composites its own items in that order into its
// own pixels. A pixel's work is therefore the same sequence of operations whatever thread
// runs it, and memory stays bounded by a chunk.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "pipeline/camera.hpp"
#include "pipeline/classify.hpp"
#include "pipeline/composite.hpp"
#include "filters/filters.hpp"
#include "model/frame.hpp"
#include "base/lane_math.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/shading.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"
#include "splat/visibility.hpp"

namespace dvrdiff::splat {
struct ProjectionCounts;
}

namespace dvrdiff::splat::detail {

// The renderers with the skipping of what adds nothing (empty voxels and cells, empty
// macrocells, finished tiles) on or off: off is the reference the skipping is tested against
// (images and records bit-identical; splat.hpp's render_without_skipping).
Frame render_gaussian_splatting(const Spec& spec, const Volume& volume, const RenderOptions& options, bool skip);
Frame render_coherent_projection(const Spec& spec, const Volume& volume, const RenderOptions& options,
                                 ProjectionCounts* counts, bool skip);

inline constexpr int kTile = 16;

// The inclusive range of pixel indices whose centres (k + 0.5) lie in [lo, hi], clamped to
// [first, last]; empty (lo > hi) when there are none. Works in double before converting, so
// boxes of any size (or infinite ones) are safe.
struct Span {
  int lo = 0, hi = -1;
  bool empty() const noexcept { return lo > hi; }
};
inline Span pixel_span(double lo, double hi, int first, int last) noexcept {
  if (!(lo <= hi)) return {};  // also NaN
  const double a = std::max(std::ceil(lo - 0.5), double(first));
  const double b = std::min(std::floor(hi - 0.5), double(last));
  if (!(a <= b)) return {};
  return {int(a), int(b)};
}

struct TileGrid {
  int width = 0, height = 0, tiles_x = 0, tiles_y = 0;
  TileGrid(int w, int h) : width(w), height(h), tiles_x((w + kTile - 1) / kTile), tiles_y((h + kTile - 1) / kTile) {}
  std::size_t count() const noexcept { return std::size_t(tiles_x) * std::size_t(tiles_y); }
  // Tiles holding a pixel centre of the box [x0, x1] x [y0, y1] (pixels).
  bool tiles_of(double x0, double x1, double y0, double y1, Span& tx, Span& ty) const noexcept {
    const Span px = pixel_span(x0, x1, 0, width - 1), py = pixel_span(y0, y1, 0, height - 1);
    if (px.empty() || py.empty()) return false;
    tx = {px.lo / kTile, px.hi / kTile};
    ty = {py.lo / kTile, py.hi / kTile};
    return true;
  }
};

// Nested loops over the three axes, outermost first, each axis in its visibility order; the
// position n in [0, size) of the whole traversal maps to grid indices (reversed for BF).
class Traversal {
 public:
  Traversal(const AxisOrder& order, std::array<int, 3> nesting, bool reversed);
  std::int64_t size() const noexcept { return size_; }
  // Grid indices (i, j, k) at traversal position n, and the outermost loop's counter.
  std::array<std::int64_t, 3> at(std::int64_t n, std::int64_t* outer = nullptr) const noexcept {
    if (reversed_) n = size_ - 1 - n;
    const std::int64_t inner = n % count_[2], rest = n / count_[2];
    const std::int64_t mid = rest % count_[1], out = rest / count_[1];
    std::array<std::int64_t, 3> ijk{};
    ijk[std::size_t(nesting_[0])] = order_[std::size_t(nesting_[0])][std::size_t(out)];
    ijk[std::size_t(nesting_[1])] = order_[std::size_t(nesting_[1])][std::size_t(mid)];
    ijk[std::size_t(nesting_[2])] = order_[std::size_t(nesting_[2])][std::size_t(inner)];
    if (outer) *outer = out;
    return ijk;
  }
  const std::array<int, 3>& nesting() const noexcept { return nesting_; }
  const AxisOrder& order() const noexcept { return order_; }
  bool reversed() const noexcept { return reversed_; }

 private:
  AxisOrder order_;
  std::array<int, 3> nesting_;
  std::array<std::int64_t, 3> count_{};
  std::int64_t size_ = 0;
  bool reversed_ = false;
};

// The items a brick's share (RenderOptions::brick) renders, per axis in the order given
// (indices of the brick's volume): the cells between its owned grid lines, or the grid points
// it owns (BrickWindow::owned_lo, owned_hi; on the whole grid's high side the last line
// too), so that every cell or voxel of the whole volume is rendered by one brick. Without a
// brick, `order` as it is.
AxisOrder owned_items(AxisOrder order, const BrickWindow* brick, bool cells);
// Throws what a brick's share cannot render (nothing without options.brick): a rectilinear
// grid (an Input error), records_until (Usage), chained bricks back to front (Spec).
void check_brick(const Spec& spec, const Volume& volume, const RenderOptions& options);

// Macrocells over the items of a traversal (voxels or cells): blocks of kSize items per
// axis, the last one per axis thinner, each empty for this frame or not. Built in parallel,
// one block per task, so the mask does not depend on the threads.
struct MacrocellMask {
  static constexpr std::int64_t kSize = 8;
  std::array<std::int64_t, 3> count{0, 0, 0};  // macrocells per axis
  std::vector<std::uint8_t> empty;              // per macrocell, x fastest
  std::uint64_t empty_count = 0;

  std::size_t index(std::int64_t bi, std::int64_t bj, std::int64_t bk) const noexcept {
    return std::size_t(bi + count[0] * (bj + count[1] * bk));
  }
  // Marks every macrocell of a grid of `items` per axis with is_empty(lo, hi): the first
  // and last item index per axis (inclusive).
  template <class Fn>
  void build(tbb::task_arena& arena, const std::array<std::int64_t, 3>& items, const Fn& is_empty);
};

// The traversal positions to visit, in traversal order, handed out in chunks: every
// position, or with a mask only those of items in non-empty macrocells. The inner loop of
// the traversal crosses the macrocells of its axis in runs of consecutive positions; a run
// of an empty macrocell is passed over whole.
class PositionStream {
 public:
  PositionStream(const Traversal& order, const MacrocellMask* mask);
  // The number of positions the stream hands out in all.
  std::int64_t total() const noexcept { return total_; }
  // Fills `out` with the next positions, at most `max` of them; false when none are left.
  bool next(std::vector<std::int64_t>& out, std::size_t max);

 private:
  struct Run {
    std::int64_t first = 0, last = 0;  // inner-loop positions [first, last)
    std::int64_t block = 0;            // the macrocell index on the inner axis
  };
  // The forward range [first, last) of the next row's run in stream order; false at the end.
  bool advance(std::int64_t& first, std::int64_t& last);
  bool visible(std::int64_t row, const Run& run) const noexcept;

  const Traversal& order_;
  const MacrocellMask* mask_;
  std::vector<Run> runs_;
  std::int64_t rows_ = 0, inner_ = 0, total_ = 0;
  std::int64_t row_ = 0, run_ = 0;  // the cursor, in stream order
  std::int64_t at_ = 0, end_ = 0;   // the current range, in traversal positions
};

// A piece of one pixel's list of records: the list is a chain of chunks, each written once.
struct RecordChunk {
  static constexpr std::size_t kRecords = 8;
  alignas(SampleRecord) unsigned char storage[kRecords * sizeof(SampleRecord)];
  RecordChunk* next = nullptr;
  // Where record k is made (placement new), and the record made there.
  void* slot(std::size_t k) noexcept { return storage + k * sizeof(SampleRecord); }
  const SampleRecord* at(std::size_t k) const noexcept {
    return std::launder(reinterpret_cast<const SampleRecord*>(storage + k * sizeof(SampleRecord)));
  }
};

// Where a tile's pixels take their record chunks from: blocks that never move, so a growing
// list copies nothing (a vector's doubling copied every record about once more and faulted in
// fresh pages for the copy), from 16 KiB growing to 2 MiB, faulted in 64 KiB at a time ahead
// of the writes (take()). One tile's, used by one thread at a time; freed together (clear(),
// or destruction).
class ChunkArena {
 public:
  ChunkArena() = default;
  ChunkArena(const ChunkArena&) = delete;
  ChunkArena& operator=(const ChunkArena&) = delete;
  ~ChunkArena() { clear(); }
  // A new, empty chunk; the budget (null: none) is charged for each block taken.
  RecordChunk* take(RecordBudget* budget);
  void clear() noexcept;

 private:
  struct Block {
    unsigned char* data = nullptr;  // mapped (mmap), page-aligned
    std::size_t bytes = 0;
  };
  std::vector<Block> blocks_;
  std::size_t used_ = 0;       // bytes of the last block in use
  std::size_t populated_ = 0;  // bytes of the last block faulted in (see take())
};

// One pixel of a tile: the colour and opacity so far (double), and its records (`count`
// of them, in the chain from `head`, taken from `chunks`, its tile's arena).
struct Pixel {
  double r = 0, g = 0, b = 0, a = 0;
  RecordChunk* head = nullptr;
  RecordChunk* tail = nullptr;
  ChunkArena* chunks = nullptr;
  std::uint32_t count = 0;
  // With RenderOptions::records_until (`until` > -inf), records past records_alpha are kept
  // when they start before `until` (the given depth, deepened to the ends of the pixel's
  // records up to records_alpha). What was left out: every record starting before
  // `complete_to` was kept (-inf: not known), and the first `prefix` are the first in order.
  float until = -INFINITY, complete_to = INFINITY;
  std::uint32_t prefix = std::numeric_limits<std::uint32_t>::max();  // max: nothing left out
};

// What every tile of the driver holds: its pixels, how many of them are past the
// termination threshold and whether all are (then it takes no more items), its counters.
struct TileBase {
  std::vector<Pixel> pixels;
  ChunkArena chunks;  // the pixels' records
  std::size_t culled = 0;
  bool done = false;
  FrameStats stats;
};

// One compositing step at the opacity precision, in the ray caster's arithmetic
// (raycast/raycaster.cpp, trace()): T is the type the colour and opacity are accumulated in
// (float for float32 and uint8, double for float64), Quantize rounds the opacity to 8 bits
// after the step. A Pixel holds its values in double; under float32 and uint8 they are
// always floats, so loading them into T and storing them back loses nothing.
//
// FB "over": FrontToBack<T, Quantize>::add (pipeline/composite.hpp).
template <class T, bool Quantize>
[[gnu::always_inline]] inline void over(Pixel& p, const Contribution& c) noexcept {
  FrontToBack<T, Quantize> acc{T(p.r), T(p.g), T(p.b), T(p.a)};
  acc.add(c);
  p.r = double(acc.r), p.g = double(acc.g), p.b = double(acc.b), p.a = double(acc.a);
}
// FB emission only: colours add, the opacity accumulates (and is quantized) as in "over".
template <class T, bool Quantize>
[[gnu::always_inline]] inline void emit(Pixel& p, const Contribution& c) noexcept {
  T r = T(p.r), g = T(p.g), b = T(p.b), a = T(p.a);
  r += T(c.r), g += T(c.g), b += T(c.b);
  a += (T(1) - a) * T(c.alpha);
  if constexpr (Quantize) a = quantize_opacity(a);
  p.r = double(r), p.g = double(g), p.b = double(b), p.a = double(a);
}
// BF: c goes under what is there, C = c + (1 - a_c) C (emission: C = c + C).
template <class T, bool Quantize>
[[gnu::always_inline]] inline void under(Pixel& p, const Contribution& c, bool emission) noexcept {
  const T w = T(1) - T(c.alpha);
  const T wc = emission ? T(1) : w;
  T r = T(c.r) + wc * T(p.r), g = T(c.g) + wc * T(p.g), b = T(c.b) + wc * T(p.b);
  T a = T(c.alpha) + w * T(p.a);
  if constexpr (Quantize) a = quantize_opacity(a);
  p.r = double(r), p.g = double(g), p.b = double(b), p.a = double(a);
}
// The opacity accumulated front to back after a record of opacity `alpha`, as over() and
// emit() accumulate it (BF records' accumulated opacity, computed after the fact).
template <class T, bool Quantize>
[[gnu::always_inline]] inline double accumulate(double before, T alpha) noexcept {
  T a = T(before);
  a += (T(1) - a) * alpha;
  if constexpr (Quantize) a = quantize_opacity(a);
  return double(a);
}

// Per-pixel compositing as the spec says, at its opacity precision (float32, float64 or
// uint8, the ray caster's arithmetic for each). FB: "over" in traversal order (emission only adds
// colours; absorption keeps no colour); early termination culls. BF: the traversal runs
// back to front and each contribution goes under what is there, C = c + (1 - a_c) C, which
// is bit for bit the FB contributions composited from the back. Records are kept front to
// back with the FB accumulated opacity, until it reaches records_alpha (BF: after the fact).
class Compositor {
 public:
  Compositor(const Spec& spec, const Plan& plan);

  bool back_to_front() const noexcept { return back_to_front_; }
  bool recording() const noexcept { return records_; }
  // Whether add() would keep a record for the pixel now (build the record only then).
  bool wants_record(const Pixel& p) const noexcept { return wants_record_at(p, p.a); }
  // Makes a tile's pixels, for the image pixels [x0, x1) x [y0, y1), when it has none yet
  // (from zero, or from set_front()'s image).
  void make_pixels(TileBase& tile, int x0, int y0, int x1, int y1) const;
  // Whether the pixel takes no more contributions (FB early termination).
  bool culled(const Pixel& p) const noexcept { return early_termination_ && p.a >= termination_; }
  // The opacity from which culled() holds: the termination threshold, or +inf without early
  // termination (opacities are at most 1 and a NaN compares false, as in culled()).
  double cull_threshold() const noexcept { return early_termination_ ? termination_ : INFINITY; }
  // Whether add() is plain front-to-back "over": no back to front, no emission or
  // absorption model. The typed per-pixel loops inline exactly that arithmetic.
  bool plain_over() const noexcept { return !back_to_front_ && !emission_ && !absorption_; }
  // The opacity precision the pixels are accumulated at.
  OpacityPrecision precision() const noexcept { return precision_; }
  // Composites c (already interval-corrected); `record` is filled in with the colour,
  // opacity and accumulated opacity when records are kept. Returns false for an empty c.
  bool add(Pixel& p, Contribution c, const SampleRecord& record) const {
    if (absorption_) c.r = c.g = c.b = 0;
    if (c.empty()) return false;
    const double before = p.a;
    switch (precision_) {
      case OpacityPrecision::Float32: step<float, false>(p, c); break;
      case OpacityPrecision::Float64: step<double, false>(p, c); break;
      case OpacityPrecision::Uint8: step<float, true>(p, c); break;
    }
    if (!records_) return true;
    if (back_to_front_)
      push_record(p, c, record, p.a);
    else
      keep_record(p, c, before, p.a, record);
    return true;
  }
  // Front to back: what add() keeps of contribution c to pixel p, composited elsewhere (the
  // lane kernels keep the pixels' values in planes), the pixel's opacity `before` and
  // `after` it; `record` as for add(), built where wants_record_at(p, before).
  void keep_record(Pixel& p, const Contribution& c, double before, double after, const SampleRecord& record) const {
    if (before < records_alpha_) {
      push_record(p, c, record, after);
      if (p.until > -INFINITY) p.until = std::max(p.until, record.t1);  // its own alphas' window
    } else if (p.until > -INFINITY && record.t0 < p.until) {
      push_record(p, c, record, after);
    } else {
      // Left out: its depth is known only where a window asked for the record.
      if (p.prefix == std::numeric_limits<std::uint32_t>::max()) p.prefix = p.count;
      p.complete_to = std::min(p.complete_to, p.until > -INFINITY ? record.t0 : -INFINITY);
    }
  }
  // wants_record() for a pixel whose opacity is `a` (held elsewhere).
  bool wants_record_at(const Pixel& p, double a) const noexcept {
    return records_ && (back_to_front_ || a < records_alpha_ || p.until > -INFINITY);
  }
  // Whether finish() changes a pixel's records (BF with records).
  bool finishes() const noexcept { return back_to_front_ && records_; }
  // BF: puts the pixel's records (`list`, in the order kept) front to back and computes their
  // accumulated opacity, keeping in `list` those add() would have kept.
  void finish(Pixel& p, std::vector<SampleRecord>& list) const;
  // Where the growth of the pixels' record lists is charged (the frame's; null: nowhere).
  void set_budget(RecordBudget* budget) noexcept { budget_ = budget; }
  // A chained brick's start (BrickWindow::wait_for_front; image-sized, front to back only):
  // make_pixels() starts every pixel at its value there instead of zero, so that the
  // compositing continues from the bricks in front. Null: from zero.
  void set_front(const Image* front) noexcept { front_ = front; }
  RecordBudget* budget() const noexcept { return budget_; }

 private:
  template <class T, bool Quantize>
  [[gnu::always_inline]] void step(Pixel& p, const Contribution& c) const noexcept {
    if (back_to_front_) under<T, Quantize>(p, c, emission_);
    else if (emission_) emit<T, Quantize>(p, c);
    else over<T, Quantize>(p, c);
  }
  template <class T, bool Quantize>
  void finish_at(Pixel& p, std::vector<SampleRecord>& list) const;
  void push_record(Pixel& p, const Contribution& c, SampleRecord record, double accumulated) const;
  RecordBudget* budget_ = nullptr;
  const Image* front_ = nullptr;

  OpacityPrecision precision_ = OpacityPrecision::Float32;
  bool back_to_front_ = false, emission_ = false, absorption_ = false;
  bool early_termination_ = false, records_ = false;
  double termination_ = 1.0, records_alpha_ = 1.0;
  int width_ = 0;                        // the image's
  const std::vector<float>* until_;      // the plan's records_until (the plan outlives this)
};

// IntervalRule's INTEG contribution of one material over many lengths (a splat at many
// pixels), with the per-material logarithm of the power law taken once: IntervalRule's
// operations on the same values, except that 1 - e^x comes from one_minus_exp
// (base/lane_math.hpp, within 2 ulp of -expm1) so that the SIMD kernels of Gaussian
// splatting (splat/every_splat_lanes.hpp) give the same bits as this rule. Other
// integrations and corrections fall back to the rule itself.
class SplatRule {
 public:
  SplatRule(const IntervalRule& rule, const Material& m) noexcept
      : rule_(&rule), m_(m), a_(std::clamp(double(m.a), 0.0, 1.0)) {
    fast_ = rule.integration == ColorIntegration::Integrated &&
            (rule.correction == OpacityCorrection::Power || rule.correction == OpacityCorrection::Exponential);
    power_ = rule.correction == OpacityCorrection::Power;
    if (fast_ && power_ && a_ > 0.0 && a_ < 1.0) log_keep_ = std::log1p(-a_);
  }
  Contribution operator()(double length) const noexcept {
    if (!fast_) return (*rule_)(m_, m_, length);
    const double ratio = length / rule_->unit;
    double ac;  // corrected_opacity
    if (!(a_ > 0.0) || !(ratio > 0.0)) ac = 0.0;
    else if (!power_) ac = one_minus_exp(-a_ * ratio);
    else if (a_ >= 1.0) ac = 1.0;
    else if (ratio == 1.0) ac = a_;
    else ac = one_minus_exp(ratio * log_keep_);
    double k = ac;
    if (rule_->colors_associated) {  // opacity_ratio
      if (power_ && ratio == 1.0) k = 1.0;
      else if (a_ > 1e-8) k = ac / a_;
      else k = power_ ? ratio * (1.0 + (1.0 - ratio) * a_ / 2.0) : ratio * (1.0 - a_ * ratio / 2.0);
    }
    return {m_.r * k, m_.g * k, m_.b * k, ac, a_};
  }

 private:
  const IntervalRule* rule_;
  Material m_;
  double a_ = 0, log_keep_ = 0;
  bool fast_ = false, power_ = true;
};

// Classification and shading of grid points and of interpolated samples, as the spec says:
// the classifier reads |grad f| in the spec's gradient units, the shader the world-space
// gradient at the point's depth (distance from the image plane). COLOR_OW premultiplies.
class MaterialModel {
 public:
  // With `brick` (a brick's share, RenderOptions::brick), `volume` is that brick and shading
  // takes the whole volume's gradient floor and depths.
  MaterialModel(const Spec& spec, const Volume& volume, const Camera& camera, const Plan& plan,
                const BrickWindow* brick = nullptr);

  const Classifier& classifier() const noexcept { return classifier_; }
  const Plan& plan() const noexcept { return plan_; }
  // Whether the contributions' colours are associated (an AS transfer function or COLOR_OW).
  bool colors_associated() const noexcept { return colors_associated_; }
  // The plan's rule: whether colour counts where opacity is 0 (empty-space bounds).
  bool needs_zero_color() const noexcept { return plan_.empty_space_needs_zero_color; }

  // The skipping rule (docs/splat.md, "Skipping what adds nothing"). A voxel or an interval
  // whose material (classified, shaded, COLOR_OW-weighted) is m contributes exactly nothing
  // to any pixel (no colour, no opacity, no record) when m.a == 0 and either its colour is 0
  // or the compositing multiplies a zero-opacity colour by 0 (INTEG with unassociated
  // colours: C alpha(l) = 0; DISC/CONST with Eq. 4: C alpha = 0; the absorption model drops
  // colour) and the colour is finite (0 times infinity is NaN, which would show).
  bool empty(const Material& m) const noexcept {
    if (m.a != 0) return false;  // also NaN
    if (m.r == 0 && m.g == 0 && m.b == 0) return true;
    return !colour_counts_ && std::isfinite(m.r) && std::isfinite(m.g) && std::isfinite(m.b);
  }
  // Whether a grid point classified as m (before shading and COLOR_OW weighting) is empty
  // after them, decided without its gradient. Shading keeps the opacity; a transparent
  // point's shaded colour is 0 when colours are associated (S = shaded C times alpha = 0) or
  // COLOR_OW weighs them (C alpha = 0), and otherwise Phong's specular term (the light's
  // colour, not the material's) can make it non-zero: then it only adds nothing when the
  // compositing drops a zero-opacity colour. Every such product is of finite values because
  // the frame's shading is bounded (shading_bounded_) and the classified colour is at most
  // kColourBound.
  bool empty_before_shading(const Material& m) const noexcept {
    if (!plan_.shading) return empty(weighted_ ? Material{m.r * m.a, m.g * m.a, m.b * m.a, m.a} : m);
    if (m.a != 0 || !shading_bounded_ || !bounded(m)) return false;
    return classifier_.output_associated() || weighted_ || !colour_counts_;
  }
  // Whether every value in [lo, hi] gives an empty material at every gradient magnitude,
  // after shading and weighting (the same argument as empty_before_shading(), for a range:
  // transparent_on, colorless_on and the frame's bounds on classified colours).
  bool empty_on(double lo, double hi) const noexcept {
    if (!classifier_.transparent_on(lo, hi) || !colours_bounded_ || (plan_.shading && !shading_bounded_)) return false;
    if (!colour_counts_ || weighted_) return true;
    return plan_.shading ? classifier_.output_associated() : classifier_.colorless_on(lo, hi);
  }
  // Whether a zero-opacity colour can reach a pixel (see empty()).
  bool colour_counts() const noexcept { return colour_counts_; }
  // Whether every classified colour is at most kColourBound, and shaded colours stay finite
  // (then empty_on() can decide on value ranges; COLOR pipelines count colour otherwise).
  bool colours_bounded() const noexcept { return colours_bounded_ && (!plan_.shading || shading_bounded_); }

  // The gradient (index units) at an index-space point, by the spec's method.
  Vec3 gradient(const Vec3& p) const noexcept;
  // The gradient at grid point (i, j, k): CENTDIFF there (INTERDIFF reduces to it), or the
  // derivative filter at the integer position.
  Vec3 grid_gradient(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept;
  // Classifies value f with index-space gradient g (read only when the plan has
  // gradients) and shades it at `depth`; COLOR_OW colours come out premultiplied.
  Material material(double f, const Vec3& g, double depth) const noexcept;
  // The material of grid point (i, j, k), or false when it is empty(); computes the gradient
  // only when shading or the classification needs it, and only for points that can be
  // visible (counted in `gradients`). Without `skip`, every point's material (true).
  bool grid_material(std::int64_t i, std::int64_t j, std::int64_t k, Material& out,
                     std::uint64_t& gradients, bool skip = true) const noexcept;
  // The world position of grid point (i, j, k) of the volume: for a brick's share, the whole
  // grid's point (i, j, k) + offset, exactly as the render of the whole volume places it.
  Vec3d world(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
    return {whole_.coordinate(0, i + offset_[0]), whole_.coordinate(1, j + offset_[1]),
            whole_.coordinate(2, k + offset_[2])};
  }
  // Distance of a world point from the image plane.
  double depth(const Vec3d& world) const noexcept {
    return (world[0] - eye_[0]) * forward_[0] + (world[1] - eye_[1]) * forward_[1] +
           (world[2] - eye_[2]) * forward_[2];
  }

 private:
  Material shade(Material m, const Vec3& g, double depth) const noexcept;
  static bool bounded(const Material& m) noexcept {
    return std::fabs(m.r) <= kColourBound && std::fabs(m.g) <= kColourBound && std::fabs(m.b) <= kColourBound;
  }

  // Bounds that keep every product of the skipping argument finite: classified colours,
  // the Phong coefficients, the depth cue 1 / (k1 + k2 d) over the volume's depths and the
  // lights' summed colour, each at most 1e6, keep a shaded colour below 1e30 (float: 3.4e38).
  static constexpr double kColourBound = 1e6;

  const Volume& volume_;
  const Spec& spec_;
  Plan plan_;
  Classifier classifier_;
  Shader shader_;
  Kernel kernel_, derivative_;
  Vec3 inverse_spacing_{1, 1, 1};
  Vec3d eye_{}, forward_{};
  GridGeometry whole_;                            // the whole volume's grid (a brick's share)
  std::array<std::int64_t, 3> offset_{0, 0, 0};  // the brick's place in it
  bool world_units_ = false, weighted_ = false, colors_associated_ = false;
  bool colour_counts_ = true, colours_bounded_ = false, shading_bounded_ = false;
};

// What both renderers hold for a frame before their own parts: the spec, the volume and the
// options they were given, the plan, the camera, the material model, the compositor and the
// tile grid, made in that order. A brick's share (options.brick) places the camera over the
// whole volume's grid, as the render of the whole volume does.
struct FrameParts {
  FrameParts(const Spec& spec, const Volume& volume, const RenderOptions& options)
      : spec_(spec), volume_(volume), options_(options), plan_(make_plan(spec, options, volume.grid())),
        camera_(spec.view, options.brick ? grid_box(options.brick->whole) : grid_box(volume), spec.image.width,
                spec.image.height),
        model_(spec, volume, camera_, plan_, options.brick), compositor_(spec, plan_),
        grid_(spec.image.width, spec.image.height) {}
  const Spec& spec_;
  const Volume& volume_;
  const RenderOptions& options_;
  const Plan plan_;
  Camera camera_;
  MaterialModel model_;
  Compositor compositor_;
  TileGrid grid_;
};

// Coherent projection interpolates a cell's scalars in double from its corners: trilinear
// weights of points clamped to the cell and convex (barycentric) combinations across the
// polygons, so every value lies in the corners' range up to a few rounding errors of
// 2^-53 times the largest corner magnitude. Ranges widen by this much relative to that
// magnitude (10^6 times more) before they are asked whether they are empty.
inline constexpr double kInterpolationPad = 1e-9;

// The smallest distance between neighbouring grid lines (world units): the voxel unit of
// lengths and of the opacity correction.
double voxel_unit(const Volume& volume) noexcept;

// Runs fn(t) for t in [0, n) on the arena, one index at a time.
template <class Fn>
void parallel(tbb::task_arena& arena, std::size_t n, const Fn& fn) {
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const auto& r) {
      for (std::size_t t = r.begin(); t != r.end(); ++t) fn(t);
    });
  });
}

// The driver's loop, the same for voxels and cells. The stream's positions come in chunks of
// at most `chunk`; each chunk's items are prepared in parallel tasks of `block` positions
// (prepare(position, item)), then, serially and in traversal order, binned to the tiles their
// pixel box reaches (box(item, x0, x1, y0, y1): false when the item draws nothing; it may
// also count the item), passing over tiles whose `done` is set; then every tile with items
// draws its bin in parallel (draw(t, bin)), in that order. The budget hears of each chunk
// done, and so does options.progress (of `chunks`).
template <class Item, class Tile, class Prepare, class Box, class Draw>
void drive(tbb::task_arena& arena, PositionStream& stream, std::int64_t chunk, std::int64_t block,
           const TileGrid& grid, std::vector<Tile>& tiles, std::vector<Item>& items,
           RecordBudget& budget, const RenderOptions& options, std::size_t chunks,
           const Prepare& prepare, const Box& box, const Draw& draw) {
  std::vector<std::int64_t> positions;
  std::vector<std::vector<std::uint32_t>> bins(grid.count());
  std::vector<std::size_t> busy;
  std::size_t done = 0;
  while (stream.next(positions, std::size_t(chunk))) {
    const std::int64_t count = std::int64_t(positions.size());
    // Grown, never shrunk: a chunk shorter than the last would otherwise destroy the items
    // past it and the next longer one value-initialise them again (megabytes zeroed per
    // chunk). prepare() sets every field an item of this chunk is read by; the items past
    // `count` are stale and never read.
    if (items.size() < positions.size()) items.resize(positions.size());
    const std::size_t blocks = std::size_t((count + block - 1) / block);
    parallel(arena, blocks, [&](std::size_t b) {
      const std::int64_t b0 = std::int64_t(b) * block, b1 = std::min(count, b0 + block);
      for (std::int64_t m = b0; m < b1; ++m) prepare(positions[std::size_t(m)], items[std::size_t(m)]);
    });
    busy.clear();
    for (std::size_t q = 0; q < std::size_t(count); ++q) {
      double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
      if (!box(items[q], x0, x1, y0, y1)) continue;
      Span tx, ty;
      if (!grid.tiles_of(x0, x1, y0, y1, tx, ty)) continue;
      for (int y = ty.lo; y <= ty.hi; ++y)
        for (int x = tx.lo; x <= tx.hi; ++x) {
          const std::size_t t = std::size_t(y) * std::size_t(grid.tiles_x) + std::size_t(x);
          if (tiles[t].done) continue;  // every pixel past the termination threshold
          if (bins[t].empty()) busy.push_back(t);
          bins[t].push_back(std::uint32_t(q));
        }
    }
    parallel(arena, busy.size(), [&](std::size_t b) {
      const std::size_t t = busy[b];
      draw(t, bins[t]);
      bins[t].clear();
    });
    budget.unit_done();
    if (options.progress) options.progress(++done, chunks);
  }
}

// The worker count of RenderOptions, and a global_control that allows more workers than
// cores when asked (tests run 8 threads on 2 cores).
int thread_count(const RenderOptions& options) noexcept;
std::unique_ptr<tbb::global_control> allow_threads(int threads);

// Calls f(record) for each of the pixel's records, in the order they were kept.
template <class F>
void each_record(const Pixel& p, F&& f) {
  std::uint32_t left = p.count;
  for (const RecordChunk* c = p.head; left > 0; c = c->next) {
    const std::uint32_t n = std::min<std::uint32_t>(left, RecordChunk::kRecords);
    for (std::uint32_t k = 0; k < n; ++k) f(*c->at(k));
    left -= n;
  }
}

// A chained brick (BrickWindow::wait_for_front), once set up: waits for the composite of the
// bricks in front, and makes every tile's pixels from it (compositing continues there),
// counting those already past the termination threshold; with `skip`, a tile of only such
// pixels is done and takes no items. Nothing for other renders. The caller clears the
// compositor's front (set_front(nullptr)) when the frame is done.
template <class Tile>
void start_from_front(const RenderOptions& options, Compositor& compositor, const TileGrid& grid,
                      std::vector<Tile>& tiles, bool skip) {
  if (!options.brick || !options.brick->wait_for_front) return;
  compositor.set_front(&options.brick->front_image(grid.width, grid.height));
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    const int x0 = int(t % std::size_t(grid.tiles_x)) * kTile, y0 = int(t / std::size_t(grid.tiles_x)) * kTile;
    compositor.make_pixels(tiles[t], x0, y0, std::min(x0 + kTile, grid.width), std::min(y0 + kTile, grid.height));
    if (!skip) continue;
    for (const Pixel& px : tiles[t].pixels) tiles[t].culled += compositor.culled(px);
    tiles[t].done = tiles[t].culled == tiles[t].pixels.size();
  }
}

// RenderOptions::rows: the tiles outside the rows asked for are done from the start, so they
// take no items and their pixels stay transparent black without records. Returns how many
// (FrameStats::tiles_terminated does not count them).
template <class Tile>
std::size_t keep_to_rows(const RenderOptions& options, const TileGrid& grid, std::vector<Tile>& tiles) {
  static_assert(kRowAlign % kTile == 0);
  const auto [first, end] = row_window_tiles(options, grid.height, kTile, grid.tiles_x);
  for (std::size_t t = 0; t < tiles.size(); ++t)
    if (t < first || t >= end) tiles[t].done = true;
  return tiles.size() - (end - first);
}

// Writes each tile's pixels to the image and gathers records and counters, tile by tile.
void write_tiles(const TileGrid& grid, const Compositor& compositor,
                 std::vector<std::vector<Pixel>>& tiles, Frame& frame, bool records);

// The frame of both renderers: each tile's counters added to `totals` and its pixels written
// (tile by tile, so the result does not depend on the threads), then the frame-wide counts
// (records, threads, rays) set in `totals`. Tile is any type with `stats` and `pixels`.
template <class Tile>
Frame gather_frame(const TileGrid& grid, const Compositor& compositor, std::vector<Tile>& tiles,
                   FrameStats& totals, int threads, bool records) {
  Frame frame;
  std::vector<std::vector<Pixel>> pixels(tiles.size());
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    totals.add_counters(tiles[t].stats);
    pixels[t] = std::move(tiles[t].pixels);
  }
  write_tiles(grid, compositor, pixels, frame, records);
  totals.records = frame.stats.records;
  totals.threads = threads;
  totals.rays = std::uint64_t(grid.width) * std::uint64_t(grid.height);
  return frame;
}

template <class Fn>
void MacrocellMask::build(tbb::task_arena& arena, const std::array<std::int64_t, 3>& items, const Fn& is_empty) {
  for (int a = 0; a < 3; ++a) count[std::size_t(a)] = (items[std::size_t(a)] + kSize - 1) / kSize;
  empty.assign(std::size_t(count[0] * count[1] * count[2]), 0);
  parallel(arena, empty.size(), [&](std::size_t b) {
    const std::int64_t bi = std::int64_t(b) % count[0], rest = std::int64_t(b) / count[0];
    const std::int64_t bj = rest % count[1], bk = rest / count[1];
    const std::array<std::int64_t, 3> block{bi, bj, bk};
    std::array<std::int64_t, 3> lo{}, hi{};
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = block[a] * kSize;
      hi[a] = std::min(items[a], lo[a] + kSize) - 1;
    }
    empty[b] = is_empty(lo, hi) ? 1 : 0;
  });
  empty_count = std::uint64_t(std::count(empty.begin(), empty.end(), std::uint8_t(1)));
}

}  // namespace dvrdiff::splat::detail
