// Evaluating the volume at a point along a ray, as the pipeline order says: DATA
// reconstructs the scalar (and the gradient when the plan needs one), then classifies and
// shades it; COLOR and COLOR_OW classify and shade every grid point once per frame and
// interpolate those colours (COLOR_OW weighting each by its opacity). Shared by the engines.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "pipeline/camera.hpp"
#include "pipeline/classify.hpp"
#include "filters/filters.hpp"
#include "model/frame.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/shading.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

struct PointSample {
  Material m;                  // colour (associated when colors_associated()) and opacity
  float scalar = 0.0f;         // the reconstructed value; NaN when the pipeline has none
};

// COLOR pipelines: the classified grid points of a frame. Either a table of RGBA per data
// value (integer data without gradients) with one code (value - table_lo) per grid point,
// or one RGBA per grid point.
// An array whose elements start uninitialised: resizing to n grid points does not write
// them (a std::vector would zero every element first, a pass over memory that the
// classification then writes again). Keeps its storage when resized to the same size.
template <class T>
class UninitialisedArray {
 public:
  void resize(std::size_t n) {
    if (n == size_) return;
    data_.reset(n ? new T[n] : nullptr);  // default-initialised: not written
    size_ = n;
  }
  void clear() noexcept { resize(0); }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  T* data() noexcept { return data_.get(); }
  const T* data() const noexcept { return data_.get(); }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }

 private:
  std::unique_ptr<T[]> data_;
  std::size_t size_ = 0;
};

struct ClassifiedVoxels {
  UninitialisedArray<std::array<float, 4>> voxels;  // per grid point (empty with a table)
  std::vector<std::array<float, 4>> table;   // per value table_lo, table_lo + 1, ...
  std::vector<std::uint8_t> table_nonzero;   // per table entry: any component != 0
  std::vector<std::uint8_t> table_opaque;    // per table entry: opacity != 0
  std::vector<std::uint8_t> codes8;          // per grid point, when the table has <= 256 entries
  std::vector<std::uint16_t> codes16;        // per grid point, for larger tables
  std::int64_t table_lo = 0;
  std::array<float, 4> outside{};  // a padded grid point under the zero boundary
};

// The spec items the classified grid points are made from: a frame whose items equal the
// cached ones reuses them (view, image, sampling, compositing and termination do not
// enter unless shading makes the colours depend on the view).
struct VoxelKey {
  ClassificationSpec classification;
  PipelineOrder pipeline_order = PipelineOrder::Color;
  bool gradients = false, shading = false;
  GradientSpec gradient;         // when gradients
  FilterSpec interpolation;      // when gradients (FILTER derivatives use it)
  ColorLightingSpec color_lighting;  // when shading
  std::vector<Light> lights;         // when shading
  Vec3d eye{}, forward{};            // when shading
  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
};

// What a VolumeSampler keeps from one frame to the next for one volume (a Renderer's): the
// classified grid points and the key they were made for; the value codes depend on the
// volume alone and survive a change of key. Not thread-safe: one frame at a time.
struct VoxelCache {
  const Volume* volume = nullptr;  // the volume the contents belong to
  std::optional<VoxelKey> key;     // what `voxels` was classified for
  ClassifiedVoxels voxels;
  std::uint64_t built = 0, reused = 0;  // frames that classified, frames that reused
};

class VolumeSampler {
 public:
  // Classifies the grid points up front when the pipeline is COLOR or COLOR_OW; with a
  // cache, only when the cache holds no classification for this spec's VoxelKey (the cache
  // then owns the classified points and must outlive the sampler).
  // With `brick` (a brick-parallel render's share), `volume` is that brick: positions are
  // placed in the whole grid's index space and moved by the brick's offset (an exact integer
  // step), and shading takes the whole volume's gradient floor, so that every sample is the
  // same bits as in a render of the whole volume.
  VolumeSampler(const Spec& spec, const Volume& volume, const Camera& camera, const Plan& plan,
                VoxelCache* cache = nullptr, const BrickWindow* brick = nullptr);
  VolumeSampler(const VolumeSampler&) = delete;
  VolumeSampler& operator=(const VolumeSampler&) = delete;
  // Whether this frame classified its grid points (false: reused from the cache, or not a
  // COLOR pipeline).
  bool classified_voxels() const noexcept { return classified_; }

