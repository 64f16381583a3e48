#include "splat/engine_impl.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdlib>
#include <new>
#include <numeric>

#include "filters/reconstruct.hpp"

namespace dvrdiff::splat::detail {

Traversal::Traversal(const AxisOrder& order, std::array<int, 3> nesting, bool reversed)
    : order_(order), nesting_(nesting), reversed_(reversed) {
  size_ = 1;
  for (int n = 0; n < 3; ++n) {
    count_[std::size_t(n)] = std::int64_t(order_[std::size_t(nesting_[std::size_t(n)])].size());
    size_ *= count_[std::size_t(n)];
  }
}

AxisOrder owned_items(AxisOrder order, const BrickWindow* brick, bool cells) {
  if (!brick) return order;
  for (std::size_t a = 0; a < 3; ++a) {
    const std::int64_t lo = brick->owned_lo[a] - brick->offset[a];
    std::int64_t hi = brick->owned_hi[a] - brick->offset[a];  // exclusive
    if (!cells && brick->owned_hi[a] == brick->whole.dims[a] - 1) ++hi;  // the grid's last line
    std::erase_if(order[a], [&](std::int64_t c) { return c < lo || c >= hi; });
  }
  return order;
}

void check_brick(const Spec& spec, const Volume& volume, const RenderOptions& options) {
  if (!options.brick) return;
  if (volume.grid() != GridKind::Regular || options.brick->whole.grid != GridKind::Regular)
    throw Error(ErrorKind::Input, "scene.volume: a rectilinear grid (expected a regular grid in a brick-parallel "
                                  "render)");
  if (!options.records_until.empty())
    throw Error(ErrorKind::Usage, "records_until: set (expected none in a brick-parallel render)");
  if (options.brick->wait_for_front && spec.color_lighting.direction != CompositingDirection::FrontToBack)
    throw Error(ErrorKind::Spec, "color_lighting.direction: BF (expected FB for bricks chained front to back: "
                                 "each pixel continues from the bricks in front)");
}

PositionStream::PositionStream(const Traversal& order, const MacrocellMask* mask) : order_(order), mask_(mask) {
  const auto& nest = order.nesting();
  const auto& inner = order.order()[std::size_t(nest[2])];
  inner_ = std::int64_t(inner.size());
  rows_ = inner_ > 0 ? order.size() / inner_ : 0;
  if (!mask_) {
    runs_.push_back({0, inner_, 0});
    total_ = order.size();
    return;
  }
  for (std::int64_t p = 0; p < inner_; ++p) {
    const std::int64_t block = inner[std::size_t(p)] / MacrocellMask::kSize;
    if (runs_.empty() || runs_.back().block != block) runs_.push_back({p, p, block});
    runs_.back().last = p + 1;
  }
  for (std::int64_t r = 0; r < rows_; ++r)
    for (const Run& run : runs_)
      if (visible(r, run)) total_ += run.last - run.first;
}

bool PositionStream::visible(std::int64_t row, const Run& run) const noexcept {
  if (!mask_) return true;
  const auto& nest = order_.nesting();
  const auto& mid = order_.order()[std::size_t(nest[1])];
  const std::int64_t mids = std::int64_t(mid.size());
  std::array<std::int64_t, 3> block{};
  block[std::size_t(nest[0])] = order_.order()[std::size_t(nest[0])][std::size_t(row / mids)] / MacrocellMask::kSize;
  block[std::size_t(nest[1])] = mid[std::size_t(row % mids)] / MacrocellMask::kSize;
  block[std::size_t(nest[2])] = run.block;
  return mask_->empty[mask_->index(block[0], block[1], block[2])] == 0;
}

bool PositionStream::advance(std::int64_t& first, std::int64_t& last) {
  const bool reversed = order_.reversed();
  const std::int64_t runs = std::int64_t(runs_.size());
  while (row_ < rows_) {
    const std::int64_t r = reversed ? rows_ - 1 - row_ : row_;
    while (run_ < runs) {
      const Run& run = runs_[std::size_t(reversed ? runs - 1 - run_ : run_)];
      ++run_;
      if (visible(r, run)) {
        first = r * inner_ + run.first, last = r * inner_ + run.last;
        return true;
      }
    }
    run_ = 0;
    ++row_;
  }
  return false;
}

bool PositionStream::next(std::vector<std::int64_t>& out, std::size_t max) {
  out.clear();
  while (out.size() < max) {
    if (at_ == end_) {
      std::int64_t first = 0, last = 0;
      if (!advance(first, last)) break;
      // Traversal positions: a reversed traversal runs the forward positions backwards.
      if (order_.reversed()) at_ = order_.size() - last, end_ = order_.size() - first;
      else at_ = first, end_ = last;
    }
    const std::int64_t take = std::min<std::int64_t>(end_ - at_, std::int64_t(max - out.size()));
    for (std::int64_t q = 0; q < take; ++q) out.push_back(at_ + q);
    at_ += take;
  }
  return !out.empty();
}

Compositor::Compositor(const Spec& spec, const Plan& plan)
    : precision_(spec.color_lighting.opacity_precision),
      back_to_front_(spec.color_lighting.direction == CompositingDirection::BackToFront),
      emission_(spec.optical_model == OpticalModel::Emission),
      absorption_(spec.optical_model == OpticalModel::Absorption),
      early_termination_(plan.early_termination), records_(plan.records),
      termination_(plan.termination), records_alpha_(plan.records_alpha), width_(spec.image.width),
      until_(&plan.records_until) {}

// Blocks are mapped anonymous memory whose pages are faulted in 64 KiB at a time ahead of the
// records written there (populate_pages) instead of one 4 KiB page at a time by the writes: a
// page fault costs microseconds under virtualisation, and a frame of 20 M records (800 MB)
// took 200 000 of them. At most 64 KiB a tile is faulted in and not used yet. Not on huge
// pages: a tile's last block would be resident whole (on the MRI head at 256², 160 MB more
// at the peak for 11 % less time).
RecordChunk* ChunkArena::take(RecordBudget* budget) {
  constexpr std::size_t kLargest = std::size_t(2) << 20, kWindow = std::size_t(64) << 10;
  if (blocks_.empty() || blocks_.back().bytes - used_ < sizeof(RecordChunk)) {
    const std::size_t bytes = std::min(kLargest, (std::size_t(16) << 10) << std::min<std::size_t>(blocks_.size(), 7));
    Block b;
    b.bytes = bytes;
    void* mapping = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapping == MAP_FAILED) throw std::bad_alloc();
    b.data = static_cast<unsigned char*>(mapping);
    blocks_.push_back(b);
    used_ = populated_ = 0;
    if (budget) budget->charge(bytes);
  }
  Block& b = blocks_.back();
  if (used_ + sizeof(RecordChunk) > populated_) {
    const std::size_t n = std::min(kWindow, b.bytes - populated_);
    populate_pages(b.data + populated_, n);  // (page-aligned: the block is)
    populated_ += n;
  }
  void* at = b.data + used_;
  used_ += sizeof(RecordChunk);
  return new (at) RecordChunk;
}

