// 3-D reconstruction: fast paths against the generic path and brute force, polynomial
// reproduction, CENTDIFF + trilinear == tmf:1,0,2 with tent cross filters, InterDiff == the
// D_ID kernel, the checkerboard behaviour of [KWP] Fig. 12A/B, and cross-checks against Teem
// (teem-unu resample; skipped when teem-unu is not on PATH).
#include "filters/reconstruct.hpp"

#include <gtest/gtest.h>

#include "tests/support/process.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace dvrdiff {
namespace {

Volume random_volume(Dims dims, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  for (float& x : v) x = u(rng);
  return Volume(dims, std::move(v));
}

template <class F>
Volume function_volume(Dims dims, F f) {
  std::vector<float> v;
  for (std::int64_t k = 0; k < dims[2]; ++k)
    for (std::int64_t j = 0; j < dims[1]; ++j)
      for (std::int64_t i = 0; i < dims[0]; ++i)
        v.push_back(static_cast<float>(f(double(i), double(j), double(k))));
  return Volume(dims, std::move(v));
}

// Positions over the grid widened by `margin` on every side (negative: the interior only),
// plus a few grid and half-integer points on the boundary when margin >= 0.
std::vector<Vec3> positions(const Volume& vol, int count, unsigned seed, double margin = 1.5) {
  std::mt19937 rng(seed);
  std::vector<Vec3> out;
  for (int n = 0; n < count; ++n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a) {
      std::uniform_real_distribution<double> u(-margin, vol.dims()[a] - 1 + margin);
      p[a] = u(rng);
    }
    out.push_back(p);
  }
  if (margin < 0) return out;  // interior positions only
  out.push_back({0, 0, 0});
  out.push_back({2, 3, 1});
  out.push_back({2.5, 1.5, 3.5});
  return out;
}

std::vector<Kernel> value_kernels() {
  return {nearest_kernel(),        tent_kernel(),          catmull_rom_kernel(),
          bspline_kernel(),        tmf_kernel(0, 3, 4),    tmf_kernel(-1, -1, 1),
          tmf_kernel(2, 1, 4),     interdiff_kernel(),     tmf_kernel(0, 1, 1),
          shifted_difference(catmull_rom_kernel(), 1.0, 0.5, "cd/cr")};
}

double brute_value(const Volume& vol, const Kernel& kx, const Kernel& ky, const Kernel& kz,
                   const Vec3& p, Boundary b) {
  double s = 0.0;
  const auto lo = [](double x) { return static_cast<std::int64_t>(std::floor(x)) - 6; };
  for (std::int64_t k = lo(p[2]); k <= lo(p[2]) + 12; ++k)
    for (std::int64_t j = lo(p[1]); j <= lo(p[1]) + 12; ++j)
      for (std::int64_t i = lo(p[0]); i <= lo(p[0]) + 12; ++i)
        s += vol.at(i, j, k, b) * kx.eval(p[0] - i) * ky.eval(p[1] - j) * kz.eval(p[2] - k);
  return s;
}

TEST(ReconstructValue, FastPathsEqualGenericPathAndBruteForce) {
  const Volume vol = random_volume({9, 8, 7}, 3);
  for (const Kernel& k : value_kernels())
    for (Boundary b : {Boundary::Clamp, Boundary::Zero})
      for (const Vec3& p : positions(vol, 60, 11)) {
        const float fast = reconstruct_value(vol, k, p, b);
        EXPECT_EQ(fast, detail::reconstruct_value_generic(vol, k, p, b)) << k.name;
        EXPECT_NEAR(fast, brute_value(vol, k, k, k, p, b), 2e-5) << k.name;
      }
}