  // The sample at ray parameter t (world distance along the unit-length ray).
  PointSample evaluate(const Ray& ray, double t, FrameStats& stats) const noexcept {
    return evaluate_at(ray, t, index_position(ray, t), stats);
  }
  // The same where the caller has the index position p of ray(t) already (index_position(),
  // or the typed loops' own, which is the same bits on a regular grid).
  PointSample evaluate_at(const Ray& ray, double t, const Vec3& p, FrameStats& stats) const noexcept;

  // COLOR and COLOR_OW pipelines: the interpolated classified colour and opacity at ray(t),
  // exactly the `m` of evaluate() (which calls it), inlined for the ray loop.
  bool voxel_pipeline() const noexcept { return voxel_pipeline_; }
  Material voxel_material(const Ray& ray, double t) const noexcept {
    const auto v = interpolate_voxels(index_position(ray, t));
    return {v[0], v[1], v[2], std::clamp(v[3], 0.0f, 1.0f)};
  }

  // Index-space position of ray(t) and direction per unit t (regular grids: affine).
  Vec3 index_position(const Ray& ray, double t) const noexcept {
    if (volume_.grid() == GridKind::Rectilinear) return rectilinear_position(ray, t);
    return brick_index_position(ray, t);  // (a whole volume's offset is 0: the same bits)
  }
  // The same on a regular grid of the whole volume, without the grid test (the typed ray
  // loops).
  Vec3 regular_index_position(const Ray& ray, double t) const noexcept {
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = (ray.origin[a] + t * ray.direction[a] - origin_[a]) * inverse_spacing_[a];
    return p;
  }
  // The same in a brick (constructed with one): the whole grid's position moved by the
  // brick's offset, an exact integer step.
  Vec3 brick_index_position(const Ray& ray, double t) const noexcept {
    Vec3 p = regular_index_position(ray, t);
    for (int a = 0; a < 3; ++a) p[a] -= index_offset_[a];
    return p;
  }
  Vec3 index_direction(const Ray& ray) const noexcept;

  const Kernel& kernel() const noexcept { return kernel_; }
  bool kernel_has_negative_lobes() const noexcept { return negative_lobes_; }
  const Classifier& classifier() const noexcept { return classifier_; }
  bool colors_associated() const noexcept { return colors_associated_; }
  bool has_scalar() const noexcept { return !voxel_pipeline_; }
  // COLOR pipelines: per grid point, whether it can contribute (opacity, or opacity and
  // colour when `with_color`), as a float for the macrocell occupancy; and the same for a
  // point outside the grid under the boundary rule.
  std::vector<float> voxel_visibility(bool with_color) const;
  float outside_visibility(bool with_color) const noexcept;
  // Whether grid points are classified by value through a table (integer data, no
  // gradients); then range_visible() answers for the grid values in [lo, hi].
  bool classified_by_value() const noexcept { return !cv_->table.empty(); }
  bool range_visible(float lo, float hi, bool with_color) const noexcept;

  // COLOR pipelines: the classified grid points as the typed ray loops read them. Either a
  // table of RGBA per data value with one code (value - lowest value) per grid point, one
  // byte when there are at most 256 values, two otherwise; or one RGBA per grid point.
  // Exactly one of codes8, codes16 and stored is set.
  struct VoxelColors {
    const std::array<float, 4>* table = nullptr;
    const std::uint8_t* table_nonzero = nullptr;  // per table entry: any component != 0
    const std::uint8_t* table_opaque = nullptr;   // per table entry: opacity != 0
    const std::uint8_t* codes8 = nullptr;
    const std::uint16_t* codes16 = nullptr;
    const std::array<float, 4>* stored = nullptr;
  };
  VoxelColors voxel_colors() const noexcept;
  // Whether the reconstruction filter is the tent (trilinear): then voxel_material() reads
  // the eight corners of the cell whenever they lie inside the grid.
  bool trilinear() const noexcept { return tent_; }
  // voxel_material() at an index-space position, through the general filter loop (any
  // filter; reads outside the grid by the boundary rule).
  Material voxel_material_general(const Vec3& p) const noexcept {
    const auto v = interpolate_voxels_generic(p);
    return {v[0], v[1], v[2], std::clamp(v[3], 0.0f, 1.0f)};
  }

 private:
  Vec3 rectilinear_position(const Ray& ray, double t) const noexcept;
  Vec3 gradient(const Vec3& p) const noexcept;
  Material classify_and_shade(float f, const Vec3& g_index, double depth) const noexcept;
  void classify_voxels();
  std::array<float, 4> interpolate_voxels(const Vec3& p) const noexcept;
  std::array<float, 4> interpolate_voxels_generic(const Vec3& p) const noexcept;

