// Ray geometry at its degenerate cases: rays grazing the volume's edges, corners and faces;
// rays running along cell faces and through grid corners (CF and REG); the eye inside the
// volume; degenerate and sliver cell-projection polygons. A constant extinction makes every
// image exact: 1 - (1 - alpha0)^chord, with the chord from a long-double slab test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "data/generators.hpp"
#include "footprints/cell_projection.hpp"
#include "tests/stability/stability_util.hpp"

namespace dvrdiff::stability {
namespace {

constexpr double kAlpha0 = 0.3;

struct Pattern {
  const char* name;
  SamplingSpec sampling;
};

std::vector<Pattern> patterns() {
  std::vector<Pattern> out;
  SamplingSpec s;
  s.step = 0.5;
  out.push_back({"REG entry", s});
  s.origin = RegularOrigin::Global;
  s.step = 0.37;
  out.push_back({"REG global", s});
  s = {};
  s.pattern = SamplingPattern::CellFace;
  out.push_back({"CF all", s});
  s.faces = CellFaces::Principal;
  out.push_back({"CF principal", s});
  s = {};
  s.pattern = SamplingPattern::VolumeSlicing;
  s.spacing = 0.6;
  out.push_back({"VS view", s});
  s.orientation = SliceOrientation::Object;
  out.push_back({"VS object", s});
  return out;
}

// The domain the data location gives a unit-spaced grid: CELL the grid box, VOXEL half a
// spacing more on each side.
Box domain_of(const Volume& v, DataLocation location) {
  return location == DataLocation::Voxel ? expand(grid_box(v), 0.5) : grid_box(v);
}

bool on_boundary_plane(const Ray& ray, const Box& box) {
  for (int a = 0; a < 3; ++a)
    if (ray.direction[a] == 0 && (ray.origin[a] == box.lo[a] || ray.origin[a] == box.hi[a]))
      return true;
  return false;
}

std::string text(const Vec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%g, %g, %g)", v[0], v[1], v[2]);
  return buffer;
}

// Every pixel's opacity against the slab law on its own ray, `tolerance` relative to it.
void expect_slab_law(const Spec& s, const Volume& v, const Frame& f, const Box& domain,
                     const std::string& what, double tolerance = 1e-6) {
  const Camera camera(s.view, grid_box(v), s.image.width, s.image.height);
  const double a0 = classified(kAlpha0);
  int failures = 0;
  for (int y = 0; y < s.image.height; ++y)
    for (int x = 0; x < s.image.width; ++x) {
      const Ray ray = camera.ray(x + 0.5, y + 0.5);
      const double length = chord(ray, domain);
      const double expected = -std::expm1(length * std::log1p(-a0));
      const double got = f.image.at(x, y).a;
      // A ray lying in a face plane of the domain is on its boundary: inside for the ray
      // caster's closed box, outside for a rasterizer's tie rule. Either answer is right.
      if (on_boundary_plane(ray, domain) && got == 0.0f) continue;
      if (std::fabs(got - expected) > tolerance * expected + 1e-12 && failures++ < 4)
        ADD_FAILURE() << what << ": pixel " << x << "," << y << " chord " << length
                      << " alpha " << got << ", expected " << expected;
    }
  expect_bounded(f.image, what);
}

struct GrazingView {
  const char* name;
  Vec3 look_at, direction;  // the view looks along -direction
  Vec3 up;
};

// Views whose rays pass within extent/2 of an edge, a corner or along a face of [0,4]^3.
const GrazingView kGrazingViews[] = {
    {"edge x=z=4", {4, 2, 4}, {1, 0, 1}, {0, 1, 0}},
    {"corner (4,4,4)", {4, 4, 4}, {1, 1, 1}, {0, 1, 0}},
    {"corner (0,0,4) shallow", {0, 0, 4}, {-1, -0.3, 0.05}, {0, 0, 1}},
    {"face z=4", {2, 2, 4}, {1, 0, 0}, {0, 1, 0}},
};

Spec grazing_spec(Spec s, const GrazingView& g, double extent, bool perspective) {
  const double n = std::sqrt(g.direction[0] * g.direction[0] + g.direction[1] * g.direction[1] +
                             g.direction[2] * g.direction[2]);
  s.view.units = ViewUnits::World;
  s.view.look_at = g.look_at;
  s.view.eye = {g.look_at[0] + 20 * g.direction[0] / n, g.look_at[1] + 20 * g.direction[1] / n,
                g.look_at[2] + 20 * g.direction[2] / n};
  s.view.up = g.up;
  s.view.parallel_extent = extent;
  if (perspective) {
    s.view.projection = Projection::Perspective;
    s.view.fov = 2 * std::atan(0.5 * extent / 20) * 180 / M_PI;
  }
  return s;
}

TEST(GeometryStability, GrazingRaysRaycast) {
  const Volume v = constant_volume({5, 5, 5}, 100.0f);
  for (const GrazingView& g : kGrazingViews)
    for (double extent : {1e-6, 1e-3, 0.5})
      for (bool perspective : {false, true})
        for (DataLocation location : {DataLocation::Cell, DataLocation::Voxel})
          for (const Pattern& p : patterns()) {
            Spec s = slab_spec(kAlpha0, 17, 5);
            s.reconstruction.sampling = p.sampling;
            s.reconstruction.data_location = location;
            // VOXEL moves the domain's faces by half a voxel: aim at them instead.
            GrazingView aimed = g;
            if (location == DataLocation::Voxel)
              for (int a = 0; a < 3; ++a)
                aimed.look_at[a] += aimed.look_at[a] == 4 ? 0.5 : (aimed.look_at[a] == 0 ? -0.5 : 0);
            s = grazing_spec(s, aimed, extent, perspective);
            const Frame f = render(s, v);
            expect_slab_law(s, v, f, domain_of(v, location),
                            std::string(g.name) + " extent " + std::to_string(extent) +
                                (perspective ? " perspective " : " parallel ") + p.name +
                                (location == DataLocation::Voxel ? " VOXEL" : " CELL"));
          }
}

TEST(GeometryStability, GrazingRaysCellProjection) {
  const Volume v = constant_volume({5, 5, 5}, 100.0f);
  for (const GrazingView& g : kGrazingViews) {
    // The diagonal corner view puts pixel centres on projected cell corners: see below.
    if (std::string(g.name) == "corner (4,4,4)") continue;
    for (double extent : {1e-6, 1e-3, 0.5}) {
      const Spec s = grazing_spec(cell_projection_slab_spec(kAlpha0, 17, 5), g, extent, false);
      const Frame f = render(s, v);
      // Depths are interpolated across polygons whose vertices are up to 4 / extent pixels
      // away: the chord keeps about 1e-16 * (4 / extent) / chord of relative precision.
      expect_slab_law(s, v, f, grid_box(v),
                      std::string("cell projection ") + g.name + " extent " + std::to_string(extent),
                      extent < 1e-5 ? 1e-3 : 1e-6);
    }
  }
}

// Looking along a cell's diagonal, its two corners on the line of sight project onto one
// point, where all of its polygons meet; a pixel centre there must be covered exactly once.
TEST(GeometryStability, RaysThroughProjectedCornersCellProjection) {
  for (int n : {2, 5})
    for (int size : {1, 3, 17}) {
      const Volume v = constant_volume({n, n, n}, 100.0f);
      const double c = n - 1.0, d = 20 / std::sqrt(3.0);
      Spec s = cell_projection_slab_spec(kAlpha0, size, size);
      s.view.units = ViewUnits::World;
      s.view.look_at = {c, c, c};
      s.view.eye = {c + d, c + d, c + d};
      s.view.parallel_extent = size == 17 ? 0.5 * c : c;
      RenderOptions options;
      options.records = true;
      const Frame f = render(s, v, options);
      const int m = size / 2;
      const double expected = -std::expm1(c * std::sqrt(3.0) * std::log1p(-classified(kAlpha0)));
      EXPECT_NEAR(f.image.at(m, m).a, expected, 1e-6) << n << "^3, " << size << " px";
      double covered = 0;
      for (const SampleRecord& r : f.records->pixel(m, m)) covered += r.t1 - r.t0;
      EXPECT_NEAR(covered, c * std::sqrt(3.0), 1e-5) << n << "^3, " << size << " px";
    }
}

// Rays on the grid lines x = i, y = j (pixel centres exactly on them, including the domain's
// own edges): CF and REG cover each chord exactly once, and the records' scalars at the grid
// points are the data.
TEST(GeometryStability, RaysAlongCellFaces) {
  const Volume ramp = data::ramp(5, RampAxis::Z, 0, 255);  // value 63.75 k
  for (const char* pattern : {"CF", "REG"}) {
    Spec s = slab_spec(kAlpha0, 5, 5);
    s.view.units = ViewUnits::World;
    s.view.eye = {2, 2, 10};
    s.view.look_at = {2, 2, 0};
    s.view.parallel_extent = 5;  // pixel centres at 0, 1, 2, 3, 4
    if (std::string(pattern) == "CF") s.reconstruction.sampling.pattern = SamplingPattern::CellFace;
    s.color_lighting.opacity_correction = OpacityCorrection::Power;
    RenderOptions options;
    options.records = true;
    const Frame f = render(s, ramp, options);
    expect_bounded(*f.records, pattern);
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x) {
        const auto recs = f.records->pixel(x, y);
        ASSERT_EQ(recs.size(), 4u) << pattern << " " << x << "," << y;
        double total = 0;
        for (std::size_t r = 0; r < recs.size(); ++r) {
          EXPECT_NEAR(recs[r].t1 - recs[r].t0, 1.0, 1e-5) << pattern;
          if (r > 0) {
            EXPECT_EQ(recs[r].t0, recs[r - 1].t1) << pattern << ": gap or overlap";
          }
          // Front to back from z = 4: the interval [z - 1, z] is sampled at its front, z.
          EXPECT_NEAR(recs[r].scalar, 63.75 * double(4 - r), 1e-4) << pattern;
          total += recs[r].t1 - recs[r].t0;
        }
        EXPECT_NEAR(total, 4.0, 1e-5);
        EXPECT_NEAR(f.image.at(x, y).a, 1.0 - std::pow(1.0 - classified(kAlpha0), 4.0), 1e-6);
      }
  }
}

