#include "raycast/empty_space.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

#include "base/error.hpp"

namespace dvrdiff::raycast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The BVH sees every box grown by a further 1/64 cell, far more than float traversal can
// be off by, so Embree never culls a box the exact double test below would accept. It
// only costs a few extra callbacks; the intervals come from the double test alone.
constexpr double kTraversalPad = 1.0 / 64.0;

// ---- box merging (in macrocell units, inclusive) ----------------------------------------

struct CellBox {
  std::array<std::int64_t, 3> lo, hi;
};

std::vector<CellBox> x_runs(const MacrocellGrid& g, std::span<const std::uint8_t> occ) {
  std::vector<CellBox> runs;
  for (std::int64_t k = 0; k < g.count[2]; ++k)
    for (std::int64_t j = 0; j < g.count[1]; ++j)
      for (std::int64_t i = 0; i < g.count[0]; ++i) {
        if (!occ[g.index(i, j, k)]) continue;
        std::int64_t e = i;
        while (e + 1 < g.count[0] && occ[g.index(e + 1, j, k)]) ++e;
        runs.push_back({{i, j, k}, {e, j, k}});
        i = e;
      }
  return runs;
}

// Merges boxes that are equal except on `axis`, where one ends right before the other
// begins: one pass in increasing order along `axis`.
std::vector<CellBox> merge_along(const std::vector<CellBox>& in, int axis) {
  // Key: the extent on the other axes; value: index into `out` of the box still growing.
  std::map<std::array<std::int64_t, 4>, std::size_t> open;
  std::vector<CellBox> out;
  std::vector<CellBox> sorted = in;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [axis](const CellBox& a, const CellBox& b) { return a.lo[axis] < b.lo[axis]; });
  for (const CellBox& b : sorted) {
    std::array<std::int64_t, 4> key{};
    int n = 0;
    for (int a = 0; a < 3; ++a)
      if (a != axis) {
        key[n++] = b.lo[a];
        key[n++] = b.hi[a];
      }
    auto it = open.find(key);
    if (it != open.end() && out[it->second].hi[axis] + 1 == b.lo[axis]) {
      out[it->second].hi[axis] = b.hi[axis];
    } else {
      out.push_back(b);
      open[key] = out.size() - 1;
    }
  }
  return out;
}

std::vector<CellBox> merge_boxes(const MacrocellGrid& g, std::span<const std::uint8_t> occ,
                                 BoxMerge merge) {
  if (merge == BoxMerge::None) {
    std::vector<CellBox> cells;
    for (std::int64_t k = 0; k < g.count[2]; ++k)
      for (std::int64_t j = 0; j < g.count[1]; ++j)
        for (std::int64_t i = 0; i < g.count[0]; ++i)
          if (occ[g.index(i, j, k)]) cells.push_back({{i, j, k}, {i, j, k}});
    return cells;
  }
  std::vector<CellBox> boxes = x_runs(g, occ);
  if (merge == BoxMerge::Greedy) boxes = merge_along(merge_along(boxes, 1), 2);
  return boxes;
}

// ---- Embree ---------------------------------------------------------------------------

// The first error Embree reports (it may report from builder threads).
struct EmbreeErrors {
  std::mutex mutex;
  RTCError code = RTC_ERROR_NONE;
  std::string message;
};

void on_embree_error(void* user, RTCError code, const char* message) {
  auto* e = static_cast<EmbreeErrors*>(user);
  std::lock_guard lock(e->mutex);
  if (e->code != RTC_ERROR_NONE) return;
  e->code = code;
  e->message = message ? message : "";
}

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "error";
}

[[noreturn]] void throw_embree(RTCError code, const std::string& message, const char* what) {
  std::string text = std::string("empty-space bounds: embree: ") + what + ": " + error_name(code);
  if (!message.empty()) text += " (" + message + ")";
  throw Error(ErrorKind::Internal, text);
}

// A float box that contains `b` grown by `pad`, rounded outward.
std::array<float, 6> float_bounds(const Box& b, double pad) {
  std::array<float, 6> f{};
  for (int a = 0; a < 3; ++a) {
    float lo = static_cast<float>(b.lo[a] - pad);
    float hi = static_cast<float>(b.hi[a] + pad);
    if (double(lo) > b.lo[a] - pad)
      lo = std::nextafter(lo, -std::numeric_limits<float>::infinity());
    if (double(hi) < b.hi[a] + pad) hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
    f[a] = lo;
    f[3 + a] = hi;
  }
  return f;
}