  const Spec& spec_;
  const Volume& volume_;
  const Plan& plan_;
  Classifier classifier_;
  Shader shader_;
  Kernel kernel_;
  Kernel derivative_;
  bool negative_lobes_ = false;
  bool tent_ = false;  // the trilinear fast path applies
  bool voxel_pipeline_ = false;
  bool colors_associated_ = false;
  GradientMethod gradient_method_;
  Boundary boundary_, gradient_boundary_;
  bool world_gradient_units_ = false;
  Vec3 inverse_spacing_{1, 1, 1};
  Vec3 origin_{0, 0, 0};        // of the whole grid's index space
  Vec3 index_offset_{0, 0, 0};  // a brick's sample (0, 0, 0) in it
  Vec3 eye_{}, forward_{};
  // COLOR pipelines: the classified grid points, stored, or looked up by value in a table (ClassifiedVoxels)
  // (integer data without gradients).
  std::array<float, 4> voxel(std::size_t index) const noexcept {
    if (!cv_->table.empty())
      return cv_->table[static_cast<std::size_t>(std::int64_t(volume_.value(index)) - cv_->table_lo)];
    return cv_->voxels[index];
  }
  VoxelKey voxel_key(const Camera& camera) const;
  ClassifiedVoxels own_;
  ClassifiedVoxels* cv_ = &own_;  // own_, or the cache's
  bool classified_ = false;
};

namespace detail {

// Four floats in one SSE register (GCC and Clang vector extension); element-wise arithmetic
// is the same IEEE arithmetic as four scalar operations, so results do not change.
using Float4 = float __attribute__((vector_size(16)));

inline Float4 load4(const std::array<float, 4>& a) noexcept {
  Float4 v;
  std::memcpy(&v, a.data(), sizeof v);
  return v;
}

// Trilinear interpolation of eight RGBA corners (x fastest), lerp by lerp.
[[gnu::always_inline]] inline std::array<float, 4> trilinear4(const std::array<float, 4>* const (&c)[8], float u, float v,
                                       float w) noexcept {
  const Float4 c0 = load4(*c[0]), c1 = load4(*c[1]), c2 = load4(*c[2]), c3 = load4(*c[3]);
  const Float4 c4 = load4(*c[4]), c5 = load4(*c[5]), c6 = load4(*c[6]), c7 = load4(*c[7]);
  const Float4 c00 = c0 + u * (c1 - c0), c10 = c2 + u * (c3 - c2);
  const Float4 c01 = c4 + u * (c5 - c4), c11 = c6 + u * (c7 - c6);
  const Float4 y0 = c00 + v * (c10 - c00), y1 = c01 + v * (c11 - c01);
  const Float4 r = y0 + w * (y1 - y0);
  std::array<float, 4> out;
  std::memcpy(out.data(), &r, sizeof r);
  return out;
}

}  // namespace detail

inline std::array<float, 4> VolumeSampler::interpolate_voxels(const Vec3& p) const noexcept {
  if (tent_) {
    const Dims& n = volume_.dims();
    const double fx = std::floor(p[0]), fy = std::floor(p[1]), fz = std::floor(p[2]);
    const auto i = std::int64_t(fx), j = std::int64_t(fy), k = std::int64_t(fz);
    if (i >= 0 && j >= 0 && k >= 0 && i + 1 < n[0] && j + 1 < n[1] && k + 1 < n[2]) {
      const std::size_t base = volume_.index(i, j, k);
      const std::size_t sy = std::size_t(n[0]), sz = std::size_t(n[0] * n[1]);
      const std::size_t at[8] = {base,      base + 1,      base + sy,      base + sy + 1,
                                 base + sz, base + sz + 1, base + sz + sy, base + sz + sy + 1};
      const float u = float(p[0] - fx), v = float(p[1] - fy), w = float(p[2] - fz);
      const std::array<float, 4>* c[8];
      if (cv_->table.empty()) {
        for (int m = 0; m < 8; ++m) c[m] = &cv_->voxels[at[m]];
      } else {
        for (int m = 0; m < 8; ++m)
          c[m] = &cv_->table[static_cast<std::size_t>(std::int64_t(volume_.value(at[m])) - cv_->table_lo)];
      }
      return detail::trilinear4(c, u, v, w);
    }
  }
  return interpolate_voxels_generic(p);
}

}  // namespace dvrdiff