// Rays through grid corners: the main diagonal (parallel and perspective) and a face
// diagonal. Crossings of two or three planes at one point make one sample, never an empty
// interval, and the scalars there are the data.
TEST(GeometryStability, RaysThroughCorners) {
  const Volume ramp = data::ramp(5, RampAxis::XYZ, 0, 255);  // (i + j + k) 255 / 12
  struct Case {
    Vec3 eye, look_at, up;
    std::size_t intervals;
    double length;  // of each interval
  };
  const double s3 = std::sqrt(3.0), s2 = std::sqrt(2.0);
  const Case cases[] = {{{10, 10, 10}, {2, 2, 2}, {0, 0, 1}, 4, s3},
                        {{10, 10, 2}, {2, 2, 2}, {0, 0, 1}, 4, s2}};
  for (const Case& c : cases)
    for (bool perspective : {false, true})
      for (const char* pattern : {"CF", "REG"}) {
        Spec s = slab_spec(kAlpha0, 1, 1);
        s.view.units = ViewUnits::World;
        s.view.eye = c.eye;
        s.view.look_at = c.look_at;
        s.view.up = c.up;
        if (perspective) s.view.projection = Projection::Perspective;
        if (std::string(pattern) == "CF") {
          s.reconstruction.sampling.pattern = SamplingPattern::CellFace;
        } else {
          s.reconstruction.sampling.step = c.length;  // samples land on the corners
        }
        RenderOptions options;
        options.records = true;
        const Frame f = render(s, ramp, options);
        const std::string what = std::string(pattern) + (perspective ? " perspective" : " parallel") +
                                 " length " + std::to_string(c.length);
        expect_bounded(*f.records, what);
        const auto recs = f.records->pixel(0, 0);
        ASSERT_EQ(recs.size(), c.intervals) << what;
        double total = 0;
        for (std::size_t r = 0; r < recs.size(); ++r) {
          EXPECT_NEAR(recs[r].t1 - recs[r].t0, c.length, 1e-5) << what;
          const double corner = 4.0 - double(r);  // (corner, corner, z) front to back
          const double k = c.eye[2] == 2 ? 2.0 : corner;
          EXPECT_NEAR(recs[r].scalar, (2 * corner + k) * 255.0 / 12.0, 2e-4) << what << " " << r;
          total += recs[r].t1 - recs[r].t0;
        }
        EXPECT_NEAR(total, double(c.intervals) * c.length, 1e-5) << what;
        EXPECT_NEAR(f.image.at(0, 0).a,
                    1.0 - std::pow(1.0 - classified(kAlpha0), double(c.intervals) * c.length),
                    1e-6)
            << what;
      }
}

