// Embree empty-space intervals against a brute-force slab test over every non-empty
// macrocell (the oracle), for random grids, occupancies and hard rays.
#include "raycast/empty_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "base/error.hpp"
#include "tests/support/enum_table_check.hpp"

namespace dvrdiff::raycast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Case {
  MacrocellGrid grid;
  std::vector<std::uint8_t> occupied;
};

Case random_case(std::mt19937_64& rng, double fill) {
  std::uniform_int_distribution<std::int64_t> n(1, 40);
  std::uniform_int_distribution<int> size(1, 8);
  std::bernoulli_distribution bit(fill);
  const Dims dims{n(rng), n(rng), n(rng)};
  Case c;
  c.grid.volume_dims = dims;
  c.grid.options.size = size(rng);
  c.grid.options.data_location = bit(rng) ? DataLocation::Voxel : DataLocation::Cell;
  for (int a = 0; a < 3; ++a)
    c.grid.count[a] =
        std::max<std::int64_t>(1, (dims[a] - 1 + c.grid.options.size - 1) / c.grid.options.size);
  c.occupied.resize(static_cast<std::size_t>(c.grid.count[0] * c.grid.count[1] * c.grid.count[2]));
  for (auto& o : c.occupied) o = bit(rng) ? 1 : 0;
  c.grid.lo.assign(c.occupied.size(), 0.0f);
  c.grid.hi.assign(c.occupied.size(), 0.0f);
  return c;
}

// The oracle's own slab test (independent of the library's slab_interval): clip [t0, t1]
// against each axis' slab in turn; a zero direction component (+0 or -0) keeps the
// interval when the origin lies in the closed slab.
bool chord(const Box& b, const Ray& r, double& t0, double& t1) {
  t0 = -kInf;
  t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    const double o = r.origin[a], d = r.direction[a];
    if (d == 0.0) {
      if (!(b.lo[a] <= o && o <= b.hi[a])) return false;
      continue;
    }
    const double near = (d > 0 ? b.lo[a] : b.hi[a]) - o;
    const double far = (d > 0 ? b.hi[a] : b.lo[a]) - o;
    t0 = std::max(t0, near / d);
    t1 = std::min(t1, far / d);
  }
  return t0 <= t1;
}

// The oracle: chords of every non-empty macrocell's box grown by `eps`, clipped.
std::vector<Interval> brute_force(const Case& c, const Ray& r, double t_min, double t_max,
                                  double eps, bool merge) {
  std::vector<Interval> out;
  for (std::int64_t k = 0; k < c.grid.count[2]; ++k)
    for (std::int64_t j = 0; j < c.grid.count[1]; ++j)
      for (std::int64_t i = 0; i < c.grid.count[0]; ++i) {
        if (!c.occupied[c.grid.index(i, j, k)]) continue;
        double t0, t1;
        if (!chord(widened(c.grid.box(i, j, k), eps), r, t0, t1)) continue;
        t0 = std::max(t0, t_min);
        t1 = std::min(t1, t_max);
        if (t0 <= t1) out.push_back({t0, t1});
      }
  if (merge) merge_intervals(out);
  return out;
}

double tol(double t) { return 1e-9 * (1.0 + std::abs(t)); }

// Whether [a, b] lies inside one of the (disjoint) intervals of `v`.
bool covered(const std::vector<Interval>& v, double a, double b) {
  for (const Interval& e : v)
    if (e.t0 <= a + tol(a) && b <= e.t1 + tol(b)) return true;
  return false;
}

void expect_sorted_disjoint(const std::vector<Interval>& v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    ASSERT_LE(v[i].t0, v[i].t1);
    if (i > 0) {
      ASSERT_LT(v[i - 1].t1, v[i].t0);
    }
  }
}

// Conservative (covers every unwidened chord) and tight (inside the widened ones).
void check_against_oracle(const Case& c, const EmptySpaceBounds& esb, const Ray& r, double t_min,
                          double t_max, std::vector<Interval>& got, const std::string& what) {
  esb.intervals(r, t_min, t_max, got);
  SCOPED_TRACE(what);
  ASSERT_NO_FATAL_FAILURE(expect_sorted_disjoint(got));
  for (const Interval& b : brute_force(c, r, t_min, t_max, 0.0, false))
    ASSERT_TRUE(covered(got, b.t0, b.t1)) << "missed [" << b.t0 << ", " << b.t1 << "]";
  const auto wide = brute_force(c, r, t_min, t_max, esb.options().epsilon, true);
  for (const Interval& e : got)
    ASSERT_TRUE(covered(wide, e.t0, e.t1)) << "extra [" << e.t0 << ", " << e.t1 << "]";
  for (const Interval& w : wide) ASSERT_TRUE(covered(got, w.t0, w.t1));
}

