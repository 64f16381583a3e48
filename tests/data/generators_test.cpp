// Generators against their definitions (docs/data.md): Eq. 5-7 of Kim, Wittenbrink & Pang,
// the Fig. 19 varying-frequency checkerboard, and Marschner-Lobb (docs/formulas.md §10).
#include "data/generators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "data/nrrd.hpp"
#include "tests/data/test_util.hpp"

namespace dvrdiff::data {
namespace {

using testing::error_of;

TEST(Checkerboard, BlockParityChecksAreDWideInEachDimension) {
  for (int d : {1, 2, 3}) {
    const Volume v = checkerboard(7, d, 10, 200, CheckerRule::BlockParity);
    ASSERT_EQ(v.dims(), (Dims{7, 7, 7}));
    for (int k = 0; k < 7; ++k)
      for (int j = 0; j < 7; ++j)
        for (int i = 0; i < 7; ++i)
          EXPECT_EQ(v.at(i, j, k), (i / d + j / d + k / d) % 2 ? 10.0f : 200.0f);
  }
  const Volume v = checkerboard(6, 2, 0, 255);  // BlockParity is the default
  EXPECT_EQ(v.at(0, 0, 0), 255.0f);
  EXPECT_EQ(v.at(1, 1, 1), 255.0f);  // one check
  EXPECT_EQ(v.at(2, 0, 0), 0.0f);
  EXPECT_EQ(v.at(2, 3, 0), 255.0f);
  EXPECT_EQ(v.at(5, 3, 0), 0.0f);  // 2 + 1 + 0 checks: odd
  EXPECT_EQ(v.spacing(), (std::array<double, 3>{1, 1, 1}));
  EXPECT_EQ(v.origin(), (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(v.source_type(), ScalarType::F32);
  EXPECT_EQ(v.range().min, 0.0f);
  EXPECT_EQ(v.range().max, 255.0f);
}

TEST(Checkerboard, ParitySumDivIsEq5Literally) {
  for (int d : {2, 3}) {
    const Volume v = checkerboard(7, d, 10, 200, CheckerRule::ParitySumDiv);
    for (int k = 0; k < 7; ++k)
      for (int j = 0; j < 7; ++j)
        for (int i = 0; i < 7; ++i)
          EXPECT_EQ(v.at(i, j, k), ((i + j + k) / d) % 2 ? 10.0f : 200.0f);
  }
  const Volume v = checkerboard(4, 2, 0, 1, CheckerRule::ParitySumDiv);
  EXPECT_EQ(v.at(1, 1, 0), 0.0f);  // (1+1+0)/2 = 1: odd (block parity says even)
  EXPECT_EQ(v.at(1, 0, 0), 1.0f);
  EXPECT_EQ(checkerboard(4, 2, 0, 1).at(1, 1, 0), 1.0f);
}

TEST(Checkerboard, RulesAgreeWhenDIsOne) {
  const Volume a = checkerboard(5, 1, 0, 255, CheckerRule::BlockParity);
  const Volume b = checkerboard(5, 1, 0, 255, CheckerRule::ParitySumDiv);
  EXPECT_EQ(a.float_values(), b.float_values());
}

TEST(Ramp, EveryAxisFollowsEq6And7) {
  const int n = 4;
  const Volume x = ramp(n, RampAxis::X, 0, 255);
  EXPECT_EQ(x.at(0, 2, 3), 0.0f);
  EXPECT_EQ(x.at(1, 0, 0), 85.0f);
  EXPECT_EQ(x.at(2, 3, 1), 170.0f);
  EXPECT_EQ(x.at(3, 1, 2), 255.0f);
  for (RampAxis axis : {RampAxis::X, RampAxis::Y, RampAxis::Z, RampAxis::XYZ}) {
    const double low = -3.5, high = 7.25;
    const Volume v = ramp(5, axis, low, high);
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) {
          const double beta = axis == RampAxis::X   ? i / 4.0
                              : axis == RampAxis::Y ? j / 4.0
                              : axis == RampAxis::Z ? k / 4.0
                                                    : (i + j + k) / 12.0;
          EXPECT_EQ(v.at(i, j, k), static_cast<float>(low * (1 - beta) + high * beta));
        }
    EXPECT_EQ(v.range().min, static_cast<float>(low));
    EXPECT_EQ(v.range().max, static_cast<float>(high));
  }
  const Volume xyz = ramp(4, RampAxis::XYZ, 0, 255);
  EXPECT_EQ(xyz.at(1, 1, 1), 85.0f);
  EXPECT_EQ(xyz.at(3, 3, 3), 255.0f);
  EXPECT_EQ(ramp(4, RampAxis::Z, 0, 255).at(3, 0, 2), 170.0f);
  EXPECT_EQ(ramp(4, RampAxis::Y, 0, 255).at(3, 1, 2), 85.0f);
}

TEST(MarschnerLobb, ReferenceSelfChecks) {
  EXPECT_NEAR(marschner_lobb_value(0, 0, 0), 0.6, 1e-12);
  EXPECT_NEAR(marschner_lobb_value(0, 0, -1), 1.0, 1e-12);
  EXPECT_NEAR(marschner_lobb_value(1, 1, 1), 0.0334922, 5e-8);
  EXPECT_NEAR(marschner_lobb_value(0.5, 0, 0), 0.504622, 5e-7);
  const auto g = marschner_lobb_gradient(0.3, 0.2, 0.1);
  EXPECT_NEAR(g[0], 1.021875, 5e-7);
  EXPECT_NEAR(g[1], 0.681250, 5e-7);
  EXPECT_NEAR(g[2], -0.620583, 5e-7);
}

TEST(MarschnerLobb, GradientMatchesCentralDifferences) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = 1e-6;
  for (int n = 0; n < 2000; ++n) {
    const double x = u(rng), y = u(rng), z = u(rng);
    const auto g = marschner_lobb_gradient(x, y, z);
    const double fd[3] = {
        (marschner_lobb_value(x + h, y, z) - marschner_lobb_value(x - h, y, z)) / (2 * h),
        (marschner_lobb_value(x, y + h, z) - marschner_lobb_value(x, y - h, z)) / (2 * h),
        (marschner_lobb_value(x, y, z + h) - marschner_lobb_value(x, y, z - h)) / (2 * h)};
    for (int a = 0; a < 3; ++a) ASSERT_NEAR(g[a], fd[a], 2e-6) << x << " " << y << " " << z;
  }
  // Other parameters, and the r -> 0 limit (finite, x and y parts vanish on the axis).
  const auto g = marschner_lobb_gradient(0.4, -0.1, 0.7, 3.0, 0.5);
  EXPECT_NEAR(g[0],
              (marschner_lobb_value(0.4 + h, -0.1, 0.7, 3, 0.5) -
               marschner_lobb_value(0.4 - h, -0.1, 0.7, 3, 0.5)) /
                  (2 * h),
              2e-6);
  const auto axis = marschner_lobb_gradient(0, 0, 0.3);
  EXPECT_EQ(axis[0], 0.0);
  EXPECT_EQ(axis[1], 0.0);
  EXPECT_TRUE(std::isfinite(axis[2]));
  const double r = 1e-9;
  const auto near = marschner_lobb_gradient(r, 0, 0);
  const double k = 0.25 * M_PI * M_PI * 6 / (2 * 1.25);
  EXPECT_NEAR(near[0] / r, k * (M_PI / 2) * std::sin(2 * M_PI * 6), 1e-6);
}

TEST(MarschnerLobb, NodeAndCellLattices) {
  const Volume v = marschner_lobb(41, 6, 0.25, Lattice::Node);
  EXPECT_NEAR(v.spacing()[0], 0.05, 1e-15);
  EXPECT_EQ(v.origin()[2], -1.0);
  EXPECT_NEAR(v.at(20, 20, 20), 0.6, 1e-7);
  EXPECT_NEAR(v.at(20, 20, 0), 1.0, 1e-7);
  EXPECT_NEAR(v.at(40, 40, 40), 0.0334922, 1e-7);
  EXPECT_NEAR(v.at(30, 20, 20), 0.504622, 1e-6);
  for (int i : {0, 7, 33})
    EXPECT_FLOAT_EQ(v.at(i, 3, 11),
                    float(marschner_lobb_value(-1 + 2.0 * i / 40, -1 + 6.0 / 40, -1 + 22.0 / 40)));
  const Volume c = marschner_lobb(40, 6, 0.25, Lattice::Cell);
  EXPECT_NEAR(c.spacing()[1], 0.05, 1e-15);
  EXPECT_NEAR(c.coordinate(0, 0), -1 + 1.0 / 40, 1e-15);
  EXPECT_NEAR(c.coordinate(0, 39), 1 - 1.0 / 40, 1e-14);
  EXPECT_FLOAT_EQ(c.at(5, 17, 39),
                  float(marschner_lobb_value(-1 + 11.0 / 40, -1 + 35.0 / 40, -1 + 79.0 / 40)));
}

// --- varying-frequency checkerboard ---

TEST(VfTriangleWave, IsAQuantizedTriangleOfPeriod2d) {
  for (int d = 1; d <= 6; ++d)
    for (int s = 1; s <= d; ++s) {
      const double r = d - ((d - 1) / s) * s;  // the step into the turn (s when s divides d)
      std::set<double> diffs;
      double lo = 1, hi = 0;
      for (int i = 0; i < 4 * d; ++i) {
        const double u = vf_triangle_wave(i, d, s);
        EXPECT_EQ(u, vf_triangle_wave(i + 2 * d, d, s));
        lo = std::min(lo, u);
        hi = std::max(hi, u);
        const double du = std::fabs(vf_triangle_wave(i + 1, d, s) - u);
        const bool ok =
            du < 1e-12 || std::fabs(du - double(s) / d) < 1e-12 || std::fabs(du - r / d) < 1e-12;
        EXPECT_TRUE(ok) << "d " << d << " step " << s << " i " << i << " diff " << du;
      }
      EXPECT_EQ(lo, 0.0);
      EXPECT_EQ(hi, 1.0);
    }
  // step == d: the square wave 0 (d samples), 1 (d samples).
  for (int i = 0; i < 12; ++i) EXPECT_EQ(vf_triangle_wave(i, 3, 3), (i / 3) % 2 ? 1.0 : 0.0);
  // Fig. 16's example, d = 6: step 1 rises by 1/6, step 3 by 1/2.
  EXPECT_DOUBLE_EQ(vf_triangle_wave(1, 6, 1), 1.0 / 6);
  EXPECT_DOUBLE_EQ(vf_triangle_wave(3, 6, 3), 0.5);
  EXPECT_DOUBLE_EQ(vf_triangle_wave(9, 6, 3), 0.5);
}

TEST(VfCheckerboard, Fig19ShapeAndRange) {
  const Volume v = vf_checkerboard(0, 255);
  EXPECT_EQ(v.dims(), (Dims{27, 27, 9}));
  EXPECT_EQ(v.range().min, 0.0f);
  EXPECT_EQ(v.range().max, 255.0f);
  // Block 0 is d = step = 1 everywhere: the d = 1 checkerboard.
  const Volume c1 = checkerboard(9, 1, 0, 255);
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) EXPECT_EQ(v.at(i, j, k), c1.at(i, j, k));
}

TEST(VfCheckerboard, StepEqualToDIsTheBlockParityCheckerboard) {
  std::array<VfBlock, 9> blocks{};
  for (int b = 0; b < 9; ++b) {
    const int d = 1 + b % 4;
    blocks[b] = {{d, d, d}, {d, d, d}};
  }
  const Volume v = vf_checkerboard(20, 100, blocks, 9);
  for (int b = 0; b < 9; ++b) {
    const Volume c = checkerboard(9, blocks[b].d[0], 20, 100, CheckerRule::BlockParity);
    const int i0 = 9 * (b % 3), j0 = 9 * (b / 3);
    for (int k = 0; k < 9; ++k)
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i)
          ASSERT_EQ(v.at(i0 + i, j0 + j, k), c.at(i, j, k)) << "block " << b;
  }
}

