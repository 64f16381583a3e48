// Evaluating the volume at a point along a ray, as the pipeline order says: DATA
// reconstructs the scalar (and the gradient when the plan needs one), then classifies and
// shades it; COLOR and COLOR_OW classify and shade every grid point once per frame and
// interpolate those colours (COLOR_OW weighting each by its opacity). Shared by the engines.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/camera.hpp"
#include "core/classify.hpp"
#include "core/filters.hpp"
#include "core/frame.hpp"
#include "core/plan.hpp"
#include "core/shading.hpp"
#include "core/volume.hpp"

namespace dvrdiff {

struct PointSample {
  Material m;                  // colour (associated when colors_associated()) and opacity
  float scalar = 0.0f;         // the reconstructed value; NaN when the pipeline has none
};

class VolumeSampler {
 public:
  // Classifies the grid points up front when the pipeline is COLOR or COLOR_OW.
  VolumeSampler(const Spec& spec, const Volume& volume, const Camera& camera, const Plan& plan);

  // The sample at ray parameter t (world distance along the unit-length ray).
  PointSample evaluate(const Ray& ray, double t, FrameStats& stats) const noexcept;

  // Index-space position of ray(t) and direction per unit t (regular grids: affine).
  Vec3 index_position(const Ray& ray, double t) const noexcept;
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
  bool classified_by_value() const noexcept { return !table_.empty(); }
  bool range_visible(float lo, float hi, bool with_color) const noexcept;

 private:
  Vec3 gradient(const Vec3& p) const noexcept;
  Material classify_and_shade(float f, const Vec3& g_index, double depth) const noexcept;
  void classify_voxels();
  std::array<float, 4> interpolate_voxels(const Vec3& p) const noexcept;
  std::array<float, 4> interpolate_voxels_generic(const Vec3& p) const noexcept;
  static std::array<float, 4> trilinear(const std::array<float, 4>* voxels, const std::size_t (&at)[8],
                                        float u, float v, float w) noexcept;
  std::array<float, 4> trilinear_by_value(const std::size_t (&at)[8], float u, float v,
                                          float w) const noexcept;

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
  Vec3 eye_{}, forward_{};
  // COLOR pipelines: the classified grid points, stored, or looked up by value in `table_`
  // (integer data without gradients).
  std::array<float, 4> voxel(std::size_t index) const noexcept {
    if (!table_.empty())
      return table_[static_cast<std::size_t>(std::int64_t(volume_.values()[index]) - table_lo_)];
    return voxels_[index];
  }
  std::vector<std::array<float, 4>> voxels_;
  std::vector<std::array<float, 4>> table_;
  std::int64_t table_lo_ = 0;
  std::array<float, 4> outside_voxel_{};  // a padded grid point under the zero boundary
};

}  // namespace dvrdiff
