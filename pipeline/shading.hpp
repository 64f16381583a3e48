// Phong shading with depth cueing (Levoy 1988), per colour channel and summed over lights:
//   c = C ka + (C kd max(0, N.L) + ks max(0, N.H)^n) * light / (k1 + k2 d)
// N = grad f / |grad f|, L the unit direction toward the light, H the unit half-way vector
// of L and the direction toward the viewer; the specular term is the light's colour, not
// the material's. A zero gradient leaves the ambient term only, and so does one whose
// magnitude is at most the frame's gradient floor (zero_gradient_floor): a gradient that
// is a rounding residue (the interior of the checkerboard under a derivative filter equal
// to CENTDIFF: at most 1.4e-14 on 0-255 data) has no direction worth a unit normal. Works on the unassociated
// colour; associated colours are shaded as C = S / alpha and re-associated. The
// coefficients are color_lighting.lighting's (LightingSpec).
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "pipeline/classify.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

using Vec3f = std::array<float, 3>;

// A light as the shader uses it.
struct ShadingLight {
  Vec3f direction;  // unit, toward the light (world)
  Vec3f color;      // per channel, >= 0
};

// The gradient floor of shading, relative to the data's scale: a world-space gradient whose
// magnitude is at most kZeroGradientRelative (max - min of the finite values) / (the
// smallest spacing) shades as a zero gradient. That is a change of 10^-6 of the data range
// over one voxel along the finest axis: far above the residues of double arithmetic
// (6e-17 of the range in Fig. 12's checkerboard) and above single-precision rounding of a
// value (6e-8 of it), far below any gradient 8- or 16-bit data can carry (a change of one
// code is 1/65535 of the range or more).
inline constexpr double kZeroGradientRelative = 1e-6;
double zero_gradient_floor(const Volume& volume) noexcept;
// The same for a volume of value range `range` on `grid` (a brick-parallel render's bricks
// shade with the whole volume's floor).
double zero_gradient_floor(ValueRange range, const GridGeometry& grid) noexcept;

// The shading of one frame, set up once from the spec (lights normalised, H per light).
class Shader {
 public:
  // `view_direction` is the unit world direction the rays travel (for headlights, which
  // shine along it, and for H). H is fixed per light: exact for parallel views.
  // `gradient_floor`: shade() takes gradients with |g| <= it as zero (zero_gradient_floor of
  // the frame's volume, in the world units of g).
  Shader(const Spec& spec, const std::array<double, 3>& view_direction, double gradient_floor = 0.0);

  // Whether the spec asks for Phong lighting; when false, callers skip shade().
  bool enabled() const noexcept { return enabled_; }
  // Shades m (associated when `associated`, with opacity m.a in [0, 1]) with gradient g
  // (world units; only its direction matters once it is above the floor) at depth d, the distance from the image
  // plane in world units (for the depth cue). Returns the shaded material, associated
  // like m, with the same opacity.
  Material shade(const Material& m, bool associated, const Vec3f& g, double depth) const noexcept;

 private:
  bool enabled_ = false;
  double ka_ = 0, kd_ = 0, ks_ = 0, n_ = 1, k1_ = 1, k2_ = 0;
  bool two_sided_ = false;
  double gradient_floor_ = 0;
  std::vector<ShadingLight> lights_;
  std::vector<Vec3f> halfway_;  // H per light, for parallel views
};

}  // namespace dvrdiff