// Along axis a, inside a block, no neighbouring difference exceeds step_a/d_a of H-L.
TEST(VfCheckerboard, NeighbouringDifferencesAreBoundedByStepOverD) {
  const double low = 0, high = 255;
  const Volume v = vf_checkerboard(low, high);
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 27; ++j)
      for (int i = 0; i < 27; ++i) {
        const VfBlock& b = kFig19Blocks[3 * (j / 9) + i / 9];
        const int idx[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          if ((idx[a] + 1) % 9 == 0) continue;  // the next sample is in another block
          const int n[3] = {i + (a == 0), j + (a == 1), k + (a == 2)};
          const double diff = std::fabs(double(v.at(n[0], n[1], n[2])) - v.at(i, j, k));
          EXPECT_LE(diff, (high - low) * b.step[a] / b.d[a] + 1e-4);
        }
      }
}

// With step dividing d on one axis and step == d on the others, neighbouring differences
// along that axis are exactly 0 or step/d of H-L.
TEST(VfCheckerboard, NeighbouringDifferencesAreMultiplesOfStepOverD) {
  const std::array<std::array<int, 2>, 9> axis_cases = {
      {{1, 1}, {2, 1}, {3, 1}, {4, 2}, {6, 2}, {6, 3}, {4, 1}, {8, 4}, {6, 1}}};
  std::array<VfBlock, 9> blocks{};
  for (int b = 0; b < 9; ++b) {
    const int a = b % 3, d = axis_cases[b][0], s = axis_cases[b][1];
    blocks[b] = {{2, 3, 1}, {2, 3, 1}};
    blocks[b].d[a] = d;
    blocks[b].step[a] = s;
  }
  const double low = 10, high = 250;
  const Volume v = vf_checkerboard(low, high, blocks, 12);
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 36; ++j)
      for (int i = 0; i < 36; ++i) {
        const int b = 3 * (j / 12) + i / 12, a = b % 3;
        const int idx[3] = {i % 12, j % 12, k % 12};
        if (idx[a] == 11) continue;
        const int n[3] = {i + (a == 0), j + (a == 1), k + (a == 2)};
        const double unit = (high - low) * blocks[b].step[a] / blocks[b].d[a];
        const double q = std::fabs(double(v.at(n[0], n[1], n[2])) - v.at(i, j, k)) / unit;
        EXPECT_NEAR(q, std::round(q), 1e-5) << "block " << b;
        EXPECT_LE(std::round(q), 1.0);
      }
}