TEST(ReconstructValue, InterpolatesSamplesAndReproducesPolynomials) {
  const Volume vol = random_volume({5, 6, 7}, 5);
  for (const Kernel& k : {tent_kernel(), catmull_rom_kernel(), tmf_kernel(0, 3, 4)})
    for (std::int64_t i : {0, 2, 4})
      EXPECT_EQ(reconstruct_value(vol, k, {double(i), 3.0, 6.0}, Boundary::Clamp),
                vol.at(i, 3, 6))
          << k.name;
  // Catmull-Rom (3EF) reproduces a quadratic away from the boundary; the tent a trilinear.
  const auto quad = [](double x, double y, double z) {
    return 0.5 * x * x - 0.25 * y * z + 0.125 * z * z + x - 2 * y + 3;
  };
  const Volume q = function_volume({10, 10, 10}, quad);
  const auto tril = [](double x, double y, double z) { return 0.5 * x * y * z - x + 0.25 * z; };
  const Volume t = function_volume({10, 10, 10}, tril);
  for (const Vec3& p : positions(q, 50, 9, -2.0)) {
    EXPECT_NEAR(reconstruct_value(q, catmull_rom_kernel(), p, Boundary::Clamp),
                quad(p[0], p[1], p[2]), 1e-4);
    EXPECT_NEAR(reconstruct_value(t, tent_kernel(), p, Boundary::Clamp),
                tril(p[0], p[1], p[2]), 1e-4);
  }
}

TEST(ReconstructValue, BoundaryRules) {
  const Volume vol = function_volume({4, 4, 4}, [](double, double, double) { return 2.0; });
  // Clamp keeps a constant field constant everywhere; zero padding fades it out.
  EXPECT_FLOAT_EQ(reconstruct_value(vol, catmull_rom_kernel(), {-0.5, 1.0, 3.2}, Boundary::Clamp), 2.0f);
  EXPECT_FLOAT_EQ(reconstruct_value(vol, tent_kernel(), {-0.5, 1.0, 1.0}, Boundary::Zero), 1.0f);
  EXPECT_EQ(reconstruct_value(vol, tent_kernel(), {-1.0, 1.0, 1.0}, Boundary::Zero), 0.0f);
}

struct GradPair {
  Kernel deriv, cross;
};

std::vector<GradPair> gradient_pairs() {
  return {{tmf_kernel(1, 0, 2), tent_kernel()},          {centdiff_kernel(1.0), tent_kernel()},
          {interdiff_kernel(), tent_kernel()},           {tmf_kernel(1, 1, 4), catmull_rom_kernel()},
          {tmf_kernel(1, 1, 4), tent_kernel()},          {tmf_kernel(1, -1, 1), nearest_kernel()},
          {interdiff_kernel(), nearest_kernel()},        {tmf_kernel(1, 3, 4), bspline_kernel()},
          {tmf_kernel(2, 3, 4), tmf_kernel(0, 3, 4)},    {tmf_kernel(1, 2, 2), tmf_kernel(0, 1, 1)},
          {tmf_kernel(1, 0, 2), catmull_rom_kernel()}};
}

TEST(ReconstructGradient, FastPathsEqualGenericPathAndBruteForce) {
  const Volume vol = random_volume({8, 9, 7}, 4);
  for (const GradPair& g : gradient_pairs())
    for (Boundary b : {Boundary::Clamp, Boundary::Zero})
      for (const Vec3& p : positions(vol, 40, 12)) {
        const auto fast = reconstruct_gradient(vol, g.deriv, g.cross, p, b);
        const auto generic = detail::reconstruct_gradient_generic(vol, g.deriv, g.cross, p, b);
        const double want[3] = {brute_value(vol, g.deriv, g.cross, g.cross, p, b),
                                brute_value(vol, g.cross, g.deriv, g.cross, p, b),
                                brute_value(vol, g.cross, g.cross, g.deriv, p, b)};
        for (int a = 0; a < 3; ++a) {
          EXPECT_EQ(fast[a], generic[a]) << g.deriv.name << "/" << g.cross.name;
          EXPECT_NEAR(fast[a], want[a], 1e-4) << g.deriv.name << "/" << g.cross.name;
        }
      }
}

