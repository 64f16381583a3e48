// Helpers of the numerical stability suite: small specs over constant fields whose exact
// images are known (a constant extinction gives 1 - (1 - alpha0)^chord on every ray, for
// any sampling pattern and either engine), the exact chord of a ray through a box, and
// checks that every pixel and record is finite and bounded.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "pipeline/camera.hpp"
#include "model/frame.hpp"
#include "specs/presets.hpp"
#include "specs/spec.hpp"
#include "model/volume.hpp"
#include "render/render.hpp"

namespace dvrdiff::stability {

inline Volume constant_volume(Dims dims, float value, std::array<double, 3> spacing = {1, 1, 1}) {
  return Volume(dims, std::vector<float>(std::size_t(dims[0] * dims[1] * dims[2]), value), spacing);
}

// The opacity the classification gives a constant field: alpha0 in float, as classified.
inline double classified(double alpha0) { return double(float(alpha0)); }

// A raycast spec with a constant transfer function: opacity alpha0 per voxel unit, white.
inline Spec slab_spec(double alpha0, int width, int height) {
  Spec s = default_spec();
  s.image.width = width;
  s.image.height = height;
  s.classification.opacity = {{0, alpha0}, {255, alpha0}};
  s.classification.color = {{0, 1, 1, 1}};
  s.color_lighting.opacity_precision = OpacityPrecision::Float64;
  return s;
}

// The same constant transfer function under the coherent-projection preset (splat engine).
inline Spec cell_projection_slab_spec(double alpha0, int width, int height) {
  Spec s = preset_spec("coherent-projection");
  s.image.width = width;
  s.image.height = height;
  s.classification.opacity = {{0, alpha0}, {255, alpha0}};
  s.classification.color = {{0, 1, 1, 1}};
  return s;
}

// Length of the ray's part inside `box` with t >= 0 (exact slab test in long double).
inline double chord(const Ray& ray, const Box& box) {
  long double t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const long double o = ray.origin[a], d = ray.direction[a];
    if (d == 0) {
      if (o < box.lo[a] || o > box.hi[a]) return 0;
      continue;
    }
    long double u = (box.lo[a] - o) / d, v = (box.hi[a] - o) / d;
    if (u > v) std::swap(u, v);
    t0 = std::max(t0, u);
    t1 = std::min(t1, v);
  }
  return t1 > t0 ? double(t1 - t0) : 0.0;
}

inline Box expand(Box b, double margin) {
  for (int a = 0; a < 3; ++a) b.lo[a] -= margin, b.hi[a] += margin;
  return b;
}

// Every pixel finite, opacity in [0, 1], colour in [0, max_color].
inline void expect_bounded(const Image& image, const std::string& what, double max_color = 1.0) {
  int bad = 0;
  for (const Rgba& p : image.pixels()) {
    const bool ok = std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) &&
                    std::isfinite(p.a) && p.a >= 0 && p.a <= 1 && p.r >= 0 && p.g >= 0 &&
                    p.b >= 0 && p.r <= max_color && p.g <= max_color && p.b <= max_color;
    if (!ok && bad++ < 3)
      ADD_FAILURE() << what << ": pixel (" << p.r << ", " << p.g << ", " << p.b << ", " << p.a
                    << ") is not finite and bounded";
  }
}

// Every record finite (the scalar may be NaN only where the pipeline has none), t0 <= t1,
// opacities in [0, 1].
inline void expect_bounded(const SampleRecords& records, const std::string& what,
                           bool scalar_may_be_nan = false) {
  int bad = 0;
  for (const SampleRecord& r : records.records()) {
    const bool ok = std::isfinite(r.t0) && std::isfinite(r.t1) && r.t0 <= r.t1 &&
                    (std::isfinite(r.scalar) || (scalar_may_be_nan && std::isnan(r.scalar))) &&
                    std::isfinite(r.r) && std::isfinite(r.g) && std::isfinite(r.b) &&
                    r.alpha >= 0 && r.alpha <= 1 && r.alpha_raw >= 0 && r.alpha_raw <= 1 &&
                    r.accumulated_alpha >= 0 && r.accumulated_alpha <= 1;
    if (!ok && bad++ < 3)
      ADD_FAILURE() << what << ": record [" << r.t0 << ", " << r.t1 << "] scalar " << r.scalar
                    << " alpha " << r.alpha << " raw " << r.alpha_raw << " acc "
                    << r.accumulated_alpha << " is not finite and bounded";
  }
}

inline bool same_bits(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Rgba)) == 0;
}

}  // namespace dvrdiff::stability