// A perspective eye inside the volume sees what lies in front of it: each ray's chord is the
// distance to the domain's exit. Eyes on a grid point, on a cell face and off the grid.
TEST(GeometryStability, EyeInsideTheVolumeRaycast) {
  const Volume v = constant_volume({9, 9, 9}, 50.0f);  // grid box [0, 8]^3
  const Vec3 eyes[] = {{4, 4, 4}, {3.3, 4.1, 2.7}, {4, 2.5, 0.001}};
  const Vec3 looks[] = {{4, 4, 0}, {8, 7, 6}, {1, 0, 0.001}};
  for (int e = 0; e < 3; ++e)
    for (DataLocation location : {DataLocation::Cell, DataLocation::Voxel})
      for (const Pattern& p : patterns()) {
        Spec s = slab_spec(kAlpha0, 9, 7);
        s.view.projection = Projection::Perspective;
        s.view.units = ViewUnits::World;
        s.view.eye = eyes[e];
        s.view.look_at = looks[e];
        s.view.up = {0, 1, 0.3};
        s.view.fov = 100;
        s.reconstruction.sampling = p.sampling;
        s.reconstruction.data_location = location;
        const Frame f = render(s, v);
        expect_slab_law(s, v, f, domain_of(v, location),
                        std::string("eye ") + std::to_string(e) + " " + p.name +
                            (location == DataLocation::Voxel ? " VOXEL" : " CELL"));
      }
}