// --- validation ---

TEST(Generators, DirectCallsValidateTheirArguments) {
  EXPECT_EQ(error_of([] { checkerboard(0, 1, 0, 1); }, ErrorKind::Spec),
            "checkerboard: n: 0 (expected an integer >= 1)");
  EXPECT_EQ(error_of([] { checkerboard(3, 0, 0, 1); }, ErrorKind::Spec),
            "checkerboard: d: 0 (expected an integer >= 1)");
  EXPECT_EQ(error_of([] { ramp(1, RampAxis::X, 0, 1); }, ErrorKind::Spec),
            "ramp: n: 1 (expected an integer >= 2)");
  EXPECT_EQ(error_of([] { ramp(3, RampAxis::X, NAN, 1); }, ErrorKind::Spec),
            "ramp: low: nan (expected a finite number)");
  EXPECT_EQ(error_of([] { marschner_lobb(1); }, ErrorKind::Spec),
            "marschner_lobb: n: 1 (expected an integer >= 2)");
  EXPECT_NE(error_of([] { checkerboard(2000, 1, 0, 1); }, ErrorKind::Spec)
                .find("checkerboard: n: 2000 makes 2000x2000x2000 samples"),
            std::string::npos);
  checkerboard(1, 1, 0, 1);  // a single sample is a valid checkerboard
}