void ChunkArena::clear() noexcept {
  for (const Block& b : blocks_) ::munmap(b.data, b.bytes);
  blocks_.clear();
  used_ = populated_ = 0;
}

void Compositor::make_pixels(TileBase& tile, int x0, int y0, int x1, int y1) const {
  std::vector<Pixel>& pixels = tile.pixels;
  if (!pixels.empty()) return;
  pixels.resize(std::size_t(x1 - x0) * std::size_t(y1 - y0));
  if (front_) {  // a chained brick: from the composite of the bricks in front
    std::size_t q = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x, ++q) {
        const Rgba& c = front_->at(x, y);
        pixels[q].r = double(c.r), pixels[q].g = double(c.g), pixels[q].b = double(c.b), pixels[q].a = double(c.a);
      }
  }
  if (!records_) return;
  for (Pixel& p : pixels) p.chunks = &tile.chunks;
  if (until_->empty()) return;
  std::size_t q = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++q) pixels[q].until = (*until_)[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
}

void Compositor::push_record(Pixel& p, const Contribution& c, SampleRecord record, double accumulated) const {
  record.r = float(c.r), record.g = float(c.g), record.b = float(c.b);
  record.alpha = float(c.alpha), record.alpha_raw = float(c.alpha_raw);
  record.accumulated_alpha = float(accumulated);
  const std::size_t k = p.count % RecordChunk::kRecords;
  if (k == 0) {  // a new chunk (the arena charges the budget for its blocks)
    RecordChunk* chunk = p.chunks->take(budget_);
    (p.tail ? p.tail->next : p.head) = chunk;
    p.tail = chunk;
  }
  new (p.tail->slot(k)) SampleRecord(record);
  ++p.count;
}