TEST(ReconstructGradient, ExactForLinearFieldsInTheInterior) {
  const auto lin = [](double x, double y, double z) { return 2 * x - 0.5 * y + 0.25 * z + 1; };
  const Volume vol = function_volume({12, 12, 12}, lin);
  for (const GradPair& g : gradient_pairs()) {
    if (g.deriv.derivative != 1) continue;
    for (const Vec3& p : positions(vol, 30, 8, -4.0)) {
      const auto grad = reconstruct_gradient(vol, g.deriv, g.cross, p, Boundary::Clamp);
      EXPECT_NEAR(grad[0], 2.0 * (g.deriv.name == "centdiff:1" ? 2 : 1), 1e-4) << g.deriv.name;
      EXPECT_NEAR(grad[1], -0.5 * (g.deriv.name == "centdiff:1" ? 2 : 1), 1e-4) << g.deriv.name;
      EXPECT_NEAR(grad[2], 0.25 * (g.deriv.name == "centdiff:1" ? 2 : 1), 1e-4) << g.deriv.name;
    }
  }
}

// docs/formulas.md §3.1 (a) and §2.2: CENTDIFF at the grid points, blended trilinearly, is tmf:1,0,2 on
// the derivative axis with tents across (2s * tmf:1,0,2 for scale s), boundaries included.
TEST(ReconstructCentdiff, TrilinearCentdiffEqualsTmf102WithTentCrossFilters) {
  const Volume vol = random_volume({7, 6, 8}, 21);
  for (double s : {0.5, 1.0})
    for (Boundary b : {Boundary::Clamp, Boundary::Zero})
      for (const Vec3& p : positions(vol, 200, 22, 2.5)) {
        const auto cd = centdiff_gradient_trilinear(vol, p, s, b);
        const auto conv = reconstruct_gradient(vol, centdiff_kernel(s), tent_kernel(), p, b);
        const auto tmf = reconstruct_gradient(vol, tmf_kernel(1, 0, 2), tent_kernel(), p, b);
        for (int a = 0; a < 3; ++a) {
          EXPECT_NEAR(cd[a], conv[a], 1e-6) << "s=" << s;
          EXPECT_NEAR(cd[a], 2 * s * tmf[a], 1e-6) << "s=" << s;
        }
      }
}

// docs/formulas.md §3.2: InterDiff on the staggered lattice is D_ID on the derivative axis with
// tents across.
TEST(ReconstructInterdiff, StaggeredInterDiffEqualsDidKernelWithTentCrossFilters) {
  const Volume vol = random_volume({6, 8, 7}, 31);
  for (Boundary b : {Boundary::Clamp, Boundary::Zero})
    for (const Vec3& p : positions(vol, 200, 32, 2.5)) {
      const auto id = interdiff_gradient(vol, p, b);
      const auto conv = reconstruct_gradient(vol, interdiff_kernel(), tent_kernel(), p, b);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(id[a], conv[a], 1e-6);
    }
  // At a grid point InterDiff is CENTDIFF (scale 1/2); half-way it is the plain difference.
  EXPECT_NEAR(interdiff_gradient(vol, {2, 3, 4}, Boundary::Clamp)[1],
              0.5 * (vol.at(2, 4, 4) - vol.at(2, 2, 4)), 1e-6);
  EXPECT_NEAR(interdiff_gradient(vol, {2.5, 3, 4}, Boundary::Clamp)[0],
              vol.at(3, 3, 4) - vol.at(2, 3, 4), 1e-6);
}

// A d = 1 checkerboard (0 / 255 alternating on every axis), [KWP] Sec. 7.3 and Fig. 12.
Volume checkerboard(std::int64_t n) {
  return function_volume({n, n, n}, [](double i, double j, double k) {
    return (static_cast<int>(i + j + k) % 2) ? 255.0 : 0.0;
  });
}

