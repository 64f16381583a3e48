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

// The grid points [lo, hi) of a dims grid (box; all of it when null) as a volume placed
// where they lie in the whole (origin moved to lo), each sample f(i, j, k) at whole-grid
// indices, x fastest. The whole grid's size is checked as a Spec error naming `key`.
template <class F>
Volume generate(const Dims& dims, const ReadBox* box, const std::string& key, long long value, F&& f,
                std::array<double, 3> spacing = {1, 1, 1}, std::array<double, 3> origin = {0, 0, 0}) {
  check_size(dims, key, value);
  Dims lo{0, 0, 0}, hi = dims;
  if (box) {
    for (int a = 0; a < 3; ++a)
      if (!(0 <= box->lo[a] && box->lo[a] < box->hi[a] && box->hi[a] <= dims[a]))
        throw_input_error(key + ": grid points " + std::to_string(box->lo[a]) + " to " + std::to_string(box->hi[a]) +
                          " on axis " + std::to_string(a) + " asked for (expected a range inside its " +
                          std::to_string(dims[a]) + ")");
    lo = box->lo;
    hi = box->hi;
  }
  const Dims d{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  std::vector<float> values(static_cast<std::size_t>(d[0] * d[1] * d[2]));
  std::size_t at = 0;
  for (std::int64_t k = lo[2]; k < hi[2]; ++k)
    for (std::int64_t j = lo[1]; j < hi[1]; ++j)
      for (std::int64_t i = lo[0]; i < hi[0]; ++i) values[at++] = f(i, j, k);
  for (int a = 0; a < 3; ++a) origin[a] += spacing[a] * static_cast<double>(lo[a]);  // Volume::coordinate
  return Volume(d, std::move(values), spacing, origin);
}

Volume checkerboard_impl(int n, int d, double low, double high, CheckerRule rule,
                         const std::string& prefix, const ReadBox* box = nullptr) {
  check_int(n, 1, prefix + "n");
  check_int(d, 1, prefix + "d");
  check_finite(low, prefix + "low");
  check_finite(high, prefix + "high");
  const auto lo = static_cast<float>(low), hi = static_cast<float>(high);
  return generate({n, n, n}, box, prefix + "n", n, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::int64_t parity = rule == CheckerRule::BlockParity ? i / d + j / d + k / d : (i + j + k) / d;
    return parity % 2 == 1 ? lo : hi;
  });
}

Volume ramp_impl(int n, RampAxis axis, double low, double high, const std::string& prefix,
                 const ReadBox* box = nullptr) {
  check_int(n, 2, prefix + "n");
  check_finite(low, prefix + "low");
  check_finite(high, prefix + "high");
  const double last = n - 1;
  return generate({n, n, n}, box, prefix + "n", n, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    double beta = 0;
    switch (axis) {
      case RampAxis::X: beta = double(i) / last; break;
      case RampAxis::Y: beta = double(j) / last; break;
      case RampAxis::Z: beta = double(k) / last; break;
      case RampAxis::XYZ: beta = double(i + j + k) / (3 * last); break;
    }
    return static_cast<float>(low * (1 - beta) + high * beta);
  });
}

Volume marschner_lobb_impl(int n, double fm, double alpha, Lattice lattice,
                           const std::string& prefix, const ReadBox* box = nullptr) {
  check_int(n, 2, prefix + "n");
  check_finite(fm, prefix + "fm");
  check_finite(alpha, prefix + "alpha");
  if (alpha < 0)
    throw_spec_error(prefix + "alpha: " + format_number(alpha) + " (expected a value >= 0)");
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    x[i] = lattice == Lattice::Node ? -1.0 + 2.0 * i / (n - 1) : -1.0 + (2.0 * i + 1) / n;
  const double spacing = lattice == Lattice::Node ? 2.0 / (n - 1) : 2.0 / n;
  const double origin = lattice == Lattice::Node ? -1.0 : -1.0 + 1.0 / n;
  return generate(
      {n, n, n}, box, prefix + "n", n,
      [&](std::int64_t i, std::int64_t j, std::int64_t k) {
        return static_cast<float>(
            marschner_lobb_value(x[std::size_t(i)], x[std::size_t(j)], x[std::size_t(k)], fm, alpha));
      },
      {spacing, spacing, spacing}, {origin, origin, origin});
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
                            int block_size, const std::string& prefix, const ReadBox* box = nullptr) {
  check_finite(low, prefix + "low");
  check_finite(high, prefix + "high");
  check_blocks(blocks, block_size, prefix);
  const std::int64_t bs = block_size;
  return generate({3 * bs, 3 * bs, bs}, box, prefix + "block_size", block_size,
                  [&](std::int64_t i, std::int64_t j, std::int64_t k) {
                    const VfBlock& block = blocks[static_cast<std::size_t>(3 * (j / bs) + i / bs)];
                    const std::int64_t local[3] = {i % bs, j % bs, k % bs};
                    double sum = 0;
                    for (int a = 0; a < 3; ++a)
                      sum += vf_triangle_wave(static_cast<int>(local[a]), block.d[a], block.step[a]);
                    const double tri = 1.0 - std::fabs(1.0 - std::fmod(sum, 2.0));
                    return static_cast<float>(high - (high - low) * tri);
                  });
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

namespace {

Volume generated(const GeneratorParams& g, const ReadBox* box) {
  const std::string prefix = "scene.volume.";
  switch (g.generator) {
    case Generator::Checkerboard: return checkerboard_impl(g.n, g.d, g.low, g.high, g.rule, prefix, box);
    case Generator::Ramp: return ramp_impl(g.n, g.axis, g.low, g.high, prefix, box);
    case Generator::MarschnerLobb:
      return marschner_lobb_impl(g.n, g.fm, g.alpha, g.lattice, prefix, box);
    case Generator::VfCheckerboard:
      return vf_checkerboard_impl(g.low, g.high, g.blocks, g.block_size, prefix, box);
  }
  throw Error(ErrorKind::Internal, "make_volume: unknown generator");
}

}  // namespace

Volume make_volume(const VolumeSpec& spec) {
  if (spec.source == VolumeSource::File) return read_volume(spec.file);
  return generated(spec.generator, nullptr);
}

Volume make_volume(const VolumeSpec& spec, ReadBox& box) {
  if (spec.source == VolumeSource::File) return read_volume(spec.file, box);
  return generated(spec.generator, &box);
}

GridGeometry volume_grid(const VolumeSpec& spec) {
  if (spec.source == VolumeSource::File) {
    const VolumeFileInfo info = inspect_volume_file(spec.file);
    GridGeometry g;
    g.dims = info.dims;
    g.spacing = info.spacing;
    g.origin = info.origin;
    return g;
  }
  // A generator's grid: its first grid point alone says where the grid lies.
  ReadBox first{{0, 0, 0}, {1, 1, 1}};
  GridGeometry g = generated(spec.generator, &first).geometry();
  const GeneratorParams& p = spec.generator;
  const std::int64_t n = p.n, bs = p.block_size;
  g.dims = p.generator == Generator::VfCheckerboard ? Dims{3 * bs, 3 * bs, bs} : Dims{n, n, n};
  return g;
}

}  // namespace dvrdiff::data