// Rays of every hard kind: random through the volume, starting inside, axis-aligned on
// macrocell faces, edges and corners (with +0 and -0 components), in face planes, along
// diagonals through lattice corners, missing, with non-unit directions.
struct RayCase {
  Ray ray;
  double t_min, t_max;
};

std::vector<RayCase> hard_rays(std::mt19937_64& rng, const MacrocellGrid& g, int count) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 7);
  const Box dom = g.domain();
  const auto inside = [&] {
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = dom.lo[a] + u(rng) * (dom.hi[a] - dom.lo[a]);
    return p;
  };
  // A plane coordinate of the macrocell lattice on axis a (a macrocell face or the domain).
  const auto lattice = [&](int a) {
    std::uniform_int_distribution<std::int64_t> pick(0, g.count[a]);
    const std::int64_t m = pick(rng);
    std::array<std::int64_t, 3> idx{0, 0, 0};
    idx[a] = std::min(m, g.count[a] - 1);
    const Box b = g.box(idx[0], idx[1], idx[2]);
    return m == g.count[a] ? b.hi[a] : b.lo[a];
  };
  const double span = 2.0 + std::max({dom.hi[0], dom.hi[1], dom.hi[2]});
  std::vector<RayCase> rays;
  for (int n = 0; n < count; ++n) {
    RayCase rc{{}, -kInf, kInf};
    Vec3& o = rc.ray.origin;
    Vec3& d = rc.ray.direction;
    switch (kind(rng)) {
      case 0: {  // from outside through a random inside point
        const Vec3 p = inside();
        for (int a = 0; a < 3; ++a) d[a] = u(rng) - 0.5;
        for (int a = 0; a < 3; ++a) o[a] = p[a] - 3.0 * span * d[a];
        rc.t_min = 0.0;
        break;
      }
      case 1:  // from inside, forward only
        o = inside();
        for (int a = 0; a < 3; ++a) d[a] = u(rng) - 0.5;
        rc.t_min = 0.0;
        break;
      case 2: {  // axis-aligned on lattice planes (faces, edges, corners), signed zeros
        const int axis = static_cast<int>(u(rng) * 3) % 3;
        for (int a = 0; a < 3; ++a) {
          if (a == axis) {
            o[a] = dom.lo[a] - 1.0;
            d[a] = 1.0;
          } else {
            o[a] = u(rng) < 0.8 ? lattice(a) : dom.lo[a] + u(rng) * (dom.hi[a] - dom.lo[a]);
            d[a] = u(rng) < 0.5 ? 0.0 : -0.0;
          }
        }
        if (u(rng) < 0.5) {
          o[axis] = dom.hi[axis] + 1.0;
          d[axis] = -1.0;
        }
        break;
      }
      case 3: {  // in a lattice plane, oblique within it
        const int axis = static_cast<int>(u(rng) * 3) % 3;
        const Vec3 p = inside();
        for (int a = 0; a < 3; ++a) d[a] = a == axis ? (u(rng) < 0.5 ? 0.0 : -0.0) : u(rng) - 0.5;
        for (int a = 0; a < 3; ++a) o[a] = p[a] - 2.0 * span * d[a];
        o[axis] = lattice(axis);
        break;
      }
      case 4: {  // diagonal through a lattice corner
        Vec3 corner{lattice(0), lattice(1), lattice(2)};
        for (int a = 0; a < 3; ++a) d[a] = u(rng) < 0.5 ? 1.0 : -1.0;
        for (int a = 0; a < 3; ++a) o[a] = corner[a] - span * d[a];
        break;
      }
      case 5:  // pointing away: misses
        for (int a = 0; a < 3; ++a) {
          o[a] = dom.hi[a] + 1.0 + u(rng);
          d[a] = u(rng) + 0.01;
        }
        rc.t_min = 0.0;
        break;
      case 6: {  // random sub-range of a through ray
        const Vec3 p = inside();
        for (int a = 0; a < 3; ++a) d[a] = u(rng) - 0.5;
        o = p;
        rc.t_min = -span * u(rng);
        rc.t_max = rc.t_min + span * u(rng);
        break;
      }
      default: {  // non-unit directions
        const Vec3 p = inside();
        const double scale = std::pow(10.0, -3.0 + 6.0 * u(rng));
        for (int a = 0; a < 3; ++a) d[a] = (u(rng) - 0.5) * scale;
        for (int a = 0; a < 3; ++a) o[a] = p[a] - 3.0 * span * d[a] / scale;
        rc.t_min = 0.0;
        break;
      }
    }
    rays.push_back(rc);
  }
  return rays;
}

