// Cell projection against independent oracles: the slab test (docs/formulas.md §11) for depths,
// trilinear evaluation for scalars, a gift-wrapping hull for the silhouette area, and the cell
// volume for the integral of thickness.
#include "footprints/cell_projection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dvrdiff::footprints {
namespace {

constexpr int kW = 200, kH = 160;

Camera make_camera(Projection projection, Vec3d eye, Vec3d look_at, double extent = 4.0) {
  ViewSpec v;
  v.projection = projection;
  v.units = ViewUnits::World;
  v.eye = eye;
  v.look_at = look_at;
  const Vec3d d{look_at[0] - eye[0], look_at[1] - eye[1], look_at[2] - eye[2]};
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  v.up = std::abs(d[1]) > 0.9 * n ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
  v.parallel_extent = extent;
  v.fov = 40;
  return Camera(v, Box{}, kW, kH);
}

// A camera 5 units from the cell centre, looking at it from direction -d.
Camera camera_along(Projection projection, const Box& cell, Vec3d d) {
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  Vec3d c, eye;
  for (int a = 0; a < 3; ++a) {
    c[a] = 0.5 * (cell.lo[a] + cell.hi[a]);
    eye[a] = c[a] - 5.0 * d[a] / n;
  }
  return make_camera(projection, eye, c);
}

struct Slab {
  bool hit = false;
  double t0 = 0, t1 = 0;
};
Slab slab(const Ray& r, const Box& b) {
  double t0 = -INFINITY, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (r.direction[a] == 0) {
      if (r.origin[a] < b.lo[a] || r.origin[a] > b.hi[a]) return {};
      continue;
    }
    const double u = (b.lo[a] - r.origin[a]) / r.direction[a];
    const double v = (b.hi[a] - r.origin[a]) / r.direction[a];
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  return {t0 <= t1, t0, t1};
}

double trilinear(const Box& b, const std::array<float, 8>& s, const Ray& r, double t) {
  double u[3];
  for (int a = 0; a < 3; ++a)
    u[a] = (r.origin[a] + t * r.direction[a] - b.lo[a]) / (b.hi[a] - b.lo[a]);
  double v = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        v += s[i + 2 * j + 4 * k] * (i ? u[0] : 1 - u[0]) * (j ? u[1] : 1 - u[1]) *
             (k ? u[2] : 1 - u[2]);
  return v;
}

std::vector<ScreenPoint> points(const ProjectedPolygon& p) {
  std::vector<ScreenPoint> out;
  for (const ProjectedVertex& v : p.vertices) out.push_back({v.x, v.y});
  return out;
}

// Gift wrapping, independent of the library's monotone chain.
double hull_area(const Camera& camera, const Box& b) {
  std::vector<ScreenPoint> pts;
  for (int c = 0; c < 8; ++c)
    pts.push_back(project_point(camera, {(c & 1) ? b.hi[0] : b.lo[0], (c & 2) ? b.hi[1] : b.lo[1],
                                         (c & 4) ? b.hi[2] : b.lo[2]})
                      .p);
  // Corners may coincide on screen (axis views): compare positions, not indices.
  auto same = [&](std::size_t a, std::size_t b) {
    return std::hypot(pts[a].x - pts[b].x, pts[a].y - pts[b].y) < 1e-9;
  };
  std::size_t start = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].x < pts[start].x) start = i;
  double area = 0;
  std::size_t p = start;
  for (int steps = 0; steps < 8; ++steps) {
    std::size_t q = p;
    for (std::size_t r = 0; r < pts.size(); ++r) {
      if (same(r, p)) continue;
      if (same(q, p)) { q = r; continue; }
      const double c = (pts[q].x - pts[p].x) * (pts[r].y - pts[p].y) -
                       (pts[q].y - pts[p].y) * (pts[r].x - pts[p].x);
      if (c < 0) q = r;
    }
    area += pts[p].x * pts[q].y - pts[q].x * pts[p].y;
    p = q;
    if (same(p, start)) break;
  }
  return 0.5 * area;
}