void Compositor::finish(Pixel& p, std::vector<SampleRecord>& list) const {
  if (!finishes()) return;
  switch (precision_) {
    case OpacityPrecision::Float32: finish_at<float, false>(p, list); break;
    case OpacityPrecision::Float64: finish_at<double, false>(p, list); break;
    case OpacityPrecision::Uint8: finish_at<float, true>(p, list); break;
  }
}

template <class T, bool Quantize>
void Compositor::finish_at(Pixel& p, std::vector<SampleRecord>& list) const {
  std::reverse(list.begin(), list.end());
  // Front to back now: keep what add() would have kept (a filter: past records_alpha a
  // window may keep a later record and not an earlier one). Every record is known here, so
  // what is left out is known exactly.
  double a = 0;
  float until = p.until;
  const bool windowed = until > -INFINITY;
  std::size_t keep = 0;
  for (SampleRecord& r : list) {
    const bool before_alpha = a < records_alpha_;
    a = accumulate<T, Quantize>(a, T(r.alpha));
    if (!before_alpha && !(windowed && r.t0 < until)) {
      if (p.prefix == std::numeric_limits<std::uint32_t>::max()) p.prefix = std::uint32_t(keep);
      p.complete_to = std::min(p.complete_to, r.t0);
      continue;
    }
    SampleRecord kept = r;
    kept.accumulated_alpha = float(a);
    if (before_alpha && windowed) until = std::max(until, kept.t1);
    list[keep++] = kept;
  }
  list.resize(keep);
}

MaterialModel::MaterialModel(const Spec& spec, const Volume& volume, const Camera& camera, const Plan& plan,
                             const BrickWindow* brick)
    : volume_(volume), spec_(spec), plan_(plan), classifier_(spec),
      shader_(spec, camera.forward(),
              brick ? zero_gradient_floor(brick->range, brick->whole) : zero_gradient_floor(volume)),
      kernel_(reconstruction_kernel(spec.reconstruction.interpolation)), eye_(camera.eye()),
      forward_(camera.forward()), whole_(brick ? brick->whole : volume.geometry()) {
  if (brick)
    for (int a = 0; a < 3; ++a) offset_[std::size_t(a)] = brick->offset[std::size_t(a)];
  if (spec.gradient.method == GradientMethod::Filter) derivative_ = derivative_kernel(spec.gradient, kernel_);
  for (int a = 0; a < 3; ++a) inverse_spacing_[a] = 1.0 / volume.spacing()[a];
  world_units_ = spec.gradient.units == GradientUnits::World;
  weighted_ = spec.pipeline_order == PipelineOrder::ColorOpacityWeighted && !classifier_.output_associated();
  colors_associated_ = spec.pipeline_order == PipelineOrder::ColorOpacityWeighted || classifier_.output_associated();

  // The skipping rule's facts about this frame (see empty()): whether a zero-opacity colour
  // reaches a pixel, as IntervalRule and Compositor treat it.
  const ColorLightingSpec& cl = spec.color_lighting;
  colour_counts_ = spec.optical_model != OpticalModel::Absorption &&
                   (cl.integration == ColorIntegration::Integrated ? colors_associated_
                                                                   : cl.equation == CompositingEquation::Associated);
  // Classified colours: the transfer function's and the surfaces' are in [0, 1] (spec
  // validation), a gradient scaling table of colours multiplies them by at most its largest
  // value; an AS transfer function times a surface divides by the opacity (unbounded).
  const ClassificationSpec& c = spec.classification;
  double scale = 1.0;
  if (c.surface.type != SurfaceType::None && c.gradient_scaling_target == ScalingTarget::OpacityAndColor)
    for (const auto& point : c.gradient_scaling) scale = std::max(scale, point[1]);
  colours_bounded_ = scale <= kColourBound && !(c.color_domain == ColorDomain::Associative &&
                                                c.surface.type != SurfaceType::None &&
                                                c.combine != SurfaceCombine::Replace);
  // Shading: c ka + sum over lights of cue (c kd (N.L) + ks (N.H)^n) light, with the depth
  // cue over the lowest depth any point of the volume is shaded at (coherent projection
  // clamps depths at 0, so 0 bounds them too).
  if (plan.shading) {
    const LightingSpec& l = cl.lighting;
    double lowest = 0.0;
    for (int m = 0; m < 8; ++m) {  // (a brick's: the whole volume's corners)
      Vec3d w;
      for (int a = 0; a < 3; ++a) w[a] = whole_.coordinate(a, (m >> a) & 1 ? whole_.dims[a] - 1 : 0);
      lowest = std::min(lowest, depth(w));
    }
    const double denominator = l.depth_cue[0] + l.depth_cue[1] * lowest;
    double lights = 0.0;
    for (const Light& light : spec.scene.lights)
      lights += std::max({light.color[0], light.color[1], light.color[2]});
    shading_bounded_ = denominator > 0 && 1.0 / denominator <= kColourBound && l.ambient <= kColourBound &&
                       l.diffuse <= kColourBound && l.specular <= kColourBound && lights <= kColourBound;
  }
}