// One ray of a query: the exact (double) ray and where its intervals go.
struct Lane {
  Vec3 origin, direction;
  double t_min, t_max;
  std::vector<Interval>* out;
};

// State handed to the callbacks: Embree passes the context pointer through, so the
// callbacks find the lane of each ray (its RTCRay::id) and append to the caller's buffer.
struct QueryContext {
  RTCIntersectContext base;  // first member: Embree's pointer is also a QueryContext*
  const Box* boxes;
  unsigned primitives_per_box;
  const Lane* lanes;
};

inline void record(const QueryContext& c, const Lane& lane, unsigned primitive) {
  double t0, t1;
  if (!slab_interval(c.boxes[primitive / c.primitives_per_box], lane.origin, lane.direction, t0, t1))
    return;
  t0 = std::max(t0, lane.t_min);
  t1 = std::min(t1, lane.t_max);
  if (t0 <= t1) lane.out->push_back({t0, t1});
}

void box_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* boxes = static_cast<const Box*>(args->geometryUserPtr);
  const auto f = float_bounds(boxes[args->primID], kTraversalPad);
  RTCBounds* b = args->bounds_o;
  b->lower_x = f[0];
  b->lower_y = f[1];
  b->lower_z = f[2];
  b->upper_x = f[3];
  b->upper_y = f[4];
  b->upper_z = f[5];
}

// User geometry: record the box's exact interval and report no hit, so that traversal
// goes on to every box along the ray.
void box_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto& c = *reinterpret_cast<const QueryContext*>(args->context);
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i)
    if (args->valid[i]) record(c, c.lanes[RTCRayN_id(rays, args->N, i)], args->primID);
}

// Triangles: every hit names its box (primID / 12); reject it so that traversal goes on.
void triangle_filter(const RTCFilterFunctionNArguments* args) {
  const auto& c = *reinterpret_cast<const QueryContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    record(c, c.lanes[RTCRayN_id(args->ray, args->N, i)], RTCHitN_primID(args->hit, args->N, i));
    args->valid[i] = 0;
  }
}

// The 12 triangles of a box whose vertex v has x = hi when v & 1, y = hi when v & 2 and
// z = hi when v & 4; two per face.
// clang-format off
constexpr std::array<std::array<unsigned, 3>, 12> kBoxTriangles{{
    {0, 2, 1}, {1, 2, 3},  // z = lo
    {4, 5, 6}, {5, 7, 6},  // z = hi
    {0, 1, 4}, {1, 5, 4},  // y = lo
    {2, 6, 3}, {3, 6, 7},  // y = hi
    {0, 4, 2}, {2, 4, 6},  // x = lo
    {1, 3, 5}, {3, 7, 5},  // x = hi
}};
// clang-format on

}  // namespace

// ---- helpers ----------------------------------------------------------------------------

bool slab_interval(const Box& box, const Vec3& o, const Vec3& d, double& t0, double& t1) noexcept {
  double tn = -kInf, tf = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < box.lo[a] || o[a] > box.hi[a]) return false;
    } else {
      double u = (box.lo[a] - o[a]) / d[a];
      double v = (box.hi[a] - o[a]) / d[a];
      if (u > v) std::swap(u, v);
      tn = std::max(tn, u);
      tf = std::min(tf, v);
    }
  }
  t0 = tn;
  t1 = tf;
  return tn <= tf;
}

void merge_intervals(std::vector<Interval>& v) {
  if (v.size() < 2) return;
  std::sort(v.begin(), v.end(), [](const Interval& a, const Interval& b) { return a.t0 < b.t0; });
  std::size_t n = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i].t0 <= v[n].t1)
      v[n].t1 = std::max(v[n].t1, v[i].t1);
    else
      v[++n] = v[i];
  }
  v.resize(n + 1);
}

Box widened(const Box& b, double amount) noexcept {
  Box w = b;
  for (int a = 0; a < 3; ++a) {
    w.lo[a] -= amount;
    w.hi[a] += amount;
  }
  return w;
}

// ---- EmptySpaceBounds ---------------------------------------------------------------------

