#include "footprints/cell_projection.hpp"
#include "base/vec_math.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dvrdiff::footprints {
namespace {

constexpr double kEdgeOn = 1e-12;   // |cos| (parallel) or relative eye distance: edge-on
constexpr double kMinArea = 1e-11;  // polygons below this fraction of the silhouette drop
constexpr double kSamePoint = 1e-12;  // fraction of the silhouette size: merged vertices
constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d scaled(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

double cross2(const ScreenPoint& o, const ScreenPoint& a, const ScreenPoint& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// The inverse of Camera::ray, read off the camera by three rays: the world offsets (parallel)
// or the image-plane offsets at unit depth (perspective) of one pixel step in x and in y.
struct ScreenMap {
  bool perspective = false;
  Vec3d eye{}, forward{}, base{}, ex{}, ey{};
  double ex2 = 1, ey2 = 1;

  explicit ScreenMap(const Camera& camera)
      : perspective(camera.perspective()), eye(camera.eye()), forward(camera.forward()) {
    const Ray r00 = camera.ray(0.0, 0.0), r10 = camera.ray(1.0, 0.0), r01 = camera.ray(0.0, 1.0);
    auto at_unit_depth = [&](const Ray& r) {
      return perspective ? scaled(r.direction, 1.0 / dot(r.direction, forward)) : r.origin;
    };
    base = at_unit_depth(r00);
    ex = sub(at_unit_depth(r10), base);
    ey = sub(at_unit_depth(r01), base);
    ex2 = dot(ex, ex);
    ey2 = dot(ey, ey);
  }

  ScreenDepth project(const Vec3d& p) const {
    ScreenDepth out;
    const Vec3d q = sub(p, eye);
    const double z = dot(q, forward);
    Vec3d w = p;
    if (perspective) {
      out.depth = std::sqrt(dot(q, q));
      if (!(z > 0)) return ScreenDepth{{}, -out.depth};
      w = scaled(q, 1.0 / z);
    } else {
      out.depth = z;
    }
    const Vec3d d = sub(w, base);
    out.p = {dot(d, ex) / ex2, dot(d, ey) / ey2};
    return out;
  }
};

Vec3d corner(const Box& b, int c) {
  return {(c & 1) ? b.hi[0] : b.lo[0], (c & 2) ? b.hi[1] : b.lo[1], (c & 4) ? b.hi[2] : b.lo[2]};
}

// The 4 corner indices of a face, in cyclic order.
std::array<int, 4> face_corners(int face) {
  const int a = face / 2, b = (a + 1) % 3, c = (a + 2) % 3;
  const int base = (face % 2) << a;
  return {base, base | (1 << b), base | (1 << b) | (1 << c), base | (1 << c)};
}

bool valid_cell(const Box& b) {
  for (int a = 0; a < 3; ++a)
    if (!(b.hi[a] - b.lo[a] > 0) || !std::isfinite(b.hi[a] - b.lo[a])) return false;
  return true;
}

std::vector<ScreenPoint> hull(std::vector<ScreenPoint> pts) {  // Andrew's monotone chain
  std::sort(pts.begin(), pts.end(), [](const ScreenPoint& a, const ScreenPoint& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  std::vector<ScreenPoint> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

// Sutherland–Hodgman: `subject` clipped by the convex `clip`, both of positive orientation.
std::vector<ScreenPoint> clip_convex(std::vector<ScreenPoint> subject,
                                     const std::vector<ScreenPoint>& clip) {
  for (std::size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const ScreenPoint& a = clip[e];
    const ScreenPoint& b = clip[(e + 1) % clip.size()];
    std::vector<ScreenPoint> out;
    for (std::size_t i = 0; i < subject.size(); ++i) {
      const ScreenPoint& p = subject[i];
      const ScreenPoint& q = subject[(i + 1) % subject.size()];
      const double dp = cross2(a, b, p), dq = cross2(a, b, q);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) {
        const double s = dp / (dp - dq);
        out.push_back({p.x + s * (q.x - p.x), p.y + s * (q.y - p.y)});
      }
    }
    subject = std::move(out);
  }
  return subject;
}

// Drops consecutive vertices closer than `tol`, and the closing duplicate.
void merge_close(std::vector<ScreenPoint>& poly, double tol) {
  std::vector<ScreenPoint> out;
  for (const ScreenPoint& p : poly)
    if (out.empty() || std::hypot(p.x - out.back().x, p.y - out.back().y) > tol) out.push_back(p);
  while (out.size() > 1 &&
         std::hypot(out.front().x - out.back().x, out.front().y - out.back().y) <= tol)
    out.pop_back();
  poly = std::move(out);
}

double trilinear(const Box& b, const std::array<float, 8>& s, const Vec3d& p) {
  double u[3];
  for (int a = 0; a < 3; ++a) u[a] = std::clamp((p[a] - b.lo[a]) / (b.hi[a] - b.lo[a]), 0.0, 1.0);
  double v = 0;
  for (int c = 0; c < 8; ++c)
    v += s[c] * ((c & 1) ? u[0] : 1 - u[0]) * ((c & 2) ? u[1] : 1 - u[1]) *
         ((c & 4) ? u[2] : 1 - u[2]);
  return v;
}

struct CellView {
  std::array<FaceSide, kCellFaces> side{};
  double t_lo = 0, t_hi = 0;  // bounds of any depth inside the cell
};

// Entry and exit of the ray through (x, y) of a polygon labelled (front, back): the
// intersections with those two face planes, clamped to the cell's depth range so that
// slivers stay finite. Inside the polygon's region this is the slab test without edge-on
// faces (the last front-face plane crossed going in, the first back-face plane going out:
// they are the polygon's own faces there); taking the labelled faces keeps the depths of
// the well-conditioned polygons exact when another face is nearly edge-on, whose plane
// intersection is ill-conditioned (a view 1e-12 off an axis: its t is off by O(1)).
ProjectedVertex vertex_at(const Camera& camera, const Box& cell, const CellView& view,
                          const std::array<float, 8>& scalars, ScreenPoint p, int front, int back) {
  const Ray r = camera.ray(p.x, p.y);
  auto plane = [&](int f) {
    const int a = f / 2;
    return ((f % 2 ? cell.hi[a] : cell.lo[a]) - r.origin[a]) / r.direction[a];
  };
  double tf = plane(front), tb = plane(back);
  if (!std::isfinite(tf)) tf = view.t_lo;
  if (!std::isfinite(tb)) tb = view.t_hi;
  tf = std::clamp(tf, view.t_lo, view.t_hi);
  tb = std::clamp(tb, tf, view.t_hi);
  auto at = [&](double t) {
    return Vec3d{r.origin[0] + t * r.direction[0], r.origin[1] + t * r.direction[1],
                 r.origin[2] + t * r.direction[2]};
  };
  return {p.x, p.y, tf, tb, trilinear(cell, scalars, at(tf)), trilinear(cell, scalars, at(tb))};
}

}  // namespace

FaceSide classify_face(const Camera& camera, const Box& cell, int face) noexcept {
  const int a = face / 2;
  const bool hi = face % 2 != 0;
  double g = 0;  // > 0: the outside of the face is towards the viewer
  if (camera.perspective()) {
    const double plane = hi ? cell.hi[a] : cell.lo[a];
    double scale = 0;
    for (int k = 0; k < 3; ++k)
      scale = std::max({scale, cell.hi[k] - cell.lo[k], std::abs(camera.eye()[k] - plane)});
    g = (hi ? camera.eye()[a] - plane : plane - camera.eye()[a]) / scale;
  } else {
    // Relative to the face's share of the projected area: |d_a| / e_a against the largest
    // |d_b| / e_b (the m_a of parallel_region_count), so that a thin cell's long faces are
    // not taken for edge-on ones.
    double m = 0;
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(camera.forward()[k]) / (cell.hi[k] - cell.lo[k]));
    g = (hi ? -camera.forward()[a] : camera.forward()[a]) / (cell.hi[a] - cell.lo[a]);
    g = m > 0 ? g / m : 0.0;
  }
  if (g > kEdgeOn) return FaceSide::Front;
  if (g < -kEdgeOn) return FaceSide::Back;
  return FaceSide::EdgeOn;
}

ScreenDepth project_point(const Camera& camera, const Vec3d& world) noexcept {
  return ScreenMap(camera).project(world);
}

double signed_area(const std::vector<ScreenPoint>& poly) noexcept {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const ScreenPoint& p = poly[i];
    const ScreenPoint& q = poly[(i + 1) % poly.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

std::vector<ScreenPoint> silhouette(const Camera& camera, const Box& cell) {
  if (!valid_cell(cell)) return {};
  const ScreenMap map(camera);
  std::vector<ScreenPoint> pts;
  for (int c = 0; c < 8; ++c) {
    const Vec3d w = corner(cell, c);
    if (camera.perspective() && !(dot(sub(w, map.eye), map.forward) > 0)) return {};
    pts.push_back(map.project(w).p);
  }
  return hull(std::move(pts));
}

std::vector<ProjectedPolygon> project_cell(const Camera& camera, const Box& cell,
                                           const std::array<float, 8>& corner_scalars) {
  const std::vector<ScreenPoint> outline = silhouette(camera, cell);
  if (outline.size() < 3) return {};
  const ScreenMap map(camera);

  CellView view;
  std::array<ScreenPoint, 8> screen{};
  view.t_lo = kInf;
  view.t_hi = -kInf;
  for (int c = 0; c < 8; ++c) {
    const Vec3d w = corner(cell, c);
    const ScreenDepth sd = map.project(w);
    screen[c] = sd.p;
    view.t_lo = std::min(view.t_lo, dot(sub(w, map.eye), map.forward));  // <= any distance
    view.t_hi = std::max(view.t_hi, sd.depth);
  }
  for (int f = 0; f < kCellFaces; ++f) view.side[f] = classify_face(camera, cell, f);

  // Vertices closer than kSamePoint of the silhouette's smaller extent merge (a thin cell's
  // slivers are narrow in one direction only).
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const ScreenPoint& p : outline) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double size = std::min(x1 - x0, y1 - y0);
  const double min_area = kMinArea * signed_area(outline);

  auto projected_face = [&](int f) {
    std::vector<ScreenPoint> q;
    for (int c : face_corners(f)) q.push_back(screen[c]);
    if (signed_area(q) < 0) std::reverse(q.begin(), q.end());
    return q;
  };

  std::vector<ProjectedPolygon> out;
  for (int f = 0; f < kCellFaces; ++f) {
    if (view.side[f] != FaceSide::Front) continue;
    const std::vector<ScreenPoint> front = projected_face(f);
    for (int b = 0; b < kCellFaces; ++b) {
      if (view.side[b] != FaceSide::Back) continue;
      std::vector<ScreenPoint> poly = clip_convex(front, projected_face(b));
      merge_close(poly, kSamePoint * size);
      if (poly.size() < 3 || !(signed_area(poly) > min_area)) continue;
      ProjectedPolygon pp;
      pp.front_face = f;
      pp.back_face = b;
      for (const ScreenPoint& p : poly)
        pp.vertices.push_back(vertex_at(camera, cell, view, corner_scalars, p, f, b));
      out.push_back(std::move(pp));
    }
  }
  return out;
}

int parallel_region_count(const Vec3d& d, const Vec3d& e) noexcept {
  std::array<double, 3> m{std::abs(d[0] / e[0]), std::abs(d[1] / e[1]), std::abs(d[2] / e[2])};
  std::sort(m.begin(), m.end());  // ascending
  if (!(m[2] > 0)) return 0;
  int zeros = 0;
  for (double x : m) zeros += x <= kEdgeOn * m[2];
  const bool tie = m[2] - m[1] <= 1e-9 * m[2];
  if (zeros >= 2) return 1;
  if (zeros == 1) return tie ? 2 : 3;
  return tie ? 6 : 7;
}

}  // namespace dvrdiff::footprints