TEST(ReconstructCentdiff, CheckerboardGradientIsZeroInTheInterior) {
  const Volume vol = checkerboard(8);
  for (const Vec3& p : positions(vol, 200, 41, -1.0)) {  // [1, 6]^3: stencils stay inside
    for (float g : centdiff_gradient_trilinear(vol, p, 0.5, Boundary::Clamp)) EXPECT_EQ(g, 0.0f);
    for (float g : reconstruct_gradient(vol, tmf_kernel(1, 0, 2), tent_kernel(), p,
                                        Boundary::Clamp))
      EXPECT_NEAR(g, 0.0f, 1e-9);
  }
}

TEST(ReconstructInterdiff, CheckerboardGradientIsMaximalAndAlternating) {
  const Volume vol = checkerboard(8);
  for (int i = 1; i <= 5; ++i)
    for (int j = 1; j <= 6; ++j) {
      const Vec3 p{i + 0.5, double(j), 3.0};
      const auto g = interdiff_gradient(vol, p, Boundary::Clamp);
      const float sign = ((i + j + 3) % 2) ? -1.0f : 1.0f;  // f(i) = 255 -> falling edge
      EXPECT_EQ(g[0], sign * 255.0f) << i << "," << j;
      EXPECT_EQ(g[1], 0.0f);
      EXPECT_EQ(g[2], 0.0f);
      EXPECT_EQ(g, reconstruct_gradient(vol, interdiff_kernel(), tent_kernel(), p,
                                        Boundary::Clamp));
    }
  // Between, the InterDiff Nyquist response of docs/formulas.md §2.3 (0 at the samples, magnitude 1
  // at the quarter points, 2 half-way) times the checkerboard's amplitude 127.5.
  EXPECT_EQ(interdiff_gradient(vol, {3.0, 3.0, 3.0}, Boundary::Clamp)[0], 0.0f);
  EXPECT_NEAR(std::fabs(interdiff_gradient(vol, {3.25, 3.0, 3.0}, Boundary::Clamp)[0]), 127.5f, 1e-4);
}

// ---- Teem cross-checks --------------------------------------------------------------------
//
// teem-unu resample -s M -min 0 -max N-1 -c node with M = 4 (N-1) + 1 puts output sample o at
// input index position x = o / 4 (node centring: the first and last samples coincide).
// -nrn turns off Teem's per-pass weight renormalization so that we see the raw kernels;
// -b bleed is Boundary::Clamp and -b pad -v 0 is Boundary::Zero. Teem's kernels use truncated
// decimals (errors up to 1.2e-8) and its resampler computes in float, hence the tolerance.

bool have_unu() { return dvrdiff::test::have_command("teem-unu"); }

std::string run(const std::string& command) {
  const auto result = dvrdiff::test::run_command(command);
  EXPECT_EQ(result.code, 0) << command;
  return result.out;
}

// A minimal ASCII NRRD writer (double values written exactly).
void write_nrrd(const std::filesystem::path& path, const std::vector<std::int64_t>& sizes,
                const std::vector<double>& values) {
  std::ofstream f(path);
  f << "NRRD0004\ntype: double\ndimension: " << sizes.size() << "\nsizes:";
  for (auto s : sizes) f << " " << s;
  f << "\nencoding: ascii\n\n";
  char buf[40];
  for (double v : values) {
    std::snprintf(buf, sizeof buf, "%.17g\n", v);
    f << buf;
  }
}

// The values of the raw little-endian double NRRD that `teem-unu resample -t double -o -`
// prints (empty when the header says otherwise).
std::vector<double> parse_raw_nrrd(const std::string& text) {
  std::vector<double> out;
  const auto body = text.find("\n\n");
  if (body == std::string::npos) return out;
  const std::string header = text.substr(0, body + 1);
  if (header.find("type: double\n") == std::string::npos ||
      header.find("encoding: raw\n") == std::string::npos ||
      header.find("endian: little\n") == std::string::npos ||
      std::endian::native != std::endian::little)
    return out;
  const std::size_t n = (text.size() - body - 2) / sizeof(double);
  out.resize(n);
  std::memcpy(out.data(), text.data() + body + 2, n * sizeof(double));
  return out;
}