Vec3 MaterialModel::gradient(const Vec3& p) const noexcept {
  std::array<float, 3> g{};
  const Boundary b = spec_.gradient.boundary;
  switch (spec_.gradient.method) {
    case GradientMethod::CentralDifference:
      g = centdiff_gradient_trilinear(volume_, p, spec_.gradient.centdiff_scale, b);
      break;
    case GradientMethod::IntermediateDifference: g = interdiff_gradient(volume_, p, b); break;
    case GradientMethod::Filter: g = reconstruct_gradient(volume_, derivative_, kernel_, p, b); break;
  }
  return {g[0], g[1], g[2]};
}

Vec3 MaterialModel::grid_gradient(std::int64_t i, std::int64_t j, std::int64_t k) const noexcept {
  const Vec3 p{double(i), double(j), double(k)};
  if (spec_.gradient.method == GradientMethod::IntermediateDifference) {
    const auto g = centdiff_gradient_trilinear(volume_, p, 0.5, spec_.gradient.boundary);
    return {g[0], g[1], g[2]};
  }
  return gradient(p);
}

Material MaterialModel::shade(Material m, const Vec3& g, double depth) const noexcept {
  if (plan_.shading) {
    const Vec3f gw{float(g[0] * inverse_spacing_[0]), float(g[1] * inverse_spacing_[1]),
                   float(g[2] * inverse_spacing_[2])};
    m = shader_.shade(m, classifier_.output_associated(), gw, depth);
  }
  if (weighted_) m = {m.r * m.a, m.g * m.a, m.b * m.a, m.a};
  return m;
}

Material MaterialModel::material(double f, const Vec3& g, double depth) const noexcept {
  double magnitude = 0;
  if (plan_.gradient_magnitude) {
    const Vec3 u = world_units_ ? Vec3{g[0] * inverse_spacing_[0], g[1] * inverse_spacing_[1], g[2] * inverse_spacing_[2]} : g;
    magnitude = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  }
  return shade(classifier_.classify(f, magnitude), g, depth);
}

bool MaterialModel::grid_material(std::int64_t i, std::int64_t j, std::int64_t k, Material& out,
                                  std::uint64_t& gradients, bool skip) const noexcept {
  const double f = volume_.at(i, j, k);
  const Vec3d w = world(i, j, k);
  if (!skip) {  // everything, as if every voxel could be seen
    Vec3 g{0, 0, 0};
    if (plan_.gradients) {
      g = grid_gradient(i, j, k);
      ++gradients;
    }
    out = material(f, g, depth(w));
    return true;
  }
  if (plan_.gradient_magnitude) {
    if (empty_on(f, f)) return false;  // whatever the gradient
    const Vec3 g = grid_gradient(i, j, k);
    ++gradients;
    out = material(f, g, depth(w));
  } else {
    const Material m = classifier_.classify(f, 0.0);
    if (empty_before_shading(m)) return false;
    Vec3 g{0, 0, 0};
    if (plan_.shading) {
      g = grid_gradient(i, j, k);
      ++gradients;
    }
    out = shade(m, g, plan_.shading ? depth(w) : 0.0);
  }
  return !empty(out);
}

double voxel_unit(const Volume& volume) noexcept {
  double unit = INFINITY;
  for (int a = 0; a < 3; ++a)
    for (std::int64_t i = 0; i + 1 < volume.dims()[a]; ++i)
      unit = std::min(unit, volume.coordinate(a, i + 1) - volume.coordinate(a, i));
  return std::isfinite(unit) ? unit : volume.spacing()[0];
}

