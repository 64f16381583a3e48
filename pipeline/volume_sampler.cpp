#include "pipeline/volume_sampler.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "filters/reconstruct.hpp"
#include "base/vec_math.hpp"

namespace dvrdiff {
namespace {


// Fractional index of world coordinate w on a rectilinear axis (linear between lines,
// extrapolated with the end spacings beyond them).
double rectilinear_index(const std::vector<double>& c, double w) noexcept {
  const std::size_t n = c.size();
  if (n == 1) return 0.0;
  auto it = std::upper_bound(c.begin(), c.end(), w);
  std::size_t i = it == c.begin() ? 0 : std::size_t(it - c.begin()) - 1;
  i = std::min(i, n - 2);
  return double(i) + (w - c[i]) / (c[i + 1] - c[i]);
}

bool visible(const Material& m, bool with_color) noexcept {
  return m.a != 0 || (with_color && (m.r != 0 || m.g != 0 || m.b != 0));
}

}  // namespace

VolumeSampler::VolumeSampler(const Spec& spec, const Volume& volume, const Camera& camera,
                             const Plan& plan, VoxelCache* cache, const BrickWindow* brick)
    : spec_(spec), volume_(volume), plan_(plan), classifier_(spec),
      shader_(spec, camera.forward(),
              brick ? zero_gradient_floor(brick->range, brick->whole) : zero_gradient_floor(volume)),
      kernel_(reconstruction_kernel(spec.reconstruction.interpolation)),
      gradient_method_(spec.gradient.method), boundary_(spec.reconstruction.boundary),
      gradient_boundary_(spec.gradient.boundary),
      world_gradient_units_(spec.gradient.units == GradientUnits::World),
      eye_(camera.eye()), forward_(camera.forward()) {
  if (gradient_method_ == GradientMethod::Filter) derivative_ = derivative_kernel(spec.gradient, kernel_);
  tent_ = kernel_.pieces == 2 && kernel_.start == -1.0 && kernel_.degree == 1 &&
          kernel_.eval(0.0) == 1.0 && kernel_.eval(0.5) == 0.5;
  for (double x = kernel_.start; x < kernel_.start + kernel_.pieces; x += 1.0 / 64)
    if (kernel_.eval(x) < 0) negative_lobes_ = true;
  for (int a = 0; a < 3; ++a) {
    inverse_spacing_[a] = 1.0 / volume.spacing()[a];
    origin_[a] = brick ? brick->whole.origin[a] : volume.origin()[a];
    index_offset_[a] = brick ? double(brick->offset[a]) : 0.0;
  }
  voxel_pipeline_ = spec.pipeline_order != PipelineOrder::Data;
  colors_associated_ = spec.pipeline_order == PipelineOrder::ColorOpacityWeighted ||
                       classifier_.output_associated();
  if (voxel_pipeline_) {
    if (cache) {
      if (cache->volume != &volume) {  // another volume: nothing of the old one applies
        const std::uint64_t built = cache->built, reused = cache->reused;
        *cache = VoxelCache{};
        cache->volume = &volume;
        cache->built = built;
        cache->reused = reused;
      }
      cv_ = &cache->voxels;
      VoxelKey key = voxel_key(camera);
      if (cache->key && *cache->key == key) {
        ++cache->reused;
        return;
      }
      cache->key.reset();  // until the new classification is complete
      classify_voxels();
      cache->key = std::move(key);
      ++cache->built;
    } else {
      classify_voxels();
    }
    classified_ = true;
    // A padded grid point (zero boundary) holds the value 0, classified like any other.
    const Material m = classify_and_shade(0.0f, {0, 0, 0}, 0.0);
    const bool weight = spec.pipeline_order == PipelineOrder::ColorOpacityWeighted &&
                        !classifier_.output_associated();
    cv_->outside = weight ? std::array<float, 4>{m.r * m.a, m.g * m.a, m.b * m.a, m.a}
                          : std::array<float, 4>{m.r, m.g, m.b, m.a};
  }
}

VoxelKey VolumeSampler::voxel_key(const Camera& camera) const {
  VoxelKey k;
  k.classification = spec_.classification;
  k.pipeline_order = spec_.pipeline_order;
  k.gradients = plan_.gradients;
  k.shading = plan_.shading;
  if (k.gradients) {
    k.gradient = spec_.gradient;
    k.interpolation = spec_.reconstruction.interpolation;
  }
  if (k.shading) {
    k.color_lighting = spec_.color_lighting;
    k.lights = spec_.scene.lights;
    k.eye = camera.eye();
    k.forward = camera.forward();
  }
  return k;
}

Vec3 VolumeSampler::rectilinear_position(const Ray& ray, double t) const noexcept {
  Vec3 p;
  for (int a = 0; a < 3; ++a)
    p[a] = rectilinear_index(volume_.coordinates()[a], ray.origin[a] + t * ray.direction[a]);
  return p;
}

Vec3 VolumeSampler::index_direction(const Ray& ray) const noexcept {
  return {ray.direction[0] * inverse_spacing_[0], ray.direction[1] * inverse_spacing_[1],
          ray.direction[2] * inverse_spacing_[2]};
}

Vec3 VolumeSampler::gradient(const Vec3& p) const noexcept {
  std::array<float, 3> g{};
  switch (gradient_method_) {
    case GradientMethod::CentralDifference:
      g = centdiff_gradient_trilinear(volume_, p, spec_.gradient.centdiff_scale, gradient_boundary_);
      break;
    case GradientMethod::IntermediateDifference:
      g = interdiff_gradient(volume_, p, gradient_boundary_);
      break;
    case GradientMethod::Filter:
      g = reconstruct_gradient(volume_, derivative_, kernel_, p, gradient_boundary_);
      break;
  }
  return {g[0], g[1], g[2]};
}

Material VolumeSampler::classify_and_shade(float f, const Vec3& g, double depth) const noexcept {
  const Vec3 gw{g[0] * inverse_spacing_[0], g[1] * inverse_spacing_[1], g[2] * inverse_spacing_[2]};
  const Vec3& gm = world_gradient_units_ ? gw : g;
  const double magnitude = std::sqrt(gm[0] * gm[0] + gm[1] * gm[1] + gm[2] * gm[2]);
  Material m = classifier_.classify(f, magnitude);
  if (plan_.shading)
    m = shader_.shade(m, classifier_.output_associated(), {float(gw[0]), float(gw[1]), float(gw[2])}, depth);
  return m;
}

void VolumeSampler::classify_voxels() {
  const Dims& n = volume_.dims();
  const bool weighted = spec_.pipeline_order == PipelineOrder::ColorOpacityWeighted;
  const bool associated = classifier_.output_associated();
  const double scale = spec_.gradient.centdiff_scale;
  // Integer data without gradients or shading (integer samples, or float32 ones that are all
  // integers): every grid point of one value classifies the same, so classify each value once
  // (the same function, the same result).
  const ValueRange range = volume_.range();
  if (!plan_.gradients && volume_.integral() && range.max - range.min <= 65535.0f) {
    // Grid points are then looked up through the table instead of being stored.
    ClassifiedVoxels& cv = *cv_;
    cv.voxels.clear();
    cv.table_lo = static_cast<std::int64_t>(range.min);
    cv.table.resize(static_cast<std::size_t>(range.max - range.min) + 1);
    for (std::size_t i = 0; i < cv.table.size(); ++i) {
      Material m = classify_and_shade(float(cv.table_lo + std::int64_t(i)), {0, 0, 0}, 0.0);
      if (weighted && !associated) m = {m.r * m.a, m.g * m.a, m.b * m.a, m.a};
      cv.table[i] = {m.r, m.g, m.b, m.a};
    }
    cv.table_nonzero.resize(cv.table.size());
    cv.table_opaque.resize(cv.table.size());
    for (std::size_t i = 0; i < cv.table.size(); ++i) {
      const auto& m = cv.table[i];
      cv.table_nonzero[i] = m[0] != 0 || m[1] != 0 || m[2] != 0 || m[3] != 0;
      cv.table_opaque[i] = m[3] != 0;
    }
    // One code per grid point for the typed loops (a byte or two instead of a float); they
    // depend on the volume alone, so a cache keeps them across classifications.
    const auto count = static_cast<std::size_t>(volume_.sample_count());
    auto encode = [&](auto& codes) {
      if (codes.size() == count) return;
      using Code = typename std::decay_t<decltype(codes)>::value_type;
      codes.resize(count);
      volume_.visit([&](auto values) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1 << 16), [&](const auto& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i)
            codes[i] = static_cast<Code>(std::int64_t(values[i]) - cv.table_lo);
        });
      });
    };
    if (cv.table.size() <= 256)
      encode(cv.codes8);
    else
      encode(cv.codes16);
    return;
  }
  cv_->table.clear();
  cv_->voxels.resize(static_cast<std::size_t>(volume_.sample_count()));
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n[2]), [&](const auto& range) {
    for (std::int64_t k = range.begin(); k != range.end(); ++k)
      for (std::int64_t j = 0; j < n[1]; ++j)
        for (std::int64_t i = 0; i < n[0]; ++i) {
          Vec3 g{0, 0, 0};
          if (plan_.gradients) {
            const Boundary b = gradient_boundary_;
            if (gradient_method_ == GradientMethod::Filter) {
              const auto r = reconstruct_gradient(volume_, derivative_, kernel_,
                                                  {double(i), double(j), double(k)}, b);
              g = {r[0], r[1], r[2]};
            } else {
              // At a grid point InterDiff reduces to CENTDIFF with the 1/2.
              const double s = gradient_method_ == GradientMethod::CentralDifference ? scale : 0.5;
              g = {s * (volume_.at(i + 1, j, k, b) - volume_.at(i - 1, j, k, b)),
                   s * (volume_.at(i, j + 1, k, b) - volume_.at(i, j - 1, k, b)),
                   s * (volume_.at(i, j, k + 1, b) - volume_.at(i, j, k - 1, b))};
            }
          }
          const Vec3d w{volume_.coordinate(0, i), volume_.coordinate(1, j), volume_.coordinate(2, k)};
          const double depth = dot({w[0] - eye_[0], w[1] - eye_[1], w[2] - eye_[2]}, forward_);
          Material m = classify_and_shade(volume_.at(i, j, k), g, depth);
          if (weighted && !associated) m = {m.r * m.a, m.g * m.a, m.b * m.a, m.a};
          cv_->voxels[volume_.index(i, j, k)] = {m.r, m.g, m.b, m.a};
        }
  });
}

