// The scenes and engine variants the frame benchmarks share: Debian's brainsmall with the
// ray caster benchmark's opacity function and the peers' views, Marschner-Lobb volumes of
// any size, and one table of engines (ray caster REG / CF, Gaussian splatting every splat /
// sheet buffers, coherent projection, VolPack raw / classified), so that every benchmark
// renders exactly the same spec for the same name.
#pragma once

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "specs/presets.hpp"
#include "specs/spec.hpp"
#include "data/generators.hpp"
#include "data/volume_file.hpp"

namespace dvrdiff::bench {

inline constexpr const char* kBrain = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";

// brainsmall (128 x 128 x 84, u8), read once; null when libvolpack1-dev is not installed.
inline const Volume* brain() {
  static const Volume* v = [] {
    if (!std::filesystem::exists(kBrain)) return static_cast<Volume*>(nullptr);
    FileParams file;
    file.path = kBrain;
    return new Volume(data::read_volume(file));
  }();
  return v;
}

// Marschner-Lobb (fm 6, alpha 0.25, node lattice) of n^3 samples, built once per size.
inline const Volume& marschner_lobb(int n) {
  static std::map<int, std::unique_ptr<Volume>> cache;
  auto& v = cache[n];
  if (!v) v = std::make_unique<Volume>(data::marschner_lobb(n));
  return *v;
}

enum class EngineVariant { RaycastReg, RaycastCf, SplatEvery, SplatSheets, CoherentProjection, VolpackRaw, VolpackClassified };
inline constexpr const char* kVariantNames[] = {"raycast REG",           "raycast CF",
                                                "Gaussian, every splat", "Gaussian, sheet buffers",
                                                "coherent projection",   "VolPack raw",
                                                "VolPack classified"};
inline const char* name_of(EngineVariant v) { return kVariantNames[int(v)]; }

// The spec of a variant: its preset (levoy for the ray caster and VolPack, splatting,
// coherent-projection), unlit, white, front-to-back with termination 0.95 where the preset
// composites front to back, back to front (termination 1) for coherent projection.
inline Spec variant_spec(EngineVariant v) {
  const char* preset = v == EngineVariant::SplatEvery || v == EngineVariant::SplatSheets ? "splatting"
                       : v == EngineVariant::CoherentProjection                          ? "coherent-projection"
                                                                                         : "levoy";
  Spec s = preset_spec(preset);
  s.classification.surface.type = SurfaceType::None;
  s.reconstruction.termination =
      s.color_lighting.direction == CompositingDirection::FrontToBack ? 0.95 : 1.0;
  if (v == EngineVariant::RaycastCf) s.reconstruction.sampling.pattern = SamplingPattern::CellFace;
  if (v == EngineVariant::SplatSheets) s.reconstruction.footprint.sheet_buffer = true;
  if (v == EngineVariant::VolpackRaw || v == EngineVariant::VolpackClassified) {
    s.algorithm.engine = Engine::Volpack;
    s.algorithm.volpack_mode = v == EngineVariant::VolpackRaw ? VolpackMode::Raw : VolpackMode::Classified;
  }
  return s;
}

// A piecewise-linear opacity function and white colour; AS specs get the associated colour
// (white times opacity).
inline void set_transfer(Spec& s, const std::vector<std::array<double, 2>>& opacity) {
  s.classification.opacity = opacity;
  s.classification.color = {{opacity.front()[0], 1, 1, 1}};
  if (s.classification.color_domain == ColorDomain::Associative) {
    s.classification.color.clear();
    for (const auto& p : opacity) s.classification.color.push_back({p[0], p[1], p[1], p[1]});
  }
}

// brainsmall: VolPack's example opacity function (0:0, 40:0, 100:0.05, 255:0.2), the peers'
// window of the longest axis, "oblique" = rx 20, ry 30.
inline Spec brain_spec(Spec s, int size, bool oblique) {
  set_transfer(s, {{0, 0}, {40, 0}, {100, 0.05}, {255, 0.2}});
  s.image.width = s.image.height = size;
  s.view.parallel_extent = 128.0 / 127.0;
  if (oblique) {
    s.view.eye = {0.5 - 2.0 * 0.469846, 0.5 + 2.0 * 0.342020, 0.5 + 2.0 * 0.813798};
    s.view.up = {0.171010, 0.939693, -0.296198};
  }
  validate(s);
  return s;
}

// Marschner-Lobb (values in [0, 1]): empty below 0.7 (about a third of the samples are
// not), opacity rising to 0.1 per voxel length at 1; the front view of the whole cube.
inline Spec ml_spec(Spec s, int size) {
  set_transfer(s, {{0, 0}, {0.7, 0}, {1, 0.1}});
  s.image.width = s.image.height = size;
  validate(s);
  return s;
}

inline void add_context() {
  benchmark::AddCustomContext("hardware_threads", std::to_string(std::thread::hardware_concurrency()));
}

}  // namespace dvrdiff::bench