constexpr EmptySpaceMethod kMethods[] = {EmptySpaceMethod::UserBoxes, EmptySpaceMethod::Triangles};
constexpr BoxMerge kMerges[] = {BoxMerge::None, BoxMerge::XRuns, BoxMerge::Greedy};

TEST(EmptySpace, MatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::vector<Interval> got, other;
  for (int trial = 0; trial < 24; ++trial) {
    const double fill = trial % 3 == 0 ? 0.1 : trial % 3 == 1 ? 0.5 : 0.95;
    const Case c = random_case(rng, fill);
    const auto rays = hard_rays(rng, c.grid, 400);
    std::vector<EmptySpaceBounds> all;
    for (const auto method : kMethods)
      for (const auto merge : kMerges)
        all.emplace_back(c.grid, c.occupied,
                         EmptySpaceOptions{.method = method, .merge = merge, .fast_paths = false});
    for (std::size_t r = 0; r < rays.size(); ++r) {
      const RayCase& rc = rays[r];
      for (std::size_t b = 0; b < all.size(); ++b) {
        check_against_oracle(c, all[b], rc.ray, rc.t_min, rc.t_max, got,
                             "trial " + std::to_string(trial) + " ray " + std::to_string(r) +
                                 " variant " + std::to_string(b));
        if (::testing::Test::HasFatalFailure()) return;
        if (b == 0) {
          other = got;
        } else {  // every variant gives the same intervals
          ASSERT_EQ(got.size(), other.size());
          for (std::size_t i = 0; i < got.size(); ++i) {
            ASSERT_NEAR(got[i].t0, other[i].t0, tol(got[i].t0));
            ASSERT_NEAR(got[i].t1, other[i].t1, tol(got[i].t1));
          }
        }
      }
    }
  }
}

TEST(EmptySpace, MergeIntervals) {
  std::vector<Interval> v{{5, 6}, {1, 2}, {2, 3}, {7, 7}, {5.5, 5.75}, {0, 0.5}, {7, 8}};
  merge_intervals(v);
  EXPECT_EQ(v, (std::vector<Interval>{{0, 0.5}, {1, 3}, {5, 6}, {7, 8}}));
  std::vector<Interval> one{{1, 1}};
  merge_intervals(one);
  EXPECT_EQ(one, (std::vector<Interval>{{1, 1}}));
}

TEST(EmptySpace, SlabParallelAxes) {
  const Box b{{0, 0, 0}, {2, 2, 2}};
  double t0 = 0, t1 = 0;
  // In the face plane x = 2, moving along z with -0.0 components: inside (closed box).
  ASSERT_TRUE(slab_interval(b, {2, 0, -1}, {-0.0, -0.0, 1}, t0, t1));
  EXPECT_EQ(t0, 1.0);
  EXPECT_EQ(t1, 3.0);
  EXPECT_FALSE(slab_interval(b, {2.0000001, 0, -1}, {0.0, 0.0, 1}, t0, t1));
  // Through an edge diagonally: a tangent hit of zero length.
  ASSERT_TRUE(slab_interval(b, {1, -1, 1}, {1, 1, 0}, t0, t1));
  EXPECT_EQ(t0, 1.0);
  EXPECT_EQ(t1, 1.0);
}

TEST(EmptySpace, MergedBoxCounts) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    const Case c = random_case(rng, 0.6);
    const EmptySpaceBounds none(c.grid, c.occupied, {.merge = BoxMerge::None});
    const EmptySpaceBounds runs(c.grid, c.occupied, {.merge = BoxMerge::XRuns});
    const EmptySpaceBounds greedy(c.grid, c.occupied, {.merge = BoxMerge::Greedy});
    const auto occupied =
        static_cast<std::size_t>(std::count(c.occupied.begin(), c.occupied.end(), 1));
    EXPECT_EQ(none.boxes().size(), occupied);
    EXPECT_LE(runs.boxes().size(), none.boxes().size());
    EXPECT_LE(greedy.boxes().size(), runs.boxes().size());
  }
  Case full = random_case(rng, 1.0);
  std::fill(full.occupied.begin(), full.occupied.end(), 1);
  const EmptySpaceBounds greedy(full.grid, full.occupied, {.merge = BoxMerge::Greedy});
  ASSERT_EQ(greedy.boxes().size(), 1u);
  EXPECT_EQ(greedy.boxes()[0], widened(full.grid.domain(), kEmptySpaceEpsilon));
}

