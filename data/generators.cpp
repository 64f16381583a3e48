#include "data/generators.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "data/samples_impl.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::data {
namespace {

using detail::format_number;
constexpr double kPi = std::numbers::pi;
constexpr const char* kAxisNames[3] = {"x", "y", "z"};

// Spec errors name the key: "scene.volume.n: 0 (expected an integer >= 2)" from
// make_volume, "checkerboard: n: 0 (...)" from a direct call.
void check_int(long long value, long long min, const std::string& key) {
  if (value < min)
    throw_spec_error(key + ": " + std::to_string(value) +
                     " (expected an integer >= " + std::to_string(min) + ")");
}

void check_finite(double value, const std::string& key) {
  if (!std::isfinite(value))
    throw_spec_error(key + ": " + format_number(value) + " (expected a finite number)");
}

// dims within kMaxVolumeSamples, as a Spec error naming `key`.
std::int64_t check_size(const Dims& dims, const std::string& key, long long value) {
  std::int64_t count = 1;
  for (std::int64_t d : dims) {
    if (count > kMaxVolumeSamples / d)
      throw_spec_error(key + ": " + std::to_string(value) + " makes " + std::to_string(dims[0]) +
                       "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                       " samples (expected at most " + std::to_string(kMaxVolumeSamples) + ")");
    count *= d;
  }
  return count;
}

Volume checkerboard_impl(int n, int d, double low, double high, CheckerRule rule,
                         const std::string& prefix) {
  check_int(n, 1, prefix + "n");
  check_int(d, 1, prefix + "d");
  check_finite(low, prefix + "low");
  check_finite(high, prefix + "high");
  const Dims dims{n, n, n};
  std::vector<float> values(static_cast<std::size_t>(check_size(dims, prefix + "n", n)));
  const auto lo = static_cast<float>(low), hi = static_cast<float>(high);
  std::size_t at = 0;
  for (std::int64_t k = 0; k < n; ++k)
    for (std::int64_t j = 0; j < n; ++j)
      for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t parity =
            rule == CheckerRule::BlockParity ? i / d + j / d + k / d : (i + j + k) / d;
        values[at++] = parity % 2 == 1 ? lo : hi;
      }
  return Volume(dims, std::move(values));
}

Volume ramp_impl(int n, RampAxis axis, double low, double high, const std::string& prefix) {
  check_int(n, 2, prefix + "n");
  check_finite(low, prefix + "low");
  check_finite(high, prefix + "high");
  const Dims dims{n, n, n};
  std::vector<float> values(static_cast<std::size_t>(check_size(dims, prefix + "n", n)));
  const double last = n - 1;
  std::size_t at = 0;
  for (std::int64_t k = 0; k < n; ++k)
    for (std::int64_t j = 0; j < n; ++j)
      for (std::int64_t i = 0; i < n; ++i) {
        double beta = 0;
        switch (axis) {
          case RampAxis::X: beta = double(i) / last; break;
          case RampAxis::Y: beta = double(j) / last; break;
          case RampAxis::Z: beta = double(k) / last; break;
          case RampAxis::XYZ: beta = double(i + j + k) / (3 * last); break;
        }
        values[at++] = static_cast<float>(low * (1 - beta) + high * beta);
      }
  return Volume(dims, std::move(values));
}

Volume marschner_lobb_impl(int n, double fm, double alpha, Lattice lattice,
                           const std::string& prefix) {
  check_int(n, 2, prefix + "n");
  check_finite(fm, prefix + "fm");
  check_finite(alpha, prefix + "alpha");
  if (alpha < 0)
    throw_spec_error(prefix + "alpha: " + format_number(alpha) + " (expected a value >= 0)");
  const Dims dims{n, n, n};
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    x[i] = lattice == Lattice::Node ? -1.0 + 2.0 * i / (n - 1) : -1.0 + (2.0 * i + 1) / n;
  std::vector<float> values(static_cast<std::size_t>(check_size(dims, prefix + "n", n)));
  std::size_t at = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        values[at++] = static_cast<float>(marschner_lobb_value(x[i], x[j], x[k], fm, alpha));
  const double spacing = lattice == Lattice::Node ? 2.0 / (n - 1) : 2.0 / n;
  const double origin = lattice == Lattice::Node ? -1.0 : -1.0 + 1.0 / n;
  return Volume(dims, std::move(values), {spacing, spacing, spacing}, {origin, origin, origin});
}

void check_blocks(const std::array<VfBlock, 9>& blocks, int block_size, const std::string& prefix) {
  check_int(block_size, 1, prefix + "block_size");
  for (int b = 0; b < 9; ++b)
    for (int a = 0; a < 3; ++a) {
      const int d = blocks[b].d[a], step = blocks[b].step[a];
      const std::string where = prefix + "blocks[" + std::to_string(b) + "]: axis " + kAxisNames[a];
      if (d < 1)
        throw_spec_error(where + ": d " + std::to_string(d) + " (expected an integer >= 1)");
      if (step < 1 || step > d)
        throw_spec_error(where + ": step " + std::to_string(step) +
                         " (expected an integer with 1 <= step <= d = " + std::to_string(d) + ")");
    }
}

Volume vf_checkerboard_impl(double low, double high, const std::array<VfBlock, 9>& blocks,
                            int block_size, const std::string& prefix) {
  check_finite(low, prefix + "low");
  check_finite(high, prefix + "high");
  check_blocks(blocks, block_size, prefix);
  const std::int64_t bs = block_size;
  const Dims dims{3 * bs, 3 * bs, bs};
  std::vector<float> values(
      static_cast<std::size_t>(check_size(dims, prefix + "block_size", block_size)));
  std::size_t at = 0;
  for (std::int64_t k = 0; k < dims[2]; ++k)
    for (std::int64_t j = 0; j < dims[1]; ++j)
      for (std::int64_t i = 0; i < dims[0]; ++i) {
        const VfBlock& block = blocks[static_cast<std::size_t>(3 * (j / bs) + i / bs)];
        const std::int64_t local[3] = {i % bs, j % bs, k % bs};
        double sum = 0;
        for (int a = 0; a < 3; ++a)
          sum += vf_triangle_wave(static_cast<int>(local[a]), block.d[a], block.step[a]);
        const double tri = 1.0 - std::fabs(1.0 - std::fmod(sum, 2.0));
        values[at++] = static_cast<float>(high - (high - low) * tri);
      }
  return Volume(dims, std::move(values));
}

}  // namespace