int thread_count(const RenderOptions& options) noexcept {
  return options.threads > 0 ? options.threads : int(tbb::this_task_arena::max_concurrency());
}

std::unique_ptr<tbb::global_control> allow_threads(int threads) {
  return std::make_unique<tbb::global_control>(
      tbb::global_control::max_allowed_parallelism,
      std::max<std::size_t>(std::size_t(threads),
                            tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
}

void write_tiles(const TileGrid& grid, const Compositor& compositor, std::vector<std::vector<Pixel>>& tiles,
                 Frame& frame, bool records) {
  frame.image = Image(grid.width, grid.height);
  std::vector<std::uint32_t> counts(records ? std::size_t(grid.width) * std::size_t(grid.height) : 0);
  auto each_pixel = [&](auto&& fn) {
    for (std::size_t t = 0; t < tiles.size(); ++t) {
      if (tiles[t].empty()) continue;  // nothing reached the tile
      const int x0 = int(t % std::size_t(grid.tiles_x)) * kTile, y0 = int(t / std::size_t(grid.tiles_x)) * kTile;
      const int x1 = std::min(x0 + kTile, grid.width), y1 = std::min(y0 + kTile, grid.height);
      std::size_t q = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x, ++q) fn(x, y, tiles[t][q]);
    }
  };
  if (!records) {
    each_pixel([&](int x, int y, Pixel& p) { frame.image.at(x, y) = {float(p.r), float(p.g), float(p.b), float(p.a)}; });
  } else {
    // One copy of every record, appended in image pixel order, each row of tiles' chunks
    // freed and the memory handed back once copied: the frame's list grows as the pixels'
    // lists go, instead of both being held whole at once.
    frame.records_complete_to.assign(counts.size(), INFINITY);
    frame.records_prefix.assign(counts.size(), 0);
    std::uint64_t total = 0;  // at most this many (BF's finish() may keep fewer)
    each_pixel([&](int, int, Pixel& p) { total += p.count; });
    if (compositor.budget()) compositor.budget()->charge_records(total);  // beside the pixels' lists
    std::vector<SampleRecord> all, list;
    all.reserve(total);
    advise_huge_pages(all.data(), total * sizeof(SampleRecord));
    for (int ty = 0; ty < grid.tiles_y; ++ty) {
      const int y0 = ty * kTile, y1 = std::min(y0 + kTile, grid.height);
      for (int y = y0; y < y1; ++y)
        for (int tx = 0; tx < grid.tiles_x; ++tx) {
          std::vector<Pixel>& tile = tiles[std::size_t(ty) * std::size_t(grid.tiles_x) + std::size_t(tx)];
          if (tile.empty()) continue;
          const int x0 = tx * kTile, tw = std::min(x0 + kTile, grid.width) - x0;
          for (int i = 0; i < tw; ++i) {
            Pixel& p = tile[std::size_t(y - y0) * std::size_t(tw) + std::size_t(i)];
            const std::size_t first = all.size();
            if (compositor.finishes()) {
              list.clear();
              each_record(p, [&](const SampleRecord& r) { list.push_back(r); });
              compositor.finish(p, list);
              all.insert(all.end(), list.begin(), list.end());
            } else {
              each_record(p, [&](const SampleRecord& r) { all.push_back(r); });
            }
            const std::size_t at = frame.image.index(x0 + i, y);
            counts[at] = std::uint32_t(all.size() - first);
            frame.records_complete_to[at] = p.complete_to;
            frame.records_prefix[at] = std::min(p.prefix, counts[at]);
            frame.image.at(x0 + i, y) = {float(p.r), float(p.g), float(p.b), float(p.a)};
          }
        }
      for (int tx = 0; tx < grid.tiles_x; ++tx) {
        std::vector<Pixel>& tile = tiles[std::size_t(ty) * std::size_t(grid.tiles_x) + std::size_t(tx)];
        if (!tile.empty() && tile.front().chunks) tile.front().chunks->clear();
      }
      ::malloc_trim(0);
    }
    frame.stats.records = all.size();
    frame.records = SampleRecords::from_counts(grid.width, grid.height, counts, std::move(all));
  }
  for (auto& t : tiles) std::vector<Pixel>().swap(t);
}

}  // namespace dvrdiff::splat::detail