struct EmptySpaceBounds::Impl {
  EmptySpaceOptions options;
  Box domain;        // not widened
  Box inner_domain;  // widened by epsilon: the none_empty answer
  Box outer_domain;  // widened by epsilon + traversal pad: holds every BVH bound
  std::vector<Box> boxes;
  bool all_empty = false;
  bool none_empty = false;
  EmbreeErrors errors;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void check(const char* what) {
    std::lock_guard lock(errors.mutex);
    if (errors.code != RTC_ERROR_NONE) throw_embree(errors.code, errors.message, what);
  }
  void build_scene();
};

void EmptySpaceBounds::Impl::build_scene() {
  device = rtcNewDevice(options.device_config.empty() ? nullptr : options.device_config.c_str());
  if (!device) throw_embree(rtcGetDeviceError(nullptr), "", "rtcNewDevice");
  // First the error callback, so that every later failure becomes an Error.
  rtcSetDeviceErrorFunction(device, on_embree_error, &errors);
  scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  check("rtcNewScene");

  const auto count = static_cast<unsigned>(boxes.size());
  RTCGeometry geometry = nullptr;
  if (options.method == EmptySpaceMethod::UserBoxes) {
    geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    check("rtcNewGeometry");
    rtcSetGeometryUserPrimitiveCount(geometry, count);
    rtcSetGeometryUserData(geometry, boxes.data());
    rtcSetGeometryBoundsFunction(geometry, box_bounds, boxes.data());
    rtcSetGeometryIntersectFunction(geometry, box_intersect);
  } else {
    geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    check("rtcNewGeometry");
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 8 * count));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), 12 * count));
    check("rtcSetNewGeometryBuffer");
    for (unsigned b = 0; b < count; ++b) {
      const auto f = float_bounds(boxes[b], kTraversalPad);
      for (unsigned v = 0; v < 8; ++v) {
        float* p = vertices + 3 * (8 * b + v);
        p[0] = (v & 1) ? f[3] : f[0];
        p[1] = (v & 2) ? f[4] : f[1];
        p[2] = (v & 4) ? f[5] : f[2];
      }
      for (unsigned t = 0; t < 12; ++t)
        for (unsigned c = 0; c < 3; ++c)
          indices[3 * (12 * b + t) + c] = 8 * b + kBoxTriangles[t][c];
    }
    rtcSetGeometryIntersectFilterFunction(geometry, triangle_filter);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene);
  check("building the scene");
}

EmptySpaceBounds::EmptySpaceBounds(const MacrocellGrid& grid,
                                   std::span<const std::uint8_t> occupied,
                                   const EmptySpaceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  if (occupied.size() != grid.cell_count())
    throw_spec_error("empty-space bounds: " + std::to_string(occupied.size()) +
                     " occupancy entries for " + std::to_string(grid.cell_count()) + " macrocells");
  if (!(std::isfinite(options.epsilon) && options.epsilon > 0.0))
    throw_spec_error("empty-space bounds: epsilon " + std::to_string(options.epsilon) +
                     " (expected a finite value > 0)");
  m.domain = grid.domain();
  m.inner_domain = widened(m.domain, options.epsilon);
  m.outer_domain = widened(m.domain, options.epsilon + kTraversalPad);
  const auto occupied_count = static_cast<std::size_t>(
      std::count_if(occupied.begin(), occupied.end(), [](std::uint8_t o) { return o != 0; }));
  m.all_empty = occupied_count == 0;
  m.none_empty = occupied_count == occupied.size();
  for (const CellBox& c : merge_boxes(grid, occupied, options.merge)) {
    Box b;
    const Box first = grid.box(c.lo[0], c.lo[1], c.lo[2]);
    const Box last = grid.box(c.hi[0], c.hi[1], c.hi[2]);
    b.lo = first.lo;
    b.hi = last.hi;
    m.boxes.push_back(widened(b, options.epsilon));
  }
  if (m.all_empty || (m.none_empty && options.fast_paths)) return;
  m.build_scene();
}

EmptySpaceBounds::~EmptySpaceBounds() = default;
EmptySpaceBounds::EmptySpaceBounds(EmptySpaceBounds&&) noexcept = default;
EmptySpaceBounds& EmptySpaceBounds::operator=(EmptySpaceBounds&&) noexcept = default;