Volume checkerboard(int n, int d, double low, double high, CheckerRule rule) {
  return checkerboard_impl(n, d, low, high, rule, "checkerboard: ");
}

Volume ramp(int n, RampAxis axis, double low, double high) {
  return ramp_impl(n, axis, low, high, "ramp: ");
}

double marschner_lobb_value(double x, double y, double z, double fm, double alpha) {
  const double r = std::sqrt(x * x + y * y);
  const double rho_r = std::cos(2 * kPi * fm * std::cos(kPi * r / 2));
  return (1 - std::sin(kPi * z / 2) + alpha * (1 + rho_r)) / (2 * (1 + alpha));
}

std::array<double, 3> marschner_lobb_gradient(double x, double y, double z, double fm,
                                              double alpha) {
  const double r = std::sqrt(x * x + y * y);
  // sin(pi r/2)/r, with its series near 0 where the quotient loses precision.
  const double h = kPi * r / 2;
  const double sinc = r < 1e-4 ? (kPi / 2) * (1 - h * h / 6) : std::sin(h) / r;
  const double k = alpha * kPi * kPi * fm / (2 * (1 + alpha));
  const double radial = k * sinc * std::sin(2 * kPi * fm * std::cos(h));
  return {radial * x, radial * y, -(kPi / 4) * std::cos(kPi * z / 2) / (1 + alpha)};
}

Volume marschner_lobb(int n, double fm, double alpha, Lattice lattice) {
  return marschner_lobb_impl(n, fm, alpha, lattice, "marschner_lobb: ");
}

double vf_triangle_wave(int i, int d, int step) {
  const std::int64_t period = 2 * std::int64_t{d};
  const std::int64_t p = ((i % period) + period) % period;
  const double s = step, dd = d;
  if (p < d) return std::floor(double(p) / s) * s / dd;
  return 1.0 - std::floor(double(p - d) / s) * s / dd;
}

Volume vf_checkerboard(double low, double high, const std::array<VfBlock, 9>& blocks,
                       int block_size) {
  return vf_checkerboard_impl(low, high, blocks, block_size, "vf_checkerboard: ");
}

Volume make_volume(const VolumeSpec& spec) {
  if (spec.source == VolumeSource::File) return read_volume(spec.file);
  const GeneratorParams& g = spec.generator;
  const std::string prefix = "scene.volume.";
  switch (g.generator) {
    case Generator::Checkerboard: return checkerboard_impl(g.n, g.d, g.low, g.high, g.rule, prefix);
    case Generator::Ramp: return ramp_impl(g.n, g.axis, g.low, g.high, prefix);
    case Generator::MarschnerLobb:
      return marschner_lobb_impl(g.n, g.fm, g.alpha, g.lattice, prefix);
    case Generator::VfCheckerboard:
      return vf_checkerboard_impl(g.low, g.high, g.blocks, g.block_size, prefix);
  }
  throw Error(ErrorKind::Internal, "make_volume: unknown generator");
}

}  // namespace dvrdiff::data