TEST(Generators, VfCheckerboardNamesTheBlockAndAxis) {
  std::array<VfBlock, 9> blocks = kFig19Blocks;
  blocks[5].step[1] = 3;  // d = 2
  EXPECT_EQ(error_of([&] { vf_checkerboard(0, 1, blocks); }, ErrorKind::Spec),
            "vf_checkerboard: blocks[5]: axis y: step 3 (expected an integer with 1 <= step "
            "<= d = 2)");
  blocks = kFig19Blocks;
  blocks[7].step[2] = 0;
  EXPECT_EQ(error_of([&] { vf_checkerboard(0, 1, blocks); }, ErrorKind::Spec),
            "vf_checkerboard: blocks[7]: axis z: step 0 (expected an integer with 1 <= step "
            "<= d = 3)");
  blocks = kFig19Blocks;
  blocks[0].d[0] = 0;
  EXPECT_EQ(error_of([&] { vf_checkerboard(0, 1, blocks); }, ErrorKind::Spec),
            "vf_checkerboard: blocks[0]: axis x: d 0 (expected an integer >= 1)");
  EXPECT_EQ(error_of([] { vf_checkerboard(0, 1, kFig19Blocks, 0); }, ErrorKind::Spec),
            "vf_checkerboard: block_size: 0 (expected an integer >= 1)");
}

