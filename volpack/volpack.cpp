#include "volpack/volpack.hpp"

#include <volpack.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/camera.hpp"
#include "pipeline/classify.hpp"
#include "base/error.hpp"

namespace dvrdiff::volpack {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct ContextDeleter {
  void operator()(vpContext* c) const noexcept { vpDestroyContext(c); }
};

void check(vpContext* vpc, vpResult rc, const char* what) {
  if (rc == VP_OK) return;
  std::string message = "VolPack ";
  message += what;
  message += " failed: ";
  message += vpGetErrorString(vpGetError(vpc));
  throw Error(ErrorKind::Input, message);
}

void refuse(const std::string& key, const std::string& value, const std::string& expected) {
  std::string message = key;
  message += ": ";
  message += value;
  message += " (expected ";
  message += expected;
  message += " for algorithm.engine volpack)";
  throw Error(ErrorKind::Spec, message);
}

void check_spec(const Spec& spec, const Volume& volume) {
  check_engine_rules(spec, Engine::Volpack);  // specs/spec.hpp: the rules on the spec alone, as validate() applies them
  check_volume_rules(spec, volume);
  if (volume.grid() != GridKind::Regular)
    refuse("scene.volume", "a rectilinear grid", "a regular grid");
  const ValueRange r = volume.range();
  if (!(r.min >= 0.0f && r.max <= 255.0f))
    refuse("scene.volume", "values " + std::to_string(r.min) + " .. " + std::to_string(r.max),
           "8-bit values in 0 .. 255");
  if (volume.storage_type() == ScalarType::F32)
    for (std::int64_t n = 0; n < volume.sample_count(); ++n)
      if (const float v = volume.value(std::size_t(n)); v != std::nearbyint(v))
        refuse("scene.volume", "the non-integer value " + std::to_string(v), "integer values 0 .. 255");
}

// Row-major 4x4 product.
using Mat4 = std::array<std::array<double, 4>, 4>;
Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

// VolPack's object coordinates put voxel (i, j, k) at ((i, j, k) - n/2) / max(n) (n/2, not
// (n - 1)/2); its eye space has the viewer on +z looking down -z, and vpWindow(-w/2, w/2,
// -1/2, 1/2) maps eye space onto the image, pixel column c at x = -w/2 + c w / W (no half
// pixel). The model matrix below takes object coordinates to that eye space so that VolPack's
// pixel centres land on ours: world position, then the camera's right / up / -forward
// frame, in units of the image height, shifted by half a pixel.
Mat4 model_matrix(const Spec& spec, const Volume& volume, const Camera& camera) {
  const Dims& n = volume.dims();
  const double max_n = double(std::max({n[0], n[1], n[2]}));
  Mat4 object_to_world{};
  for (int a = 0; a < 3; ++a) {
    object_to_world[a][a] = volume.spacing()[a] * max_n;
    object_to_world[a][3] = volume.origin()[a] + volume.spacing()[a] * double(n[a] / 2);
  }
  object_to_world[3][3] = 1;
  // The image height in world units: twice the camera's half height.
  const Box box = grid_box(volume);
  const Ray top = camera.ray(0.5 * spec.image.width, 0.0);
  const Ray bottom = camera.ray(0.5 * spec.image.width, double(spec.image.height));
  double height = 0;
  for (int a = 0; a < 3; ++a) height += (top.origin[a] - bottom.origin[a]) * camera.up()[a];
  const Vec3d& e = camera.eye();
  const Vec3d c{0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]), 0.5 * (box.lo[2] + box.hi[2])};
  const Vec3d axes[3] = {camera.right(), camera.up(),
                         {-camera.forward()[0], -camera.forward()[1], -camera.forward()[2]}};
  Mat4 world_to_eye{};
  for (int r = 0; r < 3; ++r) {
    // x and y relative to the eye (the image centre); z relative to the volume centre.
    const Vec3d& from = r < 2 ? e : c;
    double shift = 0;
    for (int a = 0; a < 3; ++a) {
      world_to_eye[r][a] = axes[r][a] / height;
      shift -= axes[r][a] * from[a] / height;
    }
    world_to_eye[r][3] = shift;
  }
  world_to_eye[3][3] = 1;
  // VolPack samples pixel c at -w/2 + c w/W; ours are at -w/2 + (c + 1/2) w/W.
  world_to_eye[0][3] -= 0.5 / double(spec.image.height);
  world_to_eye[1][3] -= 0.5 / double(spec.image.height);
  return multiply(world_to_eye, object_to_world);
}

}  // namespace