const Box kCell{{0.3, -0.2, 0.1}, {1.3, 0.5, 1.6}};  // 1 x 0.7 x 1.5
const std::array<float, 8> kScalars{10, 80, 25, 3, 60, 41, 97, 5};
const double kVolume = 1.0 * 0.7 * 1.5;

Vec3d random_direction(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return {n(rng), n(rng), n(rng)};
}

double sum_area(const std::vector<ProjectedPolygon>& polys) {
  double a = 0;
  for (const auto& p : polys) a += signed_area(points(p));
  return a;
}

void expect_finite(const std::vector<ProjectedPolygon>& polys) {
  for (const auto& p : polys)
    for (const auto& v : p.vertices) {
      for (double x : {v.x, v.y, v.t_front, v.t_back, v.s_front, v.s_back})
        ASSERT_TRUE(std::isfinite(x));
      EXPECT_GE(v.thickness(), 0.0);
    }
}

TEST(CellProjection, AxisViewIsOneSquare) {
  const Camera cam = make_camera(Projection::Parallel, {0.8, 0.15, 7}, {0.8, 0.15, 0});
  const auto polys = project_cell(cam, kCell, kScalars);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_EQ(polys[0].front_face, 5);  // +z faces the eye
  EXPECT_EQ(polys[0].back_face, 4);
  ASSERT_EQ(polys[0].vertices.size(), 4u);
  const double pixel = 4.0 / kH;
  EXPECT_NEAR(signed_area(points(polys[0])), 1.0 * 0.7 / (pixel * pixel), 1e-9);
  for (const ProjectedVertex& v : polys[0].vertices) {
    EXPECT_NEAR(v.thickness(), 1.5, 1e-12);
    // The vertex sits on a corner column (i, j): its front corner has k = 1, its back k = 0.
    int match = 0;
    for (int c = 0; c < 4; ++c) {
      const ScreenPoint q = project_point(cam, {(c & 1) ? kCell.hi[0] : kCell.lo[0],
                                                (c & 2) ? kCell.hi[1] : kCell.lo[1], 0}).p;
      if (std::hypot(q.x - v.x, q.y - v.y) > 1e-9) continue;
      ++match;
      EXPECT_NEAR(v.s_front, kScalars[c + 4], 1e-9);
      EXPECT_NEAR(v.s_back, kScalars[c], 1e-9);
    }
    EXPECT_EQ(match, 1);
  }
  EXPECT_EQ(parallel_region_count(cam.forward(), {1, 0.7, 1.5}), 1);
}

TEST(CellProjection, ObliqueParallelTilesTheHullAndIntegratesToTheVolume) {
  std::mt19937 rng(7);
  const double pixel_area = (4.0 / kH) * (4.0 / kH);
  for (int trial = 0; trial < 200; ++trial) {
    const Camera cam = camera_along(Projection::Parallel, kCell, random_direction(rng));
    const auto polys = project_cell(cam, kCell, kScalars);
    const double hull = hull_area(cam, kCell);
    EXPECT_NEAR(sum_area(polys), hull, 1e-9 * hull);
    EXPECT_NEAR(signed_area(silhouette(cam, kCell)), hull, 1e-9 * hull);
    EXPECT_EQ(int(polys.size()), parallel_region_count(cam.forward(), {1, 0.7, 1.5}));
    // Thickness is linear on each polygon: integrate exactly over a triangle fan.
    double integral = 0;
    for (const auto& p : polys)
      for (std::size_t i = 1; i + 1 < p.vertices.size(); ++i) {
        const auto &a = p.vertices[0], &b = p.vertices[i], &c = p.vertices[i + 1];
        const double area = signed_area({{a.x, a.y}, {b.x, b.y}, {c.x, c.y}});
        integral += area * (a.thickness() + b.thickness() + c.thickness()) / 3.0;
      }
    EXPECT_NEAR(integral * pixel_area, kVolume, 1e-9 * kVolume) << "trial " << trial;
  }
}