std::array<float, 4> VolumeSampler::interpolate_voxels_generic(const Vec3& p) const noexcept {
  const Dims& n = volume_.dims();
  // A read outside the grid: clamp repeats the edge; zero padding classifies the value 0.
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) -> std::array<float, 4> {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) {
      if (boundary_ == Boundary::Zero) return cv_->outside;
      i = std::clamp<std::int64_t>(i, 0, n[0] - 1);
      j = std::clamp<std::int64_t>(j, 0, n[1] - 1);
      k = std::clamp<std::int64_t>(k, 0, n[2] - 1);
    }
    return voxel(volume_.index(i, j, k));
  };
  double wx[kMaxKernelPieces], wy[kMaxKernelPieces], wz[kMaxKernelPieces];
  const int i0 = kernel_.weights(p[0], wx), j0 = kernel_.weights(p[1], wy), k0 = kernel_.weights(p[2], wz);
  const int m = kernel_.pieces;
  double acc[4] = {0, 0, 0, 0};
  for (int c = 0; c < m; ++c)
    for (int b = 0; b < m; ++b) {
      const double wyz = wy[b] * wz[c];
      if (wyz == 0) continue;
      for (int a = 0; a < m; ++a) {
        const double wgt = wx[a] * wyz;
        if (wgt == 0) continue;
        const auto v = at(i0 + a, j0 + b, k0 + c);
        for (int q = 0; q < 4; ++q) acc[q] += wgt * v[q];
      }
    }
  return {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};
}