// The same for coherent projection, which does not render cells that reach the eye plane.
TEST(GeometryStability, EyeInsideTheVolumeCellProjection) {
  const Volume v = constant_volume({9, 9, 9}, 50.0f);
  Spec s = cell_projection_slab_spec(kAlpha0, 9, 7);
  s.view.projection = Projection::Perspective;
  s.view.units = ViewUnits::World;
  s.view.eye = {3.3, 4.1, 2.7};
  s.view.look_at = {8, 7, 6};
  s.view.fov = 100;
  const Frame f = render(s, v);
  expect_slab_law(s, v, f, grid_box(v), "coherent projection, eye inside");
}

// --- cell projection polygons -------------------------------------------------------------

Camera parallel_camera(const Vec3& direction, int size = 64, double extent = 3.0) {
  ViewSpec view;
  view.units = ViewUnits::World;
  view.look_at = {0.5, 0.5, 0.5};
  view.eye = {0.5 - 10 * direction[0], 0.5 - 10 * direction[1], 0.5 - 10 * direction[2]};
  view.up = std::fabs(direction[1]) > 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  view.parallel_extent = extent;
  return Camera(view, Box{{0, 0, 0}, {1, 1, 1}}, size, size);
}

// The thickness integral of a cell's polygons over the screen is the cell's volume (parallel
// views: depths are linear across each polygon, so the fan sum is exact). Returns the
// absolute error in world units^3, with the silhouette area (world units^2) for the bound.
struct PolygonCheck {
  double error = 0, area = 0, volume = 0;
  bool bounded(double relative = 1e-6) const { return error <= relative * volume + 1e-12 * area; }
};

