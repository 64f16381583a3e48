#include "render/bricks.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "base/error.hpp"
#include "filters/filters.hpp"
#include "pipeline/camera.hpp"
#include "pipeline/plan.hpp"
#include "raycast/raycaster.hpp"
#include "splat/splat.hpp"

namespace dvrdiff::bricks {

int ghost_layers(const Spec& spec) {
  const Kernel kernel = reconstruction_kernel(spec.reconstruction.interpolation);
  int gradient = 2;  // central and intermediate differences reach one neighbour; one more for the cell
  if (spec.gradient.method == GradientMethod::Filter)
    gradient = std::max(2, int(std::ceil(derivative_kernel(spec.gradient, kernel).radius())) + 1);
  const SamplingSpec& s = spec.reconstruction.sampling;
  double gap = 1.0;  // CF: a cell face to the next, at most a cell's diagonal (< 2 voxels)
  if (s.pattern == SamplingPattern::Regular) gap = s.step;
  if (s.pattern == SamplingPattern::VolumeSlicing) gap = s.spacing;
  return int(std::ceil(kernel.radius())) + gradient + int(std::ceil(2.0 * std::max(gap, 1.0))) + 2;
}

Split split(const Dims& dims, int count, int ghost, int fixed_axis) {
  if (count < 1) throw Error(ErrorKind::Usage, "bricks: " + std::to_string(count) + " (expected at least 1)");
  Split out;
  // Boxes of grid lines [lo, hi] (cells between them).
  std::function<int(Dims, Dims, int)> cut = [&](Dims lo, Dims hi, int n) -> int {
    const int node = int(out.nodes.size());
    out.nodes.emplace_back();
    if (n == 1) {
      Brick b;
      b.lo = lo;
      b.hi = hi;
      for (int a = 0; a < 3; ++a) {
        b.read_lo[a] = std::max<std::int64_t>(0, lo[a] - ghost);
        b.read_hi[a] = std::min<std::int64_t>(dims[a], hi[a] + 1 + ghost);
      }
      out.nodes[std::size_t(node)].brick = int(out.bricks.size());
      out.bricks.push_back(b);
      return node;
    }
    // The longest axis; on a tie the slower in memory, so that a brick's rows follow each
    // other in the file (a cut on z gives slabs, read in one piece).
    int axis = 2;
    for (int a = 1; a >= 0; --a)
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    if (fixed_axis >= 0 && fixed_axis < 3) axis = fixed_axis;
    const std::int64_t extent = hi[axis] - lo[axis];
    if (extent < 2)
      throw Error(ErrorKind::Usage, "bricks: " + std::to_string(count) + " for a grid of " + std::to_string(dims[0]) +
                                        "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                                        " samples (expected at most one brick per cell: run fewer ranks)");
    const int low_count = n / 2;
    const std::int64_t at = std::clamp<std::int64_t>(lo[axis] + extent * low_count / n, lo[axis] + 1, hi[axis] - 1);
    Dims low_hi = hi, high_lo = lo;
    low_hi[axis] = at;
    high_lo[axis] = at;
    out.nodes[std::size_t(node)].axis = axis;
    out.nodes[std::size_t(node)].at = at;
    const int low = cut(lo, low_hi, low_count);
    const int high = cut(high_lo, hi, n - low_count);
    out.nodes[std::size_t(node)].low = low;
    out.nodes[std::size_t(node)].high = high;
    return node;
  };
  cut({0, 0, 0}, {std::max<std::int64_t>(dims[0] - 1, 0), std::max<std::int64_t>(dims[1] - 1, 0),
                  std::max<std::int64_t>(dims[2] - 1, 0)},
      count);
  return out;
}

int split_axis(const Spec& spec, const GridGeometry& whole) {
  if (spec.algorithm.engine != Engine::Splat || spec.reconstruction.footprint.profile != FootprintProfile::Gaussian)
    return -1;
  const Camera camera(spec.view, grid_box(whole), spec.image.width, spec.image.height);
  return principal_axis(camera.forward(), whole.spacing);
}

std::vector<int> visibility_order(const Split& split, const Spec& spec, const GridGeometry& whole) {
  const Camera camera(spec.view, grid_box(whole), spec.image.width, spec.image.height);
  std::vector<int> order;
  std::function<void(int)> walk = [&](int n) {
    const Split::Node& node = split.nodes[std::size_t(n)];
    if (node.axis < 0) {
      order.push_back(node.brick);
      return;
    }
    // A parallel view sees the low side first when it looks up the axis; a perspective one
    // sees first the side its eye is on.
    const bool low_first = camera.perspective() ? camera.eye()[node.axis] < whole.coordinate(node.axis, node.at)
                                                : camera.forward()[node.axis] > 0;
    walk(low_first ? node.low : node.high);
    walk(low_first ? node.high : node.low);
  };
  walk(0);
  return order;
}

BrickWindow window(const Brick& brick, const GridGeometry& whole, ValueRange range) {
  BrickWindow w;
  w.whole = whole;
  w.range = range;
  for (int a = 0; a < 3; ++a) {
    w.offset[a] = brick.read_lo[a];
    w.owned_lo[a] = brick.lo[a];
    w.owned_hi[a] = brick.hi[a];
    if (brick.lo[a] > 0) w.lo[a] = whole.coordinate(a, brick.lo[a]);
    if (brick.hi[a] < whole.dims[a] - 1) w.hi[a] = whole.coordinate(a, brick.hi[a]);
  }
  return w;
}

Frame render_share(const Spec& spec, const Volume& brick_volume, const Brick& brick, const GridGeometry& whole,
                   ValueRange range, const RenderOptions& options,
                   std::function<const Image*()> wait_for_front) {
  if (spec.algorithm.engine != Engine::Raycast && spec.algorithm.engine != Engine::Splat)
    throw Error(ErrorKind::Spec, "algorithm.engine: " + std::string(enum_name<Engine>(kEngines, spec.algorithm.engine)) +
                                     " (expected raycast or splat: those render one brick of a brick-parallel "
                                     "render)");
  if (whole.grid != GridKind::Regular)
    throw Error(ErrorKind::Input, "scene.volume: a rectilinear grid (expected a regular grid in a brick-parallel "
                                  "render)");
  BrickWindow w = window(brick, whole, range);
  w.wait_for_front = std::move(wait_for_front);
  RenderOptions o = options;
  o.brick = &w;
  o.progress = nullptr;
  // The object-order engine renders the cells between the brick's owned grid lines
  // (coherent projection) or the voxels it owns (Gaussian splatting).
  if (spec.algorithm.engine == Engine::Splat) return splat::render(spec, brick_volume, o);
  return raycast::render(spec, brick_volume, o);
}

namespace {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
T take(std::string_view& in) {
  if (in.size() < sizeof(T)) throw Error(ErrorKind::Internal, "a brick's share: truncated message");
  T v;
  std::memcpy(&v, in.data(), sizeof(T));
  in.remove_prefix(sizeof(T));
  return v;
}

// The counters a share sends, in this order.
constexpr std::uint64_t FrameStats::*kCounters[] = {
    &FrameStats::rays, &FrameStats::rays_hit, &FrameStats::samples, &FrameStats::samples_skipped,
    &FrameStats::intervals_composited, &FrameStats::gradient_evaluations, &FrameStats::voxels_classified,
    &FrameStats::early_terminations, &FrameStats::records, &FrameStats::macrocells,
    &FrameStats::macrocells_empty, &FrameStats::empty_space_queries};

}  // namespace

std::string pack_share(const Frame& share) {
  std::string out;
  put(out, std::uint32_t(share.image.width()));
  put(out, std::uint32_t(share.image.height()));
  if (share.image.pixel_count() > 0)  // (none: a share whose image goes by radix-k)
    out.append(reinterpret_cast<const char*>(share.image.pixels().data()), share.image.pixel_count() * sizeof(Rgba));
  for (auto field : kCounters) put(out, share.stats.*field);
  put(out, share.stats.render_ms);
  put(out, share.stats.setup_ms);
  put(out, share.stats.embree_ms);
  put(out, std::int32_t(share.stats.threads));
  put(out, std::uint32_t(share.stats.kernel.size()));
  out += share.stats.kernel;
  put(out, std::uint8_t(share.records ? 1 : 0));
  if (share.records) {
    const SampleRecords& r = *share.records;
    for (std::size_t p = 0; p < r.pixel_count(); ++p) put(out, std::uint32_t(r.count(p)));
    put(out, std::uint64_t(r.total()));
    if (r.total() > 0) out.append(reinterpret_cast<const char*>(r.records().data()), r.total() * sizeof(SampleRecord));
  }
  return out;
}

Frame unpack_share(std::string_view in, int width, int height) {
  Frame f;
  const auto w = take<std::uint32_t>(in), h = take<std::uint32_t>(in);
  const bool with_image = !(w == 0 && h == 0);  // without: its image went by radix-k
  if (with_image && (int(w) != width || int(h) != height))
    throw Error(ErrorKind::Internal, "a brick's share: a " + std::to_string(w) + "x" + std::to_string(h) +
                                         " image (expected " + std::to_string(width) + "x" + std::to_string(height) + ")");
  if (with_image) f.image = Image(width, height);
  const std::size_t image_bytes = f.image.pixel_count() * sizeof(Rgba);
  if (in.size() < image_bytes) throw Error(ErrorKind::Internal, "a brick's share: truncated image");
  if (image_bytes > 0) std::memcpy(f.image.pixels().data(), in.data(), image_bytes);
  in.remove_prefix(image_bytes);
  for (auto field : kCounters) f.stats.*field = take<std::uint64_t>(in);
  f.stats.render_ms = take<double>(in);
  f.stats.setup_ms = take<double>(in);
  f.stats.embree_ms = take<double>(in);
  f.stats.threads = take<std::int32_t>(in);
  const auto kernel_size = take<std::uint32_t>(in);
  if (in.size() < kernel_size) throw Error(ErrorKind::Internal, "a brick's share: truncated kernel name");
  f.stats.kernel = std::string(in.substr(0, kernel_size));
  in.remove_prefix(kernel_size);
  if (take<std::uint8_t>(in)) {
    std::vector<std::uint32_t> counts(std::size_t(width) * std::size_t(height));
    for (auto& c : counts) c = take<std::uint32_t>(in);
    const auto total = take<std::uint64_t>(in);
    if (in.size() != total * sizeof(SampleRecord)) throw Error(ErrorKind::Internal, "a brick's share: truncated records");
    std::vector<SampleRecord> records(total);
    if (total > 0) std::memcpy(records.data(), in.data(), in.size());
    f.records = SampleRecords::from_counts(width, height, counts, std::move(records));
  } else if (!in.empty()) {
    throw Error(ErrorKind::Internal, "a brick's share: bytes past its end");
  }
  return f;
}

std::vector<int> radix_rounds(int ranks, int radix) {
  if (radix < 2) throw Error(ErrorKind::Usage, "--radix: " + std::to_string(radix) + " (expected at least 2)");
  std::vector<int> rounds;
  int left = ranks;
  while (left > 1) {
    int k = 0;
    for (int f = std::min(radix, left); f >= 2 && k == 0; --f)
      if (left % f == 0) k = f;
    if (k == 0)  // no factor up to the radix: the smallest prime factor, above it
      for (int f = radix + 1; k == 0; ++f)
        if (left % f == 0) k = f;
    rounds.push_back(k);
    left /= k;
  }
  return rounds;
}

int radix_digit(const std::vector<int>& rounds, int position, std::size_t round) {
  for (std::size_t i = 0; i < round; ++i) position /= rounds[i];
  return position % rounds[round];
}

int radix_member(const std::vector<int>& rounds, int position, std::size_t round, int digit) {
  int stride = 1;
  for (std::size_t i = 0; i < round; ++i) stride *= rounds[i];
  return position + (digit - radix_digit(rounds, position, round)) * stride;
}

std::pair<std::size_t, std::size_t> radix_part(const std::vector<int>& rounds, int position, std::size_t done,
                                               std::size_t pixels) {
  std::size_t first = 0, count = pixels;
  for (std::size_t i = 0; i < done; ++i) {
    const std::size_t k = std::size_t(rounds[i]), d = std::size_t(radix_digit(rounds, position, i));
    const std::size_t lo = count * d / k, hi = count * (d + 1) / k;
    first += lo;
    count = hi - lo;
  }
  return {first, count};
}

Image composite_radix(const Spec& spec, const RenderOptions& options, const std::vector<const Image*>& images,
                      const std::vector<int>& rounds) {
  if (images.empty()) throw Error(ErrorKind::Internal, "bricks::composite_radix: no images");
  const int w = images.front()->width(), h = images.front()->height();
  const std::size_t pixels = images.front()->pixel_count();
  // What each position holds: its part of the image, as the part's pixels.
  std::vector<std::vector<Rgba>> held(images.size());
  for (std::size_t p = 0; p < images.size(); ++p) held[p] = images[p]->pixels();
  for (std::size_t i = 0; i < rounds.size(); ++i) {
    const int k = rounds[i];
    std::vector<std::vector<Rgba>> next(images.size());
    for (int p = 0; p < int(images.size()); ++p) {
      // Position p keeps its piece of its part; each member of its group sends it theirs.
      const std::size_t part = radix_part(rounds, p, i, pixels).first;
      const auto [mine, mine_count] = radix_part(rounds, p, i + 1, pixels);
      std::vector<const Rgba*> pieces;
      for (int d = 0; d < k; ++d)
        pieces.push_back(held[std::size_t(radix_member(rounds, p, i, d))].data() + (mine - part));
      next[std::size_t(p)].resize(mine_count);
      composite_pixels(spec, options, pieces, mine_count, next[std::size_t(p)].data());
    }
    held = std::move(next);
  }
  Image out(w, h);
  for (std::size_t p = 0; p < images.size(); ++p) {
    const std::size_t first = radix_part(rounds, int(p), rounds.size(), pixels).first;
    std::copy(held[p].begin(), held[p].end(), out.pixels().begin() + std::ptrdiff_t(first));
  }
  return out;
}

FrameStats combine_stats(const std::vector<Frame>& shares) {
  if (shares.empty()) throw Error(ErrorKind::Internal, "bricks::combine_stats: no shares");
  FrameStats out = shares.front().stats;
  for (std::size_t i = 1; i < shares.size(); ++i) {
    const FrameStats& s = shares[i].stats;
    out.add_counters(s);
    out.voxels_classified += s.voxels_classified;
    out.macrocells += s.macrocells;
    out.macrocells_empty += s.macrocells_empty;
    out.render_ms = std::max(out.render_ms, s.render_ms);
    out.setup_ms = std::max(out.setup_ms, s.setup_ms);
    out.embree_ms = std::max(out.embree_ms, s.embree_ms);
  }
  out.rays = shares.front().stats.rays;
  out.rays_hit = shares.front().stats.rays_hit;
  return out;
}

namespace {

// The compositing of one pixel over the shares, front to back: over (emission adds colour),
// and nothing from behind a share where the pixel's opacity reached the termination
// threshold. step() returns false once the pixel takes nothing more.
struct PixelOver {
  double termination = INFINITY;
  bool emission = false;
  double r = 0, g = 0, b = 0, a = 0;
  bool step(const Rgba& c) noexcept {
    if (a >= termination) return false;  // the ray stopped in front of this share
    const double k = emission ? 1.0 : 1.0 - a;
    r += k * double(c.r);
    g += k * double(c.g);
    b += k * double(c.b);
    a += (1.0 - a) * double(c.a);
    return true;
  }
};

PixelOver pixel_over(const Spec& spec, const RenderOptions& options) {
  const Plan plan = make_plan(spec, options, GridKind::Regular);
  PixelOver o;
  o.termination = plan.early_termination ? plan.termination : INFINITY;
  o.emission = spec.optical_model == OpticalModel::Emission;
  return o;
}

}  // namespace

void composite_pixels(const Spec& spec, const RenderOptions& options, const std::vector<const Rgba*>& shares,
                      std::size_t count, Rgba* out) {
  const PixelOver rule = pixel_over(spec, options);
  for (std::size_t p = 0; p < count; ++p) {
    PixelOver px = rule;
    for (const Rgba* s : shares)
      if (!px.step(s[p])) break;
    out[p] = {float(px.r), float(px.g), float(px.b), float(px.a)};
  }
}

Frame composite(const Spec& spec, std::vector<Frame> shares, const RenderOptions& options, bool chained) {
  if (shares.empty()) throw Error(ErrorKind::Internal, "bricks::composite: no shares");
  const int w = spec.image.width, h = spec.image.height;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  Frame out;
  out.stats = combine_stats(shares);
  if (chained) {  // composited along the chain: the last share holds the image
    out.image = shares.back().image;
  } else {
    out.image = Image(w, h);
    std::vector<const Rgba*> images;
    for (const Frame& s : shares) images.push_back(s.image.pixels().data());
    composite_pixels(spec, options, images, pixels, out.image.pixels().data());
  }
  if (!shares.front().records) return out;
  // Records: concatenated in order. Chained, they are the whole render's already; otherwise
  // their accumulated opacity is counted over the shares in front, those past records_alpha
  // are left out, and none behind where the pixel stopped.
  std::vector<std::uint32_t> counts(pixels, 0);
  std::vector<SampleRecord> kept;
  const PixelOver rule = pixel_over(spec, options);
  for (std::size_t p = 0; p < pixels; ++p) {
    if (chained) {
      for (const Frame& s : shares) {
        const auto list = s.records->pixel(p);
        kept.insert(kept.end(), list.begin(), list.end());
        counts[p] += std::uint32_t(list.size());
      }
      continue;
    }
    PixelOver px = rule;
    for (const Frame& s : shares) {
      const auto list = s.records->pixel(p);
      if (px.a >= px.termination) break;
      const double front = px.a;
      double before = 0;  // the share's own opacity before each record
      for (SampleRecord rec : list) {
        const double global_before = front + (1.0 - front) * before;
        before = double(rec.accumulated_alpha);
        if (!(global_before < options.records_alpha)) break;
        rec.accumulated_alpha = float(front + (1.0 - front) * before);
        kept.push_back(rec);
        ++counts[p];
      }
      px.step(s.image.pixels()[p]);
    }
  }
  out.stats.records = kept.size();
  out.records = SampleRecords::from_counts(w, h, counts, std::move(kept));
  return out;
}

void check_independent(const Spec& spec) {
  if (spec.color_lighting.opacity_precision == OpacityPrecision::Uint8)
    throw Error(ErrorKind::Spec, "color_lighting.opacity_precision: uint8 with independent bricks (expected float32 "
                                 "or float64: 8-bit opacity is rounded after every step of a ray, which depends on "
                                 "every step before; chain the bricks, --brick-termination across, for it)");
}

Frame render_bricks(const Spec& spec, const Volume& whole, int count, const RenderOptions& options, bool chained) {
  if (!chained) check_independent(spec);
  const GridGeometry grid = whole.geometry();
  const Split s = split(whole.dims(), count, ghost_layers(spec), split_axis(spec, grid));
  std::vector<Frame> shares;
  for (int i : visibility_order(s, spec, grid)) {
    const Brick& b = s.bricks[std::size_t(i)];
    // Chained, each brick is set up before it takes the composite in front (as over ranks).
    std::function<const Image*()> front;
    if (chained && !shares.empty()) front = [&shares]() -> const Image* { return &shares.back().image; };
    shares.push_back(
        render_share(spec, crop(whole, b.read_lo, b.read_hi), b, grid, whole.range(), options, std::move(front)));
  }
  return composite(spec, std::move(shares), options, chained);
}

}  // namespace dvrdiff::bricks
