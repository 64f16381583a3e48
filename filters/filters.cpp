#include "filters/filters.hpp"

#include <charconv>
#include <cmath>
#include <utility>

namespace dvrdiff {
namespace {

std::string dca_name(int d, int c, int a) {
  auto field = [](int v) { return v == -1 ? std::string("n") : std::to_string(v); };
  return "tmf:" + field(d) + "," + field(c) + "," + std::to_string(a);
}

// Shortest round-trip text of a double.
std::string number_text(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void check_tmf_range(int d, int c, int a) {
  auto fail = [&](const std::string& what) {
    throw_spec_error(dca_name(d, c, a) + ": " + what);
  };
  if (d < -1 || d > 2)
    fail("derivative order " + std::to_string(d) + " is out of range (expected -1..2)");
  if (c < -1 || c > 3)
    fail("continuity " + std::to_string(c) + " is out of range (expected -1..3)");
  if (a < 1 || a > 4) fail("EF order " + std::to_string(a) + " is out of range (expected 1..4)");
}

// Trims trailing all-zero powers so Horner does no useless work.
void trim_degree(Kernel& k) {
  while (k.degree > 0) {
    bool zero = true;
    for (int i = 0; i < k.pieces; ++i) zero = zero && k.coefficient(i, k.degree) == 0.0;
    if (!zero) break;
    --k.degree;
  }
}

}  // namespace

const TmfInfo& tmf_info(int d, int c, int a) {
  check_tmf_range(d, c, a);
  return detail::kTmfTable[d + 1][c + 1][a - 1].info;
}

Kernel tmf_kernel(int d, int c, int a, double parameter) {
  check_tmf_range(d, c, a);
  const detail::TmfEntry& e = detail::kTmfTable[d + 1][c + 1][a - 1];
  if (!std::isfinite(parameter))
    throw_spec_error(dca_name(d, c, a) + ": parameter " + number_text(parameter) +
                     " is not finite");
  Kernel k;
  k.start = -e.info.radius;
  k.pieces = 2 * e.info.radius;
  k.degree = e.info.degree;
  k.derivative = d;
  k.even = e.info.even;
  const int n = e.info.degree + 1;
  for (int i = 0; i < k.pieces; ++i)
    for (int p = 0; p < n; ++p) {
      double v = e.c0[i * n + p];
      if (e.c1 != nullptr) v += parameter * e.c1[i * n + p];
      k.coefficient(i, p) = v;
    }
  trim_degree(k);
  k.name = e.info.name;
  if (e.info.free_parameter && parameter != 0.0) {
    k.name += ',';  // appended piecewise: "," + text trips GCC 12's -Wrestrict
    k.name += number_text(parameter);
  }
  k.teem = k.name;
  return k;
}

Kernel nearest_kernel() {
  Kernel k;
  k.start = -0.5;
  k.pieces = 1;
  k.degree = 0;
  k.derivative = 0;
  k.even = true;
  k.coefficient(0, 0) = 1.0;
  k.name = "nearest";
  k.teem = "box";  // Teem's box is 1/2 at +-1/2; ours is half-open like the tmf pieces
  return k;
}

Kernel tent_kernel() {
  Kernel k = tmf_kernel(0, 0, 2);
  k.name = "tent";
  return k;
}

Kernel catmull_rom_kernel() {
  Kernel k = tmf_kernel(0, 1, 3);
  k.name = "catmull-rom";
  return k;
}

Kernel bspline_kernel() {
  Kernel k = tmf_kernel(-1, 2, 2);
  k.name = "bspline";
  return k;
}

Kernel interdiff_kernel() {
  Kernel k;
  k.start = -1.5;
  k.pieces = 3;
  k.degree = 1;
  k.derivative = 1;
  k.even = false;
  // [-3/2,-1/2): x + 3/2 = t;  [-1/2,1/2): -2x = 1 - 2t;  [1/2,3/2): x - 3/2 = t - 1.
  k.coefficient(0, 0) = 0.0;
  k.coefficient(0, 1) = 1.0;
  k.coefficient(1, 0) = 1.0;
  k.coefficient(1, 1) = -2.0;
  k.coefficient(2, 0) = -1.0;
  k.coefficient(2, 1) = 1.0;
  k.name = "interdiff";
  return k;
}

Kernel scaled_kernel(const Kernel& k, double s, std::string name, std::string teem) {
  Kernel r = k;
  for (double& c : r.coefficients) c *= s;
  r.name = std::move(name);
  r.teem = std::move(teem);
  return r;
}

Kernel centdiff_kernel(double scale) {
  return scaled_kernel(tmf_kernel(1, 0, 2), 2.0 * scale, "centdiff:" + number_text(scale),
                       scale == 0.5 ? "tmf:1,0,2" : "");
}

Kernel shifted_difference(const Kernel& h, double shift, double scale, std::string name) {
  const double twice = 2.0 * shift;
  if (!(shift > 0.0) || twice != std::floor(twice))
    throw Error(ErrorKind::Internal,
                "shifted_difference: shift " + number_text(shift) +
                    " is not a positive multiple of 1/2");
  const int offset = static_cast<int>(twice);  // h(x - shift) starts `offset` pieces later
  Kernel k;
  k.start = h.start - shift;
  k.pieces = h.pieces + offset;
  if (k.pieces > kMaxKernelPieces)
    throw Error(ErrorKind::Internal, "shifted_difference: " + name + " needs " +
                                         std::to_string(k.pieces) + " pieces (at most " +
                                         std::to_string(kMaxKernelPieces) + ")");
  k.degree = h.degree;
  k.derivative = h.derivative + 1;
  k.even = !h.even;
  for (int i = 0; i < k.pieces; ++i)
    for (int e = 0; e <= h.degree; ++e) {
      double v = 0.0;
      if (i < h.pieces) v += h.coefficient(i, e);                     // h(x + shift)
      if (i - offset >= 0) v -= h.coefficient(i - offset, e);         // h(x - shift)
      k.coefficient(i, e) = scale * v;
    }
  trim_degree(k);
  k.name = std::move(name);
  return k;
}

Kernel reconstruction_kernel(const FilterSpec& spec) {
  switch (spec.kind) {
    case FilterKind::Nearest: return nearest_kernel();
    case FilterKind::Trilinear: return tent_kernel();
    case FilterKind::CatmullRom: return catmull_rom_kernel();
    case FilterKind::BSpline: return bspline_kernel();
    case FilterKind::Tmf:
      return tmf_kernel(spec.interpolating ? 0 : -1, spec.continuity, spec.ef, spec.parameter);
  }
  throw Error(ErrorKind::Internal, "reconstruction_kernel: unknown filter kind");
}

Kernel derivative_kernel(const GradientSpec& spec) {
  switch (spec.method) {
    case GradientMethod::CentralDifference: return centdiff_kernel(spec.centdiff_scale);
    case GradientMethod::IntermediateDifference: return interdiff_kernel();
    case GradientMethod::Filter: return tmf_kernel(1, spec.continuity, spec.ef, spec.parameter);
  }
  throw Error(ErrorKind::Internal, "derivative_kernel: unknown gradient method");
}

Kernel derivative_kernel(const GradientSpec& spec, const Kernel& interpolation) {
  switch (spec.method) {
    case GradientMethod::CentralDifference:
      return shifted_difference(interpolation, 1.0, spec.centdiff_scale,
                                "centdiff:" + number_text(spec.centdiff_scale) + "/" +
                                    interpolation.name);
    case GradientMethod::IntermediateDifference:
      return shifted_difference(interpolation, 0.5, 1.0, "interdiff/" + interpolation.name);
    case GradientMethod::Filter: return derivative_kernel(spec);
  }
  throw Error(ErrorKind::Internal, "derivative_kernel: unknown gradient method");
}

}  // namespace dvrdiff