TEST(MakeVolume, DispatchesAndNamesKeyPaths) {
  VolumeSpec spec;
  spec.generator.generator = Generator::Ramp;
  spec.generator.n = 0;
  EXPECT_EQ(error_of([&] { make_volume(spec); }, ErrorKind::Spec),
            "scene.volume.n: 0 (expected an integer >= 2)");
  spec.generator.generator = Generator::Checkerboard;
  EXPECT_EQ(error_of([&] { make_volume(spec); }, ErrorKind::Spec),
            "scene.volume.n: 0 (expected an integer >= 1)");
  spec.generator.n = 4;
  spec.generator.d = -1;
  EXPECT_EQ(error_of([&] { make_volume(spec); }, ErrorKind::Spec),
            "scene.volume.d: -1 (expected an integer >= 1)");
  spec.generator.d = 2;
  spec.generator.high = INFINITY;
  EXPECT_EQ(error_of([&] { make_volume(spec); }, ErrorKind::Spec),
            "scene.volume.high: inf (expected a finite number)");
  spec.generator.high = 255;
  spec.generator.rule = CheckerRule::ParitySumDiv;
  const Volume c = make_volume(spec);
  const Volume direct = checkerboard(4, 2, 0, 255, CheckerRule::ParitySumDiv);
  EXPECT_EQ(c.float_values(), direct.float_values());

  spec.generator.generator = Generator::MarschnerLobb;
  spec.generator.n = 1;
  EXPECT_EQ(error_of([&] { make_volume(spec); }, ErrorKind::Spec),
            "scene.volume.n: 1 (expected an integer >= 2)");
  spec.generator.n = 9;
  spec.generator.lattice = Lattice::Cell;
  EXPECT_EQ(make_volume(spec).at(4, 4, 4), marschner_lobb(9, 6, 0.25, Lattice::Cell).at(4, 4, 4));

  spec.generator.generator = Generator::VfCheckerboard;
  spec.generator.blocks[2].step[0] = 4;
  EXPECT_EQ(error_of([&] { make_volume(spec); }, ErrorKind::Spec),
            "scene.volume.blocks[2]: axis x: step 4 (expected an integer with 1 <= step <= d "
            "= 3)");
  spec.generator.blocks = kFig19Blocks;
  spec.generator.block_size = 3;
  EXPECT_EQ(make_volume(spec).dims(), (Dims{9, 9, 3}));
}

TEST(MakeVolume, ReadsFiles) {
  testing::TempDir dir;
  const Volume v = ramp(3, RampAxis::XYZ, 0, 1);
  write_nrrd(v, dir / "ramp.nrrd");
  VolumeSpec spec;
  spec.source = VolumeSource::File;
  spec.file.path = (dir / "ramp.nrrd").string();
  const Volume r = make_volume(spec);
  EXPECT_EQ(r.float_values(), v.float_values());
  spec.file.path = (dir / "absent.nrrd").string();
  EXPECT_EQ(error_of([&] { make_volume(spec); }), spec.file.path + ": cannot open: no such file");
}

}  // namespace
}  // namespace dvrdiff::data

namespace dvrdiff::data {
namespace {

// A brick of a generated volume (make_volume with a ReadBox) is crop() of the whole one,
// bit for bit and in the same place, and volume_grid() is the whole one's grid, for every
// generator; a box outside the grid is an Input error naming the key.
TEST(Generators, ABoxIsTheCropOfTheWholeVolume) {
  std::vector<VolumeSpec> specs(4);
  specs[0].generator.generator = Generator::Checkerboard;
  specs[0].generator.n = 20;
  specs[0].generator.d = 3;
  specs[1].generator.generator = Generator::Ramp;
  specs[1].generator.n = 17;
  specs[1].generator.axis = RampAxis::XYZ;
  specs[2].generator.generator = Generator::MarschnerLobb;
  specs[2].generator.n = 21;
  specs[2].generator.lattice = Lattice::Cell;
  specs[3].generator.generator = Generator::VfCheckerboard;
  specs[3].generator.block_size = 7;
  for (const VolumeSpec& spec : specs) {
    const Volume whole = make_volume(spec);
    const GridGeometry grid = volume_grid(spec);
    EXPECT_EQ(grid.dims, whole.dims());
    EXPECT_EQ(grid.spacing, whole.spacing());
    EXPECT_EQ(grid.origin, whole.origin());
    const Dims lo{2, 1, 3}, hi{whole.dims()[0] - 1, whole.dims()[1], 6};
    ReadBox box{lo, hi};
    const Volume part = make_volume(spec, box);
    const Volume expected = crop(whole, lo, hi);
    ASSERT_EQ(part.dims(), expected.dims());
    EXPECT_EQ(part.origin(), expected.origin());
    EXPECT_EQ(part.spacing(), expected.spacing());
    EXPECT_EQ(part.float_values(), expected.float_values());
    EXPECT_EQ(box.bytes_read, 0u);
  }
  ReadBox outside{{0, 0, 0}, {21, 1, 1}};
  EXPECT_EQ(error_of([&] { make_volume(specs[0], outside); }),
            "scene.volume.n: grid points 0 to 21 on axis 0 asked for (expected a range inside its 20)");
}

}  // namespace
}  // namespace dvrdiff::data