// Barycentric interpolation of vertex depths in the fan triangle that holds (x, y).
bool interpolate(const ProjectedPolygon& p, double x, double y, double& tf, double& tb) {
  for (std::size_t i = 1; i + 1 < p.vertices.size(); ++i) {
    const auto &a = p.vertices[0], &b = p.vertices[i], &c = p.vertices[i + 1];
    const double d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const double u = ((x - a.x) * (c.y - a.y) - (y - a.y) * (c.x - a.x)) / d;
    const double v = ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)) / d;
    if (u < -1e-12 || v < -1e-12 || u + v > 1 + 1e-12) continue;
    tf = a.t_front + u * (b.t_front - a.t_front) + v * (c.t_front - a.t_front);
    tb = a.t_back + u * (b.t_back - a.t_back) + v * (c.t_back - a.t_back);
    return true;
  }
  return false;
}

TEST(CellProjection, ParallelDepthsMatchTheSlabTestEverywhere) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> px(0, kW), py(0, kH);
  for (int trial = 0; trial < 50; ++trial) {
    const Camera cam = camera_along(Projection::Parallel, kCell, random_direction(rng));
    const auto polys = project_cell(cam, kCell, kScalars);
    for (const auto& p : polys)
      for (const auto& v : p.vertices) {
        const Ray r = cam.ray(v.x, v.y);
        EXPECT_NEAR(v.s_front, trilinear(kCell, kScalars, r, v.t_front), 1e-9);
        EXPECT_NEAR(v.s_back, trilinear(kCell, kScalars, r, v.t_back), 1e-9);
      }
    int inside = 0;
    while (inside < 100) {
      const double x = px(rng), y = py(rng);
      const Slab s = slab(cam.ray(x, y), kCell);
      if (!s.hit) continue;
      ++inside;
      bool found = false;
      for (const auto& p : polys) {
        double tf = 0, tb = 0;
        if (!interpolate(p, x, y, tf, tb)) continue;
        found = true;
        EXPECT_NEAR(tf, s.t0, 1e-9);
        EXPECT_NEAR(tb, s.t1, 1e-9);
        break;
      }
      EXPECT_TRUE(found) << x << ", " << y;
    }
  }
}

TEST(CellProjection, PerspectiveVerticesMatchTheSlabTest) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 100; ++trial) {
    const Camera cam = camera_along(Projection::Perspective, kCell, random_direction(rng));
    const auto polys = project_cell(cam, kCell, kScalars);
    ASSERT_FALSE(polys.empty());
    const double hull = hull_area(cam, kCell);
    EXPECT_NEAR(sum_area(polys), hull, 1e-9 * hull);
    expect_finite(polys);
    for (const auto& p : polys)
      for (const auto& v : p.vertices) {
        const Ray r = cam.ray(v.x, v.y);
        const Slab s = slab(r, kCell);
        // A silhouette vertex may miss by rounding; its thickness is then ~0.
        if (s.hit) {
          EXPECT_NEAR(v.t_front, s.t0, 1e-9);
          EXPECT_NEAR(v.t_back, s.t1, 1e-9);
        } else {
          EXPECT_NEAR(v.thickness(), 0.0, 1e-9);
        }
        EXPECT_NEAR(v.s_front, trilinear(kCell, kScalars, r, v.t_front), 1e-9);
        EXPECT_NEAR(v.s_back, trilinear(kCell, kScalars, r, v.t_back), 1e-9);
      }
  }
}

TEST(CellProjection, PerspectiveCellReachingTheEyeIsNotProjected) {
  const Camera cam = make_camera(Projection::Perspective, {0.8, 0.15, 1.0}, {0.8, 0.15, -3});
  EXPECT_TRUE(project_cell(cam, kCell, kScalars).empty());
}

