// Specs the engine tests start from: a preset at a given image size, and the ray caster's
// CF reference an object-order spec is checked against.
#pragma once

#include "specs/presets.hpp"
#include "specs/spec.hpp"

namespace dvrdiff::test {

// The preset `name` rendering a width x height image (height = width when left out).
inline Spec preset_at(const char* name, int width, int height = 0) {
  Spec s = preset_spec(name);
  s.image.width = width;
  s.image.height = height > 0 ? height : width;
  return s;
}

// The exact reference of an object-order spec: the same scene and classification, ray cast
// with a sample at every cell-face crossing and the opacity accumulated in double.
inline Spec cell_face_reference(const Spec& object_order) {
  Spec s = object_order;
  s.algorithm.engine = Engine::Raycast;
  s.algorithm.preset.clear();
  s.reconstruction.footprint = {};
  s.reconstruction.sampling = {};
  s.reconstruction.sampling.pattern = SamplingPattern::CellFace;
  s.color_lighting.opacity_precision = OpacityPrecision::Float64;
  return s;
}

}  // namespace dvrdiff::test
