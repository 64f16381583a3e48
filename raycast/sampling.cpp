#include "raycast/sampling.hpp"
#include "base/vec_math.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dvrdiff::raycast {
namespace {


// World coordinate of fractional index x on an axis (linear between grid lines).
double world_at(const GridGeometry& v, int axis, double x) {
  const std::int64_t n = v.dims[axis];
  if (n == 1) return v.coordinate(axis, 0) + x * v.spacing[axis];
  const auto i = static_cast<std::int64_t>(std::clamp(std::floor(x), 0.0, double(n - 2)));
  const double c0 = v.coordinate(axis, i), c1 = v.coordinate(axis, i + 1);
  return c0 + (x - double(i)) * (c1 - c0);
}

}  // namespace

Sampler::Sampler(const Spec& spec, const GridGeometry& volume, const Camera& camera)
    : sampling_(spec.reconstruction.sampling), eye_(camera.eye()), forward_(camera.forward()) {
  const bool voxel = spec.reconstruction.data_location == DataLocation::Voxel;
  unit_ = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = volume.dims[a];
    for (std::int64_t i = 0; i + 1 < n; ++i)
      unit_ = std::min(unit_, volume.coordinate(a, i + 1) - volume.coordinate(a, i));
  }
  if (!std::isfinite(unit_)) unit_ = volume.spacing[0];

  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = volume.dims[a];
    const double first_gap = n > 1 ? volume.coordinate(a, 1) - volume.coordinate(a, 0) : volume.spacing[a];
    const double last_gap = n > 1 ? volume.coordinate(a, n - 1) - volume.coordinate(a, n - 2) : volume.spacing[a];
    domain_.lo[a] = volume.coordinate(a, 0) - (voxel ? 0.5 * first_gap : 0.0);
    domain_.hi[a] = volume.coordinate(a, n - 1) + (voxel ? 0.5 * last_gap : 0.0);
    auto& f = faces_[a];
    if (voxel) {
      f.push_back(domain_.lo[a]);
      for (std::int64_t i = 0; i + 1 < n; ++i)
        f.push_back(0.5 * (volume.coordinate(a, i) + volume.coordinate(a, i + 1)));
      f.push_back(domain_.hi[a]);
    } else {
      for (std::int64_t i = 0; i < n; ++i) f.push_back(volume.coordinate(a, i));
    }
  }

  principal_ = dvrdiff::principal_axis(forward_, volume.spacing);

  switch (sampling_.pattern) {
    case SamplingPattern::Regular: nominal_step_ = sampling_.step * unit_; break;
    case SamplingPattern::VolumeSlicing: nominal_step_ = sampling_.spacing * unit_; break;
    default: nominal_step_ = unit_; break;
  }
  if (sampling_.pattern == SamplingPattern::VolumeSlicing) {
    if (sampling_.orientation == SliceOrientation::Object) {
      const std::int64_t n = volume.dims[principal_];
      const double lo_index = voxel ? -0.5 : 0.0, hi_index = double(n - 1) + (voxel ? 0.5 : 0.0);
      const double k0 = std::ceil(lo_index / sampling_.spacing);
      for (double k = k0; k * sampling_.spacing <= hi_index + 1e-12; k += 1.0)
        slices_.push_back(world_at(volume, principal_, k * sampling_.spacing));
    } else {
      double nearest = INFINITY;
      for (int c = 0; c < 8; ++c) {
        const Vec3d corner{c & 1 ? domain_.hi[0] : domain_.lo[0], c & 2 ? domain_.hi[1] : domain_.lo[1],
                           c & 4 ? domain_.hi[2] : domain_.lo[2]};
        nearest = std::min(nearest, dot({corner[0] - eye_[0], corner[1] - eye_[1], corner[2] - eye_[2]},
                                        forward_));
      }
      first_depth_ = sampling_.first_slice == FirstSlice::NearestCorner
                         ? nearest
                         : std::ceil(nearest / nominal_step_) * nominal_step_;
    }
  }
}