bool EmptySpaceBounds::all_empty() const noexcept { return impl_->all_empty; }
bool EmptySpaceBounds::none_empty() const noexcept { return impl_->none_empty; }
const EmptySpaceOptions& EmptySpaceBounds::options() const noexcept { return impl_->options; }
const Box& EmptySpaceBounds::domain() const noexcept { return impl_->domain; }
std::span<const Box> EmptySpaceBounds::boxes() const noexcept { return impl_->boxes; }

void EmptySpaceBounds::intervals(const Ray& ray, double t_min, double t_max,
                                 std::vector<Interval>& out) const {
  const Query q{ray, t_min, t_max, &out};
  intervals(std::span<const Query>(&q, 1));
}

void EmptySpaceBounds::intervals(std::span<const Query> queries) const {
  const Impl& m = *impl_;
  QueryContext c;
  rtcInitIntersectContext(&c.base);
  // The rays of one call are neighbours (a row of a tile): let Embree trace them together.
  c.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  c.boxes = m.boxes.data();
  c.primitives_per_box = m.options.method == EmptySpaceMethod::UserBoxes ? 1 : 12;
  // Lanes and Embree rays of the queries that need the scene (thread-local, reused).
  thread_local std::vector<Lane> lanes;
  thread_local std::vector<RTCRayHit> rays;
  lanes.clear();
  rays.clear();
  for (const Query& q : queries) {
    std::vector<Interval>& out = *q.out;
    out.clear();
    if (m.all_empty || !(q.t_min <= q.t_max)) continue;
    const Vec3& o = q.ray.origin;
    const Vec3& d = q.ray.direction;
    if (m.none_empty && m.options.fast_paths) {
      double t0, t1;
      if (slab_interval(m.inner_domain, o, d, t0, t1)) {
        t0 = std::max(t0, q.t_min);
        t1 = std::min(t1, q.t_max);
        if (t0 <= t1) out.push_back({t0, t1});
      }
      continue;
    }
    const Lane lane{o, d, q.t_min, q.t_max, &out};
    const double dmax = std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
    if (dmax == 0.0) {  // a point: inside a box for every t, or never
      for (unsigned b = 0; b < m.boxes.size(); ++b) record(c, lane, b * c.primitives_per_box);
      continue;
    }
    // The traversal segment: the chord of the outer domain, whose ends lie outside every
    // BVH bound. User boxes clip it to [t_min, t_max]; triangles keep the whole chord, so
    // that a box holding a clipped end still shows its faces.
    double lo, hi;
    if (!slab_interval(m.outer_domain, o, d, lo, hi) || lo > q.t_max || hi < q.t_min) continue;
    if (m.options.method == EmptySpaceMethod::UserBoxes) {
      lo = std::max(lo, q.t_min);
      hi = std::min(hi, q.t_max);
    }
    // Start half a pad early, so that rounding the origin to float cannot skip a bound.
    // Embree gets the direction scaled to a largest component of 1 (its t is then
    // (t - ts) * dmax), so that tiny or huge directions stay in float range.
    const double back = 0.5 * kTraversalPad / dmax;
    const double ts = lo - back;
    const double length = ((hi - lo) + 2.0 * back) * dmax;
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o[0] + ts * d[0]);
    rh.ray.org_y = static_cast<float>(o[1] + ts * d[1]);
    rh.ray.org_z = static_cast<float>(o[2] + ts * d[2]);
    rh.ray.dir_x = static_cast<float>(d[0] / dmax);
    rh.ray.dir_y = static_cast<float>(d[1] / dmax);
    rh.ray.dir_z = static_cast<float>(d[2] / dmax);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = static_cast<float>(length * (1.0 + 1e-6));
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = static_cast<unsigned>(lanes.size());
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    lanes.push_back(lane);
    rays.push_back(rh);
  }
  c.lanes = lanes.data();
  // One stream query for all of them (rtcIntersect1 for a single ray).
  if (rays.size() == 1)
    rtcIntersect1(m.scene, &c.base, &rays[0]);
  else if (!rays.empty())
    rtcIntersect1M(m.scene, &c.base, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRayHit));
  for (const Query& q : queries) merge_intervals(*q.out);
}

}  // namespace dvrdiff::raycast
