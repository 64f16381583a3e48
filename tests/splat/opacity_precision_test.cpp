// The object-order engine accumulates at the spec's opacity precision, in the arithmetic the
// ray caster uses for it (pipeline/composite.hpp, FrontToBack<T, Quantize>): float32 in
// float, float64 in double, uint8 in float with the opacity rounded to 8 bits after each
// step. The independent check is the core's own compositor run over the frame's records: a
// record holds its contribution rounded to float, which is exactly what the float32 and uint8
// arithmetic composites, so for those the records reproduce every pixel and every record's
// accumulated opacity bit for bit; for float64 they agree to float rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "data/generators.hpp"
#include "pipeline/composite.hpp"
#include "specs/presets.hpp"
#include "splat/splat.hpp"

namespace dvrdiff::splat {
namespace {

Spec scene(const std::string& preset, OpacityPrecision precision, CompositingDirection direction) {
  Spec s = preset_spec(preset);
  s.image.width = s.image.height = 20;
  s.view.eye = {1.3, 0.9, 2.4};
  s.classification.color_domain = ColorDomain::NonAssociative;
  s.classification.opacity = {{0, 0}, {0.4, 0}, {1, 0.5}};
  s.classification.color = {{0, 1, 0.5, 0.2}, {1, 0.2, 0.6, 1}};
  s.color_lighting.opacity_precision = precision;
  s.color_lighting.direction = direction;
  s.reconstruction.termination = 1.0;  // every contribution is composited and recorded
  return s;
}

struct Replay {
  Rgba pixel;
  std::vector<float> accumulated;  // after each record, front to back
};

// The records composited by the core: front to back with FrontToBack<T, Q>, or, for BF, from
// the back, C = c + (1 - a_c) C (raycast/raycaster.cpp's BF), with the accumulated opacity
// of each record taken front to back.
template <class T, bool Q>
Replay replay(std::span<const SampleRecord> records, CompositingDirection direction) {
  Replay out;
  FrontToBack<T, Q> acc;
  for (const SampleRecord& r : records) {
    acc.add(Contribution{r.r, r.g, r.b, r.alpha, r.alpha_raw});
    out.accumulated.push_back(float(acc.a));
  }
  if (direction == CompositingDirection::FrontToBack) {
    out.pixel = {float(acc.r), float(acc.g), float(acc.b), float(acc.a)};
    return out;
  }
  T cr = 0, cg = 0, cb = 0, ca = 0;
  for (auto it = records.rbegin(); it != records.rend(); ++it) {
    const T w = T(1) - T(it->alpha);
    cr = T(it->r) + w * cr, cg = T(it->g) + w * cg, cb = T(it->b) + w * cb;
    ca = T(it->alpha) + w * ca;
    if constexpr (Q) ca = std::nearbyint(ca * T(255)) / T(255);
  }
  out.pixel = {float(cr), float(cg), float(cb), float(ca)};
  return out;
}

Replay replay(std::span<const SampleRecord> records, OpacityPrecision precision, CompositingDirection direction) {
  switch (precision) {
    case OpacityPrecision::Float32: return replay<float, false>(records, direction);
    case OpacityPrecision::Float64: return replay<double, false>(records, direction);
    case OpacityPrecision::Uint8: return replay<float, true>(records, direction);
  }
  return {};
}

const char* name(OpacityPrecision p) {
  return p == OpacityPrecision::Float32 ? "float32" : p == OpacityPrecision::Float64 ? "float64" : "uint8";
}

TEST(SplatOpacityPrecision, TheCoresCompositorOverTheRecordsGivesEveryPixel) {
  const Volume v = data::marschner_lobb(17);
  for (const char* preset : {"splatting", "coherent-projection"})
    for (CompositingDirection direction : {CompositingDirection::FrontToBack, CompositingDirection::BackToFront})
      for (OpacityPrecision precision : {OpacityPrecision::Float32, OpacityPrecision::Float64, OpacityPrecision::Uint8}) {
        const Spec s = scene(preset, precision, direction);
        RenderOptions options;
        options.records = true;
        const Frame f = render(s, v, options);
        const std::string what = std::string(preset) + " " + name(precision) +
                                 (direction == CompositingDirection::FrontToBack ? " FB" : " BF");
        ASSERT_TRUE(f.records) << what;
        const bool exact = precision != OpacityPrecision::Float64;
        std::size_t with_records = 0;
        double worst = 0;
        for (std::size_t p = 0; p < f.image.pixels().size(); ++p) {
          const auto records = f.records->pixel(p);
          if (records.empty()) continue;
          ++with_records;
          const Replay r = replay(records, precision, direction);
          const Rgba got = f.image.pixels()[p];
          for (std::size_t k = 0; k < records.size(); ++k) {
            if (exact) {
              ASSERT_EQ(records[k].accumulated_alpha, r.accumulated[k]) << what << " pixel " << p << " record " << k;
            } else {
              worst = std::max(worst, double(std::fabs(records[k].accumulated_alpha - r.accumulated[k])));
            }
          }
          const float channels[4][2] = {{got.r, r.pixel.r}, {got.g, r.pixel.g}, {got.b, r.pixel.b}, {got.a, r.pixel.a}};
          for (const auto& c : channels) {
            if (exact) {
              ASSERT_EQ(c[0], c[1]) << what << " pixel " << p;
            } else {
              worst = std::max(worst, double(std::fabs(c[0] - c[1])));
            }
          }
          if (precision == OpacityPrecision::Uint8) {
            // Every opacity is k / 255, as the quantization leaves it.
            const double k = std::nearbyint(double(got.a) * 255.0);
            EXPECT_EQ(got.a, float(k) / 255.0f) << what << " pixel " << p;
          }
        }
        EXPECT_GT(with_records, 50u) << what;
        // float64: the records hold the contributions rounded to float, about 6e-8 each.
        EXPECT_LT(worst, 1e-6) << what;
      }
}

// The precisions are read: float32 and float64 differ in the last bits, uint8 by up to the
// rounding of 8 bits, and the kernel name says which ran.
TEST(SplatOpacityPrecision, EachPrecisionGivesItsOwnImage) {
  const Volume v = data::marschner_lobb(17);
  for (const char* preset : {"splatting", "coherent-projection"}) {
    std::vector<Frame> frames;
    for (OpacityPrecision precision : {OpacityPrecision::Float32, OpacityPrecision::Float64, OpacityPrecision::Uint8})
      frames.push_back(render(scene(preset, precision, CompositingDirection::FrontToBack), v, {}));
    double f32_f64 = 0, u8_f64 = 0;
    for (std::size_t p = 0; p < frames[0].image.pixels().size(); ++p) {
      const float a32 = frames[0].image.pixels()[p].a, a64 = frames[1].image.pixels()[p].a,
                  a8 = frames[2].image.pixels()[p].a;
      f32_f64 = std::max(f32_f64, double(std::fabs(a32 - a64)));
      u8_f64 = std::max(u8_f64, double(std::fabs(a8 - a64)));
    }
    EXPECT_GT(f32_f64, 0.0) << preset;
    EXPECT_LT(f32_f64, 1e-5) << preset;
    EXPECT_GT(u8_f64, 1e-3) << preset;
    EXPECT_LT(u8_f64, 0.1) << preset;
    if (std::string(preset) == "splatting") {
      EXPECT_NE(frames[0].stats.kernel.find("/over_float32"), std::string::npos) << frames[0].stats.kernel;
      EXPECT_NE(frames[1].stats.kernel.find("/over_float64"), std::string::npos) << frames[1].stats.kernel;
      EXPECT_NE(frames[2].stats.kernel.find("/over_uint8"), std::string::npos) << frames[2].stats.kernel;
    }
  }
}

}  // namespace
}  // namespace dvrdiff::splat