PolygonCheck check_polygons(const Vec3& d, const Box& cell, const std::string& what) {
  const std::array<float, 8> scalars = {0, 10, 20, 30, 40, 50, 60, 255};
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const Camera camera = parallel_camera({d[0] / n, d[1] / n, d[2] / n});
  const auto polygons = footprints::project_cell(camera, cell, scalars);
  const auto hull = footprints::silhouette(camera, cell);
  double area = 0, integral = 0;
  for (const auto& poly : polygons) {
    EXPECT_GE(poly.vertices.size(), 3u) << what;
    for (const auto& v : poly.vertices) {
      EXPECT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.t_front) &&
                  std::isfinite(v.t_back) && std::isfinite(v.s_front) && std::isfinite(v.s_back))
          << what;
      EXPECT_GE(v.thickness(), -1e-9) << what;
      for (double sv : {v.s_front, v.s_back}) {
        EXPECT_GE(sv, -1e-9) << what;
        EXPECT_LE(sv, 255 + 1e-9) << what;
      }
    }
    const auto& v = poly.vertices;
    for (std::size_t q = 1; q + 1 < v.size(); ++q) {
      const double a = 0.5 * ((v[q].x - v[0].x) * (v[q + 1].y - v[0].y) -
                              (v[q].y - v[0].y) * (v[q + 1].x - v[0].x));
      EXPECT_GE(a, -1e-9) << what;
      area += a;
      integral += a * (v[0].thickness() + v[q].thickness() + v[q + 1].thickness()) / 3;
    }
  }
  const double hull_area = hull.empty() ? 0.0 : footprints::signed_area(hull);
  EXPECT_NEAR(area, hull_area, 1e-9 * hull_area + 1e-9) << what << ": the polygons do not tile the silhouette";
  const double scale = 64.0 / 3.0;  // pixels per world unit of parallel_camera
  PolygonCheck c;
  c.volume = (cell.hi[0] - cell.lo[0]) * (cell.hi[1] - cell.lo[1]) * (cell.hi[2] - cell.lo[2]);
  c.error = std::fabs(integral / (scale * scale) - c.volume);
  c.area = hull_area / (scale * scale);
  return c;
}

const Box kCells[] = {{{0, 0, 0}, {1, 1, 1}}, {{0, 0, 0}, {1, 1e-9, 1}}, {{0.2, 0, 0}, {0.8, 1, 0.01}}};

// For view directions exactly on an axis, within 1e-13 of it (treated as on it), a little off
// it, at the ties between region classes and generic: every polygon vertex finite with
// t_back >= t_front and scalars within the corners' range, the polygons tile the silhouette,
// and the thickness integrates to the cell's volume (to 1e-6 of it, or an average thickness
// error of 1e-12 world units for cells thinner than that). Also a unit cube, a cell 1e-9 thin
// and a flat one.
TEST(GeometryStability, SliverAndDegeneratePolygons) {
  const Vec3 directions[] = {{0, 0, 1},        {1e-15, 0, 1},     {1e-13, 0, 1},
                             {1e-5, 0, 1},     {1e-4, 0, 1},      {1e-3, 0, 1},
                             {1, 1, 1e-13},    {1, 1, 1},         {1, 1 + 1e-12, 1},
                             {-0.3, 1e-14, 1}, {1, 0, 0},         {0, -1, 1e-300},
                             {0.3, 0.4, 0.866}};
  for (const Vec3& d : directions)
    for (const Box& cell : kCells) {
      const std::string what = "direction " + text(d) + ", cell " + text(cell.hi);
      const PolygonCheck c = check_polygons(d, cell, what);
      EXPECT_TRUE(c.bounded()) << what << ": thickness integral off by " << c.error << " of " << c.volume;
    }
  // A cell of zero extent has no polygons.
  const std::array<float, 8> scalars{};
  EXPECT_TRUE(footprints::project_cell(parallel_camera({0.3, 0.4, 0.866}), Box{{0, 0, 0}, {1, 0, 1}}, scalars).empty());
}