PointSample VolumeSampler::evaluate_at(const Ray& ray, double t, const Vec3& p, FrameStats& stats) const noexcept {
  PointSample s;
  if (voxel_pipeline_) {
    const auto v = interpolate_voxels(p);  // voxel_material() at p
    s.m = {v[0], v[1], v[2], std::clamp(v[3], 0.0f, 1.0f)};
    s.scalar = std::numeric_limits<float>::quiet_NaN();
    return s;
  }
  s.scalar = reconstruct_value(volume_, kernel_, p, boundary_);
  Vec3 g{0, 0, 0};
  if (plan_.gradients_at_samples) {
    g = gradient(p);
    ++stats.gradient_evaluations;
  }
  double depth = 0;
  if (plan_.shading) {
    const Vec3d w{ray.origin[0] + t * ray.direction[0], ray.origin[1] + t * ray.direction[1],
                  ray.origin[2] + t * ray.direction[2]};
    depth = dot({w[0] - eye_[0], w[1] - eye_[1], w[2] - eye_[2]}, forward_);
  }
  s.m = classify_and_shade(s.scalar, g, depth);
  return s;
}

VolumeSampler::VoxelColors VolumeSampler::voxel_colors() const noexcept {
  VoxelColors c;
  if (cv_->table.empty()) {
    c.stored = cv_->voxels.data();
    return c;
  }
  c.table = cv_->table.data();
  c.table_nonzero = cv_->table_nonzero.data();
  c.table_opaque = cv_->table_opaque.data();
  if (cv_->table.size() <= 256) c.codes8 = cv_->codes8.data();
  else c.codes16 = cv_->codes16.data();
  return c;
}

std::vector<float> VolumeSampler::voxel_visibility(bool with_color) const {
  std::vector<float> out(static_cast<std::size_t>(volume_.sample_count()));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto v = voxel(i);
    out[i] = visible({v[0], v[1], v[2], v[3]}, with_color) ? 1.0f : 0.0f;
  }
  return out;
}

bool VolumeSampler::range_visible(float lo, float hi, bool with_color) const noexcept {
  const std::vector<std::array<float, 4>>& table = cv_->table;
  const std::int64_t table_lo = cv_->table_lo;
  const std::int64_t first = std::max<std::int64_t>(table_lo, std::int64_t(std::ceil(lo)));
  const std::int64_t last = std::min<std::int64_t>(table_lo + std::int64_t(table.size()) - 1,
                                                   std::int64_t(std::floor(hi)));
  for (std::int64_t v = first; v <= last; ++v) {
    const auto& m = table[std::size_t(v - table_lo)];
    if (visible({m[0], m[1], m[2], m[3]}, with_color)) return true;
  }
  // A padded read (zero boundary) outside the table's values.
  return lo <= 0.0f && hi >= 0.0f && outside_visibility(with_color) != 0.0f;
}

float VolumeSampler::outside_visibility(bool with_color) const noexcept {
  if (boundary_ != Boundary::Zero) return 0.0f;
  return visible(classifier_.classify(0.0, 0.0), with_color) ? 1.0f : 0.0f;
}

}  // namespace dvrdiff