bool Sampler::clip(const dvrdiff::Ray& ray, double& t_in, double& t_out) const noexcept {
  double lo = 0.0, hi = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    if (d == 0.0) {
      if (o < domain_.lo[a] || o > domain_.hi[a]) return false;
      continue;
    }
    double t0 = (domain_.lo[a] - o) / d, t1 = (domain_.hi[a] - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  if (!(lo < hi)) return false;  // a tangent (zero-length) hit contributes nothing
  t_in = lo;
  t_out = hi;
  return true;
}

void Sampler::crossings(const dvrdiff::Ray& ray, int axis, const std::vector<double>& planes, double t_in,
                        double t_out, std::vector<double>& out) const {
  const double d = ray.direction[axis];
  if (d == 0.0 || planes.empty()) return;
  const double o = ray.origin[axis];
  const double x_in = o + t_in * d, x_out = o + t_out * d;
  const double lo = std::min(x_in, x_out), hi = std::max(x_in, x_out);
  auto first = std::lower_bound(planes.begin(), planes.end(), lo);
  auto last = std::upper_bound(planes.begin(), planes.end(), hi);
  // t from each plane's own coordinate (never accumulated), in increasing order.
  auto emit = [&](double plane) {
    const double t = (plane - o) / d;
    if (t >= t_in && t <= t_out) out.push_back(t);
  };
  if (d > 0)
    for (auto it = first; it != last; ++it) emit(*it);
  else
    for (auto it = last; it != first;) emit(*--it);
}

std::size_t Sampler::positions_near(double t_in, double t_out, bool with_ends,
                                   const std::vector<Interval>& intervals,
                                   std::vector<double>& out) const {
  out.clear();
  const double step = nominal_step_;
  // The last lattice index K with t_in + K step <= t_out, as positions() finds it.
  double last = std::floor((t_out - t_in) / step);
  while (last > 0 && t_in + last * step > t_out) last -= 1.0;
  while (t_in + (last + 1.0) * step <= t_out) last += 1.0;
  const double tolerance = 1e-9 * unit_;
  const bool add_end = with_ends && t_out - (t_in + last * step) > tolerance;
  double next = 0.0;  // the first lattice index not yet emitted
  std::size_t emitted = 0;
  for (const Interval& iv : intervals) {
    const double k0 = std::max(next, std::floor((iv.t0 - t_in) / step) - 1.0);
    const double k1 = std::min(last, std::ceil((iv.t1 - t_in) / step) + 2.0);
    if (k0 > k1) continue;
    if (k0 > next && !out.empty()) out.push_back(std::numeric_limits<double>::quiet_NaN());
    for (double k = k0; k <= k1; k += 1.0) out.push_back(t_in + k * step);
    emitted += std::size_t(k1 - k0 + 1.0);
    next = k1 + 1.0;
  }
  if (add_end && next > last && !out.empty()) out.push_back(t_out);
  return std::size_t(last + 1.0) - emitted;
}

double jitter_unit(int seed, int x, int y, int sx, int sy) noexcept {
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  std::uint64_t h = mix(std::uint64_t(std::uint32_t(seed)));
  for (const int v : {x, y, sx, sy}) h = mix(h ^ std::uint64_t(std::uint32_t(v)));
  return double(h >> 11) * 0x1.0p-53;  // 53 bits: [0, 1)
}

void Sampler::positions(const dvrdiff::Ray& ray, double t_in, double t_out, bool with_ends,
                        std::vector<double>& out, double offset) const {
  out.clear();
  const double z_origin = dot({ray.origin[0] - eye_[0], ray.origin[1] - eye_[1], ray.origin[2] - eye_[2]},
                              forward_);
  const double z_rate = dot(ray.direction, forward_);  // depth per unit t (> 0 for rays in view)
  auto depth_lattice = [&](double z0, double dz) {
    if (!(z_rate > 0)) return;
    const double k0 = std::ceil((z_origin + t_in * z_rate - z0) / dz);
    const double k1 = std::floor((z_origin + t_out * z_rate - z0) / dz);
    for (double k = k0; k <= k1; k += 1.0) {
      const double t = (z0 + k * dz - z_origin) / z_rate;
      if (t >= t_in && t <= t_out) out.push_back(t);
    }
  };
  switch (sampling_.pattern) {
    case SamplingPattern::Regular:
      if (sampling_.origin == RegularOrigin::Entry) {
        const double start = offset != 0 ? t_in + offset : t_in;
        for (double k = 0;; k += 1.0) {
          const double t = start + k * nominal_step_;
          if (t > t_out) break;
          out.push_back(t);
        }
      } else {
        depth_lattice(offset, nominal_step_);
      }
      break;
    case SamplingPattern::CellFace:
      with_ends = true;
      if (sampling_.faces == CellFaces::All) {
        for (int a = 0; a < 3; ++a) crossings(ray, a, faces_[a], t_in, t_out, out);
      } else {
        crossings(ray, principal_, faces_[principal_], t_in, t_out, out);
      }
      break;
    case SamplingPattern::VolumeSlicing:
      if (sampling_.orientation == SliceOrientation::Object)
        crossings(ray, principal_, slices_, t_in, t_out, out);
      else
        depth_lattice(first_depth_, nominal_step_);
      break;
    case SamplingPattern::None: break;
  }
  // Lattices come out sorted; only several crossing lists need a sort.
  const bool sorted = !(sampling_.pattern == SamplingPattern::CellFace && sampling_.faces == CellFaces::All);
  if (with_ends) {
    if (out.empty() || out.front() > t_in) out.insert(out.begin(), t_in);
    if (out.back() < t_out) out.push_back(t_out);
  }
  if (!sorted) std::sort(out.begin(), out.end());
  // Crossings of two planes at one point (an edge or corner) are one sample: merge points
  // closer than a billionth of a voxel, so no zero-length interval is composited.
  const double tolerance = 1e-9 * unit_;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (kept == 0 || out[i] - out[kept - 1] > tolerance) out[kept++] = out[i];
  out.resize(kept);
}

}  // namespace dvrdiff::raycast