// The same in views 1e-12 to 1e-6 off an axis or off a region-class tie. The polygons take
// their depths from their own labelled faces, so nearly edge-on faces do not spoil them and
// the thickness integral holds 1e-6 of the volume. Except where no method can: in a cell
// 1e-9 thin seen 1e-7 off its face, the rays leave through faces at cosine 1e-7, and a depth
// read off the plane of a face at cosine c, at a screen point known to the rounding of its
// coordinates (eps |p|, |p| <= 4 here), is off by about eps |p| / c. For such sliver cells
// (thinnest extent under 1e-6 of the largest) the bound adds 256 eps |p| / c_min per unit of
// projected area, c_min the smallest non-zero direction cosine.
TEST(GeometryStability, NearDegenerateViewsKeepTheThickness) {
  const Vec3 directions[] = {{1e-12, 0, 1},  {1e-12, 1e-12, 1}, {1e-11, 0, 1}, {1e-10, 0, 1},
                             {1e-9, 0, 1},   {1e-8, 0, 1},      {1e-7, 1e-7, 1}, {1, 1e-12, 1},
                             {1, 1e-9, 1},   {1, 1, 1e-10},     {1, 1, 1e-7},  {1, 1, 1e-9},
                             {1, 1 - 1e-6, 1e-6}};
  for (const Vec3& d : directions)
    for (const Box& cell : kCells) {
      const std::string what = "direction " + text(d) + ", cell " + text(cell.hi);
      const PolygonCheck c = check_polygons(d, cell, what);
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      double c_min = 1;
      for (double di : d)
        if (di != 0) c_min = std::min(c_min, std::fabs(di) / n);
      double thinnest = std::numeric_limits<double>::infinity(), largest = 0;
      for (int a = 0; a < 3; ++a) {
        thinnest = std::min(thinnest, cell.hi[a] - cell.lo[a]);
        largest = std::max(largest, cell.hi[a] - cell.lo[a]);
      }
      const bool sliver = thinnest < 1e-6 * largest;
      const double conditioning = sliver ? 256 * std::numeric_limits<double>::epsilon() * 4 / c_min : 0.0;
      EXPECT_LE(c.error, 1e-6 * c.volume + 1e-12 * c.area + conditioning * c.area)
          << what << ": thickness integral off by " << c.error << " of " << c.volume;
    }
}

// Coherent projection over a constant field with anisotropic spacing: every pixel keeps the
// slab law and its records add up to its chord, so no sliver loses or doubles coverage.
void expect_cell_projection_exact(const Vec3& d, double tolerance) {
  const Volume v = constant_volume({4, 3, 5}, 100.0f, {1, 1.5, 0.75});
  Spec s = cell_projection_slab_spec(kAlpha0, 24, 24);
  s.view.units = ViewUnits::World;
  s.view.look_at = {1.5, 1.5, 1.5};
  s.view.eye = {1.5 + 20 * d[0], 1.5 + 20 * d[1], 1.5 + 20 * d[2]};
  s.view.up = std::fabs(d[1]) > 0.5 ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
  s.view.parallel_extent = 6;
  RenderOptions options;
  options.records = true;
  const Frame f = render(s, v, options);
  const std::string what = "direction " + text(d);
  // The unit of opacity correction is the smallest spacing, 0.75: compare in that unit.
  const Camera camera(s.view, grid_box(v), 24, 24);
  int failures = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const double length = chord(camera.ray(x + 0.5, y + 0.5), grid_box(v)) / 0.75;
      const double expected = -std::expm1(length * std::log1p(-classified(kAlpha0)));
      double sum = 0;
      for (const SampleRecord& r : f.records->pixel(x, y)) sum += r.t1 - r.t0;
      const double got = f.image.at(x, y).a;
      if ((std::fabs(got - expected) > tolerance || std::fabs(sum - length * 0.75) > 10 * tolerance) &&
          failures++ < 4)
        ADD_FAILURE() << what << " pixel " << x << "," << y << ": alpha " << got << ", expected "
                      << expected << "; records cover " << sum << " of " << length * 0.75;
    }
  expect_bounded(f.image, what);
  expect_bounded(*f.records, what);
}

TEST(GeometryStability, CellProjectionInNearAxisViews) {
  for (const Vec3& d : {Vec3{0, 0, 1}, Vec3{1e-13, 0, 1}, Vec3{1e-5, 0, 1}, Vec3{1, 1, 1e-13},
                        Vec3{1, 1, 1}, Vec3{0.3, 0.4, 0.866}})
    expect_cell_projection_exact(d, 1e-6);
}

TEST(GeometryStability, CellProjectionInNearDegenerateViews) {
  for (const Vec3& d : {Vec3{1e-12, 1e-12, 1}, Vec3{1e-9, 0, 1}, Vec3{1e-7, 1e-7, 1},
                        Vec3{1, 1e-8, 1e-8}, Vec3{1, 1.5, 1e-9}})
    expect_cell_projection_exact(d, 1e-6);
}

}  // namespace
}  // namespace dvrdiff::stability