TEST(EmptySpace, EmptyAndFullScenes) {
  std::mt19937_64 rng(13);
  Case c = random_case(rng, 0.5);
  std::vector<Interval> got;
  std::fill(c.occupied.begin(), c.occupied.end(), 0);
  for (const auto method : kMethods) {
    const EmptySpaceBounds empty(c.grid, c.occupied, {.method = method});
    EXPECT_TRUE(empty.all_empty());
    EXPECT_FALSE(empty.none_empty());
    for (const RayCase& rc : hard_rays(rng, c.grid, 200)) {
      empty.intervals(rc.ray, rc.t_min, rc.t_max, got);
      ASSERT_TRUE(got.empty());
    }
  }
  std::fill(c.occupied.begin(), c.occupied.end(), 1);
  const Box chord_box = widened(c.grid.domain(), kEmptySpaceEpsilon);
  for (const auto method : kMethods)
    for (const bool fast : {true, false}) {
      const EmptySpaceBounds full(c.grid, c.occupied, {.method = method, .fast_paths = fast});
      EXPECT_TRUE(full.none_empty());
      for (const RayCase& rc : hard_rays(rng, c.grid, 300)) {
        full.intervals(rc.ray, rc.t_min, rc.t_max, got);
        double t0, t1;
        const bool hit =
            chord(chord_box, rc.ray, t0, t1) && std::max(t0, rc.t_min) <= std::min(t1, rc.t_max);
        ASSERT_EQ(got.size(), hit ? 1u : 0u);
        if (!hit) continue;
        ASSERT_NEAR(got[0].t0, std::max(t0, rc.t_min), tol(t0));
        ASSERT_NEAR(got[0].t1, std::min(t1, rc.t_max), tol(t1));
      }
    }
}

TEST(EmptySpace, DegenerateRays) {
  Case c;
  c.grid.volume_dims = {9, 9, 9};
  c.grid.options.size = 4;
  c.grid.count = {2, 2, 2};
  c.occupied = {1, 0, 0, 0, 0, 0, 0, 0};
  c.grid.lo.assign(8, 0.0f);
  c.grid.hi.assign(8, 0.0f);
  std::vector<Interval> got;
  for (const auto method : kMethods) {
    const EmptySpaceBounds esb(c.grid, c.occupied, {.method = method});
    // A point (zero direction) inside the box is inside for every t.
    esb.intervals({{1, 1, 1}, {0, 0, 0}}, -2.0, 5.0, got);
    ASSERT_EQ(got, (std::vector<Interval>{{-2.0, 5.0}}));
    esb.intervals({{6, 1, 1}, {0, -0.0, 0}}, 0.0, kInf, got);
    EXPECT_TRUE(got.empty());
    // Along the box's far face (x = 4) and its far edge (x = 4, y = 4): still inside.
    esb.intervals({{4, 1, -10}, {0, 0, 1}}, 0.0, kInf, got);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_NEAR(got[0].t0, 10.0 - kEmptySpaceEpsilon, 1e-12);
    EXPECT_NEAR(got[0].t1, 14.0 + kEmptySpaceEpsilon, 1e-12);
    esb.intervals({{4, 4, 20}, {-0.0, -0.0, -2}}, 0.0, kInf, got);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_NEAR(got[0].t0, (16.0 - kEmptySpaceEpsilon) / 2, 1e-12);
    // A zero-length range inside the box is one zero-length interval.
    esb.intervals({{1, 1, -10}, {0, 0, 1}}, 12.0, 12.0, got);
    ASSERT_EQ(got, (std::vector<Interval>{{12.0, 12.0}}));
    // Empty or NaN range.
    esb.intervals({{1, 1, -10}, {0, 0, 1}}, 5.0, 4.0, got);
    EXPECT_TRUE(got.empty());
    esb.intervals({{1, 1, -10}, {0, 0, 1}}, std::nan(""), 4.0, got);
    EXPECT_TRUE(got.empty());
  }
}

