// Gaussian splats far below and far above a pixel, against the exact sum of the footprints
// along each pixel's ray: a constant field of opacity alpha0 gives 1 - (1 - alpha0)^L with
// L = sum_j footprint(r_j) / integral (the composition of per-splat power corrections is
// exact), whatever the splat's size on screen. A fine footprint table takes the table's own
// error out of the comparison.
#include <gtest/gtest.h>

#include <cmath>

#include "footprints/gaussian.hpp"
#include "tests/stability/stability_util.hpp"

namespace dvrdiff::stability {
namespace {

constexpr double kAlpha0 = 0.05;

Spec splat_spec(int width, int height) {
  Spec s = preset_spec("splatting");
  s.image.width = width;
  s.image.height = height;
  s.classification.opacity = {{0, kAlpha0}, {255, kAlpha0}};
  s.classification.color = {{0, kAlpha0, kAlpha0, kAlpha0}};  // AS: associated white
  s.reconstruction.footprint.table_size = 1 << 18;
  // Point sampling: no EWA screen-space low-pass, so each pixel is exactly its own ray's sum
  // (LowPassKeepsTheImageBounded renders with it).
  s.reconstruction.footprint.low_pass = false;
  return s;
}

// The exact opacity of pixel (x, y): the footprints of every voxel at the ray.
double exact_alpha(const Spec& s, const Volume& v, int x, int y) {
  const Camera camera(s.view, grid_box(v), s.image.width, s.image.height);
  const footprints::Gaussian g = footprints::gaussian(s.reconstruction.footprint);
  const Ray ray = camera.ray(x + 0.5, y + 0.5);
  const double spacing = v.spacing()[0];
  long double length = 0;
  for (std::int64_t k = 0; k < v.dims()[2]; ++k)
    for (std::int64_t j = 0; j < v.dims()[1]; ++j)
      for (std::int64_t i = 0; i < v.dims()[0]; ++i) {
        const double c[3] = {v.coordinate(0, i) - ray.origin[0], v.coordinate(1, j) - ray.origin[1],
                             v.coordinate(2, k) - ray.origin[2]};
        const double along = c[0] * ray.direction[0] + c[1] * ray.direction[1] + c[2] * ray.direction[2];
        const double r2 = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2] - along * along) / (spacing * spacing);
        length += g.footprint_r2(std::max(0.0, r2)) / g.integral();
      }
  return -std::expm1(double(length) * std::log1p(-classified(kAlpha0)));
}

void expect_exact(const Spec& s, const Volume& v, const std::string& what, double tolerance) {
  const Frame f = render(s, v);
  expect_bounded(f.image, what);
  int failures = 0;
  for (int y = 0; y < s.image.height; ++y)
    for (int x = 0; x < s.image.width; ++x) {
      const double expected = exact_alpha(s, v, x, y);
      const double got = f.image.at(x, y).a;
      if (std::fabs(got - expected) > tolerance && failures++ < 4)
        ADD_FAILURE() << what << ": pixel " << x << "," << y << " alpha " << got << ", expected "
                      << expected;
      EXPECT_NEAR(f.image.at(x, y).r, got, 1e-6) << what;  // white
    }
}

// Splats of 0.5 px and of 0.03 px radius: each pixel is still its ray's exact value (point
// sampled: nothing between pixel centres reaches the image).
TEST(GaussianSplatStability, SubPixelSplats) {
  const Volume v = constant_volume({25, 25, 25}, 100.0f);
  Spec s = splat_spec(6, 6);  // 24 world units over 6 px: radius 2 voxels = 0.5 px
  expect_exact(s, v, "0.5 px splats", 1e-5);
  s.view.eye = {0.43, 0.61, 2.5};  // off the lattice
  s.view.look_at = {0.52, 0.47, 0.5};
  expect_exact(s, v, "0.5 px splats, oblique", 1e-5);
  const Volume big = constant_volume({65, 65, 9}, 100.0f);
  Spec tiny = splat_spec(2, 2);  // radius 2 voxels = 0.031 px
  expect_exact(tiny, big, "0.03 px splats", 1e-5);
}

// With the EWA low-pass (footprint.low_pass, the preset's default) the same sub-pixel and huge
// splats stay finite and bounded, and a constant field stays constant across the image's
// interior.
TEST(GaussianSplatStability, LowPassKeepsTheImageBounded) {
  const Volume v = constant_volume({25, 25, 25}, 100.0f);
  for (double extent : {1.0, 1e-3, 1e-6}) {
    Spec s = splat_spec(8, 8);
    s.reconstruction.footprint.low_pass = true;
    s.view.parallel_extent = extent;
    const Frame f = render(s, v);
    const std::string what = "low-pass, extent " + std::to_string(extent);
    expect_bounded(f.image, what);
    for (int y = 3; y < 5; ++y)
      for (int x = 3; x < 5; ++x) EXPECT_NEAR(f.image.at(x, y).a, f.image.at(3, 3).a, 1e-3) << what;
  }
}

// Splats of thousands to billions of pixels: the view window shrinks around the volume's
// centre, so every pixel sees the same column of splats.
TEST(GaussianSplatStability, HugeSplats) {
  const Volume v = constant_volume({5, 5, 5}, 100.0f);
  for (double extent : {1e-2, 1e-4, 1e-6, 1e-8}) {
    Spec s = splat_spec(8, 8);
    s.view.parallel_extent = extent;  // radius in pixels: 2 * 8 / (4 extent)
    s.view.eye = {0.5, 0.5, 2.5};
    s.view.look_at = {0.5, 0.5, 0.5};
    expect_exact(s, v, "splats of " + std::to_string(4.0 / extent) + " px", 1e-5);
    s.view.eye = {0.5 + 1.1, 0.5 + 0.7, 2.5};  // oblique through a voxel centre's neighbourhood
    expect_exact(s, v, "oblique splats of " + std::to_string(4.0 / extent) + " px", 1e-5);
  }
}

// Past 2^31 pixels the splat's pixel bounds no longer fit an int.
TEST(GaussianSplatStability, SplatsBeyondTheIntRange) {
  const Volume v = constant_volume({5, 5, 5}, 100.0f);
  Spec s = splat_spec(8, 8);
  s.view.parallel_extent = 1e-9;
  expect_exact(s, v, "splats of 4e9 px", 1e-5);
}

}  // namespace
}  // namespace dvrdiff::stability