Frame render(const Spec& spec, const Volume& volume, Mode mode) {
  check_spec(spec, volume);
  const auto setup_start = Clock::now();
  const Dims& n = volume.dims();
  const int w = spec.image.width, h = spec.image.height;
  std::unique_ptr<vpContext, ContextDeleter> context(vpCreateContext());
  if (!context) throw Error(ErrorKind::Internal, "VolPack: vpCreateContext failed");
  vpContext* vpc = context.get();
  check(vpc, vpSetVolumeSize(vpc, int(n[0]), int(n[1]), int(n[2])), "vpSetVolumeSize");

  // One 16-bit field, the value: the classifier's parameter and the shader's colour index.
  const std::size_t count = std::size_t(volume.sample_count());
  // vpClassifyVolume reads a few bytes past the last voxel (seen under AddressSanitizer):
  // the buffer has a zeroed scanline of slack that VolPack is not told about.
  std::vector<unsigned short> voxels(count + std::size_t(n[0]) + 8, 0);
  for (std::size_t i = 0; i < count; ++i) voxels[i] = static_cast<unsigned short>(volume.value(i));
  check(vpc, vpSetVoxelSize(vpc, 2, 1, 1, 1), "vpSetVoxelSize");
  check(vpc, vpSetVoxelField(vpc, 0, 2, 0, 255), "vpSetVoxelField");
  check(vpc, vpSetRawVoxels(vpc, voxels.data(), int(count * 2), 2, int(n[0] * 2), int(n[0] * n[1] * 2)),
        "vpSetRawVoxels");

  // Tables by value: opacity, and the unassociated colour scaled to VolPack's 0..255.
  const Classifier classifier(spec);
  std::vector<float> opacity(256), color(256 * 3);
  for (int v = 0; v < 256; ++v) {
    const Material m = classifier.classify(double(v), 0.0);
    opacity[std::size_t(v)] = std::clamp(m.a, 0.0f, 1.0f);
    const float k = classifier.output_associated() ? (m.a > 0 ? 1.0f / m.a : 0.0f) : 1.0f;
    color[std::size_t(v) * 3 + 0] = std::clamp(m.r * k, 0.0f, 1.0f) * 255.0f;
    color[std::size_t(v) * 3 + 1] = std::clamp(m.g * k, 0.0f, 1.0f) * 255.0f;
    color[std::size_t(v) * 3 + 2] = std::clamp(m.b * k, 0.0f, 1.0f) * 255.0f;
  }
  check(vpc, vpSetClassifierTable(vpc, 0, 0, opacity.data(), int(opacity.size() * sizeof(float))),
        "vpSetClassifierTable");
  check(vpc, vpSetd(vpc, VP_MIN_VOXEL_OPACITY, 0.0), "vpSetd(VP_MIN_VOXEL_OPACITY)");
  check(vpc, vpSetLookupShader(vpc, 3, 1, 0, color.data(), int(color.size() * sizeof(float)), 0, nullptr, 0),
        "vpSetLookupShader");
  if (mode == Mode::Classified) check(vpc, vpClassifyVolume(vpc), "vpClassifyVolume");

  const Camera camera(spec.view, grid_box(volume), w, h);
  const Mat4 m = model_matrix(spec, volume, camera);
  vpMatrix4 model;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) model[i][j] = m[std::size_t(i)][std::size_t(j)];
  check(vpc, vpCurrentMatrix(vpc, VP_PROJECT), "vpCurrentMatrix");
  check(vpc, vpIdentityMatrix(vpc), "vpIdentityMatrix");
  const double half_w = 0.5 * double(w) / double(h);
  check(vpc, vpWindow(vpc, VP_PARALLEL, -half_w, half_w, -0.5, 0.5, -1e3, 1e3), "vpWindow");
  check(vpc, vpCurrentMatrix(vpc, VP_MODEL), "vpCurrentMatrix");
  check(vpc, vpSetMatrix(vpc, model), "vpSetMatrix");

  std::vector<unsigned char> pixels(std::size_t(w) * std::size_t(h) * 4);
  check(vpc, vpSetImage(vpc, pixels.data(), w, h, w * 4, VP_RGBA), "vpSetImage");
  check(vpc, vpSetd(vpc, VP_MAX_RAY_OPACITY, spec.reconstruction.termination), "vpSetd(VP_MAX_RAY_OPACITY)");

  Frame frame;
  frame.stats.threads = 1;
  frame.stats.setup_ms = ms_since(setup_start);
  const auto start = Clock::now();
  check(vpc, mode == Mode::Classified ? vpRenderClassifiedVolume(vpc) : vpRenderRawVolume(vpc),
        mode == Mode::Classified ? "vpRenderClassifiedVolume" : "vpRenderRawVolume");
  frame.stats.render_ms = ms_since(start);
  frame.stats.rays = std::uint64_t(w) * std::uint64_t(h);

  frame.image = Image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = &pixels[(std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)) * 4];
      frame.image.at(x, y) = {p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f, p[3] / 255.0f};
    }
  return frame;
}

}  // namespace dvrdiff::volpack