TEST(CellProjection, RegionCountsFollowTheViewClass) {
  const Box cube{{0, 0, 0}, {1, 1, 1}};
  const std::array<float, 8> s{};
  const std::pair<Vec3d, int> cases[] = {{{0, 0, 1}, 1},     {{0.4, 0, 1}, 3}, {{1, 0, 1}, 2},
                                         {{1, 1, 1}, 6},     {{1, 0.3, 1}, 6}, {{0.3, 0.5, 1}, 7},
                                         {{-0.7, 0.2, -0.4}, 7}, {{0, -1, 0}, 1}};
  for (const auto& [d, n] : cases) {
    EXPECT_EQ(parallel_region_count(d), n);
    const Camera cam = camera_along(Projection::Parallel, cube, d);
    const auto polys = project_cell(cam, cube, s);
    EXPECT_EQ(int(polys.size()), n) << d[0] << " " << d[1] << " " << d[2];
    const double hull = hull_area(cam, cube);
    EXPECT_NEAR(sum_area(polys), hull, 1e-9 * hull);
  }
}

TEST(CellProjection, NearAxisAndEdgeOnViewsStayFinite) {
  const Vec3d dirs[] = {{1e-7, 0, 1}, {1e-7, 2e-7, -1}, {1e-13, 0, 1}, {1, 1e-10, 1e-10},
                        {0, 1e-9, 1},  {1, 1 + 1e-12, 0.5}, {3e-6, 1, 1e-8}};
  for (Projection proj : {Projection::Parallel, Projection::Perspective})
    for (const Vec3d& d : dirs) {
      const Camera cam = camera_along(proj, kCell, d);
      const auto polys = project_cell(cam, kCell, kScalars);
      ASSERT_FALSE(polys.empty());
      expect_finite(polys);
      const double hull = hull_area(cam, kCell);
      EXPECT_NEAR(sum_area(polys), hull, 1e-9 * hull);
      for (const auto& p : polys) {
        EXPECT_GT(signed_area(points(p)), 1e-12 * hull);
        EXPECT_NE(classify_face(cam, kCell, p.front_face), FaceSide::EdgeOn);
        EXPECT_NE(classify_face(cam, kCell, p.back_face), FaceSide::EdgeOn);
      }
    }
  // Exactly edge-on faces are neither front nor back.
  const Camera axis = camera_along(Projection::Parallel, kCell, {0, 0, 1});
  for (int f = 0; f < 4; ++f) EXPECT_EQ(classify_face(axis, kCell, f), FaceSide::EdgeOn);
}

// The paper's 3^3 3DCheckerBoard in its front view (the default ViewSpec): the 2 x 2 x 2 cells
// project to four abutting squares, one polygon per cell. Every polygon vertex lies on a grid
// column whose front and back corners have opposite parity, one H and one L, so the
// vertex averages (f_front + f_back) / 2 are all (H + L) / 2 and every polygon is homogeneous:
// that is why [KWP] Fig. 6 D shows flat squares instead of a checkerboard.
TEST(CellProjection, CheckerboardFrontViewIsHomogeneous) {
  const Box grid{{0, 0, 0}, {2, 2, 2}};
  const Camera cam(ViewSpec{}, grid, 256, 256);
  auto value = [](int i, int j, int k) { return (i + j + k) % 2 == 0 ? 255.0f : 0.0f; };
  double area = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const Box cell{{double(i), double(j), double(k)}, {i + 1.0, j + 1.0, k + 1.0}};
        std::array<float, 8> s;
        for (int c = 0; c < 8; ++c) s[c] = value(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2));
        const auto polys = project_cell(cam, cell, s);
        ASSERT_EQ(polys.size(), 1u);
        ASSERT_EQ(polys[0].vertices.size(), 4u);
        if (k == 1) area += signed_area(points(polys[0]));
        for (const auto& v : polys[0].vertices) {
          EXPECT_NEAR(v.thickness(), 1.0, 1e-12);
          EXPECT_NEAR(std::abs(v.s_front - v.s_back), 255.0, 1e-9);
          EXPECT_NEAR(0.5 * (v.s_front + v.s_back), 127.5, 1e-9);
        }
      }
  // Four abutting squares cover the 2 x 2 grid exactly (the view window is 2 units high).
  EXPECT_NEAR(area, (256.0 / 2) * (256.0 / 2) * 4, 1e-6);
}

}  // namespace
}  // namespace dvrdiff::footprints
