#include "pipeline/shading.hpp"

namespace dvrdiff {
namespace {

Vec3f normalized(double x, double y, double z) {
  const double n = std::sqrt(x * x + y * y + z * z);
  return n > 0 ? Vec3f{float(x / n), float(y / n), float(z / n)} : Vec3f{0, 0, 0};
}

}  // namespace

double zero_gradient_floor(const Volume& volume) noexcept {
  return zero_gradient_floor(volume.range(), volume.geometry());
}

double zero_gradient_floor(ValueRange r, const GridGeometry& volume) noexcept {
  const std::array<double, 3>& s = volume.spacing;
  double h = std::min({s[0], s[1], s[2]});
  if (volume.grid == GridKind::Rectilinear)
    for (int a = 0; a < 3; ++a) {
      const std::vector<double>& c = volume.coords[std::size_t(a)];
      for (std::size_t i = 1; i < c.size(); ++i) h = std::min(h, c[i] - c[i - 1]);
    }
  const double range = double(r.max) - double(r.min);
  return range > 0 && h > 0 ? kZeroGradientRelative * range / h : 0.0;
}

Shader::Shader(const Spec& spec, const std::array<double, 3>& view_direction, double gradient_floor)
    : gradient_floor_(gradient_floor) {
  const LightingSpec& l = spec.color_lighting.lighting;
  enabled_ = l.model == LightingModel::Phong;
  ka_ = l.ambient;
  kd_ = l.diffuse;
  ks_ = l.specular;
  n_ = l.shininess;
  k1_ = l.depth_cue[0];
  k2_ = l.depth_cue[1];
  two_sided_ = l.two_sided;
  const Vec3f toward_viewer = normalized(-view_direction[0], -view_direction[1], -view_direction[2]);
  for (const Light& light : spec.scene.lights) {
    Vec3f d = light.direction ? normalized((*light.direction)[0], (*light.direction)[1],
                                           (*light.direction)[2])
                              : toward_viewer;
    lights_.push_back({d, {float(light.color[0]), float(light.color[1]), float(light.color[2])}});
    halfway_.push_back(normalized(double(d[0]) + toward_viewer[0], double(d[1]) + toward_viewer[1],
                                  double(d[2]) + toward_viewer[2]));
  }
}

Material Shader::shade(const Material& m, bool associated, const Vec3f& g,
                       double depth) const noexcept {
  const double inv = associated ? (m.a > 0 ? 1.0 / m.a : 0.0) : 1.0;
  const double c[3] = {m.r * inv, m.g * inv, m.b * inv};
  double out[3] = {c[0] * ka_, c[1] * ka_, c[2] * ka_};
  const double gn = std::sqrt(double(g[0]) * g[0] + double(g[1]) * g[1] + double(g[2]) * g[2]);
  if (gn > gradient_floor_) {
    const double nx = g[0] / gn, ny = g[1] / gn, nz = g[2] / gn;
    const double cue = 1.0 / (k1_ + k2_ * depth);
    for (std::size_t i = 0; i < lights_.size(); ++i) {
      const ShadingLight& light = lights_[i];
      double nl = nx * light.direction[0] + ny * light.direction[1] + nz * light.direction[2];
      double nh = nx * halfway_[i][0] + ny * halfway_[i][1] + nz * halfway_[i][2];
      if (two_sided_) {
        nl = std::fabs(nl);
        nh = std::fabs(nh);
      }
      const double diffuse = kd_ * std::fmax(nl, 0.0);
      const double specular = nh > 0 ? ks_ * std::pow(nh, n_) : 0.0;
      for (int k = 0; k < 3; ++k) out[k] += cue * (c[k] * diffuse + specular) * light.color[k];
    }
  }
  const double back = associated ? m.a : 1.0;
  return {float(out[0] * back), float(out[1] * back), float(out[2] * back), m.a};
}

}  // namespace dvrdiff