TEST(EmptySpace, ConcurrentQueriesMatchSerial) {
  std::mt19937_64 rng(14);
  const Case c = random_case(rng, 0.4);
  const auto rays = hard_rays(rng, c.grid, 2000);
  for (const auto method : kMethods) {
    const EmptySpaceBounds esb(c.grid, c.occupied, {.method = method});
    std::vector<std::vector<Interval>> serial(rays.size());
    for (std::size_t r = 0; r < rays.size(); ++r)
      esb.intervals(rays[r].ray, rays[r].t_min, rays[r].t_max, serial[r]);
    constexpr int kThreads = 4;
    std::vector<int> mismatches(kThreads, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        std::vector<Interval> buffer;
        for (int pass = 0; pass < 3; ++pass)
          for (std::size_t r = static_cast<std::size_t>(t); r < rays.size(); r += kThreads / 2) {
            esb.intervals(rays[r].ray, rays[r].t_min, rays[r].t_max, buffer);
            if (buffer != serial[r]) ++mismatches[static_cast<std::size_t>(t)];
          }
      });
    for (auto& th : threads) th.join();
    for (int m : mismatches) EXPECT_EQ(m, 0);
  }
}

// The stream query (one rtcIntersect1M for a batch, as the ray caster asks for a tile's
// row) gives every ray exactly the intervals of its own single query: random scenes, the
// hard rays (grazing, corner, degenerate, unbounded), batches of several sizes, and rows of
// parallel neighbouring rays as a tile makes them.
TEST(EmptySpace, StreamQueriesMatchSingleQueries) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 6; ++trial) {
    const Case c = random_case(rng, trial % 2 ? 0.3 : 0.8);
    auto rays = hard_rays(rng, c.grid, 300);
    // A row of 16 parallel rays, a quarter cell apart, through the middle of the grid.
    const Box d = c.grid.domain();
    for (int i = 0; i < 16; ++i) {
      RayCase rc;
      rc.ray = {{d.lo[0] + 0.25 * i, 0.5 * (d.lo[1] + d.hi[1]), d.lo[2] - 5.0}, {0.1, 0.05, 1.0}};
      rc.t_min = 0.0;
      rc.t_max = kInf;
      rays.push_back(rc);
    }
    for (const auto method : kMethods)
      for (const bool fast : {false, true}) {
        const EmptySpaceBounds esb(c.grid, c.occupied, {.method = method, .fast_paths = fast});
        std::vector<std::vector<Interval>> single(rays.size());
        for (std::size_t r = 0; r < rays.size(); ++r)
          esb.intervals(rays[r].ray, rays[r].t_min, rays[r].t_max, single[r]);
        for (const std::size_t batch : {std::size_t(1), std::size_t(7), std::size_t(16), std::size_t(64)}) {
          std::vector<std::vector<Interval>> streamed(rays.size(), std::vector<Interval>{{-1, -1}});
          for (std::size_t first = 0; first < rays.size(); first += batch) {
            std::vector<EmptySpaceBounds::Query> queries;
            for (std::size_t r = first; r < std::min(rays.size(), first + batch); ++r)
              queries.push_back({rays[r].ray, rays[r].t_min, rays[r].t_max, &streamed[r]});
            esb.intervals(queries);
          }
          for (std::size_t r = 0; r < rays.size(); ++r)
            ASSERT_EQ(streamed[r], single[r]) << "trial " << trial << " ray " << r << " batch " << batch;
        }
      }
  }
}

TEST(EmptySpace, Errors) {
  std::mt19937_64 rng(15);
  const Case c = random_case(rng, 0.5);
  EXPECT_THROW(EmptySpaceBounds(c.grid, std::vector<std::uint8_t>(c.occupied.size() + 1, 1)),
               Error);
  EXPECT_THROW(EmptySpaceBounds(c.grid, c.occupied, {.epsilon = 0.0}), Error);
  // An Embree failure becomes an Internal dvrdiff::Error.
  std::vector<std::uint8_t> some(c.occupied.size(), 0);
  some[0] = 1;
  try {
    EmptySpaceBounds esb(c.grid, some, {.device_config = "threads=not_a_number"});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Internal);
    EXPECT_NE(std::string(e.what()).find("embree"), std::string::npos) << e.what();
  }
}

TEST(EmptySpace, EnumTablesRoundTrip) {
  dvrdiff::test::check_table<EmptySpaceMethod>(kEmptySpaceMethods);
  dvrdiff::test::check_table<BoxMerge>(kBoxMerges);
}

}  // namespace
}  // namespace dvrdiff::raycast
