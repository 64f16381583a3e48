// Phong shading with depth cueing (Levoy 1988), per colour channel:
//   c = C ka + C / (k1 + k2 d) * (kd max(0, N.L) + ks max(0, N.H)^n) * light
// N = grad f / |grad f|; a zero gradient leaves the ambient term only. Works on the
// unassociated colour; associated colours are shaded as C = S / alpha and re-associated.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "core/classify.hpp"
#include "core/spec.hpp"

namespace dvrdiff {

using Vec3f = std::array<float, 3>;

struct ShadingLight {
  Vec3f direction;  // unit, toward the light
  Vec3f color;
};

class Shader {
 public:
  // `view_direction` is the unit direction the rays travel (for headlights and H).
  Shader(const Spec& spec, const std::array<double, 3>& view_direction);

  bool enabled() const noexcept { return enabled_; }
  // Shades m (associated or not) with gradient g at depth d (distance from the image plane).
  Material shade(const Material& m, bool associated, const Vec3f& g, double depth) const noexcept;

 private:
  bool enabled_ = false;
  double ka_ = 0, kd_ = 0, ks_ = 0, n_ = 1, k1_ = 1, k2_ = 0;
  bool two_sided_ = false;
  std::vector<ShadingLight> lights_;
  std::vector<Vec3f> halfway_;  // H per light, for parallel views
};

}  // namespace dvrdiff