struct TempFile {
  std::filesystem::path path;
  explicit TempFile(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             (name + "-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
              "-" + std::to_string(std::rand()) + ".nrrd")) {}
  ~TempFile() { std::filesystem::remove(path); }
};

std::string unu_boundary(Boundary b) { return b == Boundary::Clamp ? "bleed" : "pad -v 0"; }

TEST(KernelTeem, OneDimensionalResampleMatchesEveryTmfKernel) {
  if (!have_unu()) GTEST_SKIP() << "teem-unu is not installed";
  const int n = 14;
  const int m = 4 * (n - 1) + 1;
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<double> f(n);
  for (double& v : f) v = u(rng);
  const TempFile in("dvrdiff-kernel-teem");
  write_nrrd(in.path, {n}, f);
  std::vector<Kernel> ks;
  for (int d = -1; d <= 2; ++d)
    for (int c = -1; c <= 3; ++c)
      for (int a = 1; a <= 4; ++a) {
        ks.push_back(tmf_kernel(d, c, a));
        if (tmf_info(d, c, a).free_parameter) ks.push_back(tmf_kernel(d, c, a, 0.3));
      }
  ks.push_back(centdiff_kernel(0.5));
  for (std::size_t ki = 0; ki < ks.size(); ++ki) {
    const Kernel& k = ks[ki];
    ASSERT_FALSE(k.teem.empty());
    for (Boundary b : {Boundary::Clamp, Boundary::Zero}) {
      if (b == Boundary::Zero && ki % 8 != 0) continue;  // zero padding on a subset
      const std::string cmd = "teem-unu resample -i " + in.path.string() + " -s " +
                              std::to_string(m) + " -min 0 -max " + std::to_string(n - 1) +
                              " -k " + k.teem + " -c node -nrn -t double -b " + unu_boundary(b) +
                              " -o -";
      const std::vector<double> teem = parse_raw_nrrd(run(cmd));
      ASSERT_EQ(teem.size(), static_cast<std::size_t>(m)) << cmd;
      for (int o = 0; o < m; ++o) {
        const double x = o / 4.0;
        double w[kMaxKernelPieces];
        const int j0 = k.weights(x, w);
        double s = 0.0, as = 0.0;
        for (int q = 0; q < k.pieces; ++q) {
          const int j = j0 + q;
          const double fj = (j >= 0 && j < n) ? f[j] : (b == Boundary::Zero ? 0.0 : f[j < 0 ? 0 : n - 1]);
          s += w[q] * fj;
          as += std::fabs(w[q] * fj);
        }
        EXPECT_NEAR(s, teem[o], 1e-6 * std::max(1.0, as)) << k.name << " x=" << x << " " << cmd;
      }
    }
  }
}

std::vector<double> volume_values(const Volume& v) {
  const std::vector<float> f = v.float_values();
  return std::vector<double>(f.begin(), f.end());
}

TEST(ReconstructTeem, ValueMatchesUnuResample3D) {
  if (!have_unu()) GTEST_SKIP() << "teem-unu is not installed";
  const Dims dims{6, 5, 7};
  const Volume vol = random_volume(dims, 51);
  const TempFile in("dvrdiff-reconstruct-teem");
  write_nrrd(in.path, {dims[0], dims[1], dims[2]}, volume_values(vol));
  const Dims out{4 * (dims[0] - 1) + 1, 4 * (dims[1] - 1) + 1, 4 * (dims[2] - 1) + 1};
  for (const Kernel& k : {tent_kernel(), catmull_rom_kernel(), bspline_kernel(),
                          tmf_kernel(0, 3, 4), tmf_kernel(-1, 1, 4, 0.3)})
    for (Boundary b : {Boundary::Clamp, Boundary::Zero}) {
      std::ostringstream cmd;
      cmd << "teem-unu resample -i " << in.path.string() << " -s " << out[0] << " " << out[1]
          << " " << out[2] << " -min 0 0 0 -max " << dims[0] - 1 << " " << dims[1] - 1 << " "
          << dims[2] - 1 << " -k " << k.teem << " -c node -nrn -t double -b "
          << unu_boundary(b) << " -o -";
      const std::vector<double> teem = parse_raw_nrrd(run(cmd.str()));
      ASSERT_EQ(teem.size(), static_cast<std::size_t>(out[0] * out[1] * out[2])) << cmd.str();
      std::size_t idx = 0;
      for (std::int64_t z = 0; z < out[2]; ++z)
        for (std::int64_t y = 0; y < out[1]; ++y)
          for (std::int64_t x = 0; x < out[0]; ++x, ++idx) {
            const Vec3 p{x / 4.0, y / 4.0, z / 4.0};
            EXPECT_NEAR(reconstruct_value(vol, k, p, b), teem[idx], 2e-6) << k.name;
          }
    }
}

// The gradient's component a: resample axis a with the derivative kernel, then the other two
// axes with the cross kernel (separable, so two passes give the 3-D convolution).
TEST(ReconstructTeem, GradientMatchesTwoPassUnuResample) {
  if (!have_unu()) GTEST_SKIP() << "teem-unu is not installed";
  const Dims dims{6, 7, 5};
  const Volume vol = random_volume(dims, 61);
  const TempFile in("dvrdiff-gradient-teem");
  write_nrrd(in.path, {dims[0], dims[1], dims[2]}, volume_values(vol));
  const Dims out{4 * (dims[0] - 1) + 1, 4 * (dims[1] - 1) + 1, 4 * (dims[2] - 1) + 1};
  const std::string range = " -min 0 0 0 -max " + std::to_string(dims[0] - 1) + " " +
                            std::to_string(dims[1] - 1) + " " + std::to_string(dims[2] - 1);
  const GradPair pairs[] = {{tmf_kernel(1, 0, 2), tent_kernel()},
                            {tmf_kernel(1, 1, 4), catmull_rom_kernel()},
                            {tmf_kernel(1, 0, 3, 0.3), bspline_kernel()}};
  for (const GradPair& g : pairs)
    for (int axis = 0; axis < 3; ++axis) {
      std::string s1, s2;
      for (int a = 0; a < 3; ++a) {
        s1 += ' ';  // appended piecewise: " " + string trips GCC 12's -Wrestrict
        s1 += a == axis ? std::to_string(out[a]) : std::string("=");
        s2 += ' ';
        s2 += a != axis ? std::to_string(out[a]) : std::string("=");
      }
      const std::string cmd = "teem-unu resample -i " + in.path.string() + " -s" + s1 + range +
                              " -k " + g.deriv.teem + " -c node -nrn -t double -o - | " +
                              "teem-unu resample -s" + s2 + range + " -k " + g.cross.teem +
                              " -c node -nrn -t double -o -";
      const std::vector<double> teem = parse_raw_nrrd(run(cmd));
      ASSERT_EQ(teem.size(), static_cast<std::size_t>(out[0] * out[1] * out[2])) << cmd;
      std::size_t idx = 0;
      for (std::int64_t z = 0; z < out[2]; ++z)
        for (std::int64_t y = 0; y < out[1]; ++y)
          for (std::int64_t x = 0; x < out[0]; ++x, ++idx) {
            const Vec3 p{x / 4.0, y / 4.0, z / 4.0};
            const auto grad = reconstruct_gradient(vol, g.deriv, g.cross, p, Boundary::Clamp);
            EXPECT_NEAR(grad[axis], teem[idx], 4e-6) << g.deriv.name << " axis " << axis;
          }
    }
}

}  // namespace
}  // namespace dvrdiff
