// Bit-identical images and sample records for 1, 2 and 3 threads, for every preset and for
// variants of both engines (perspective, supersampling, early termination, both compositing
// directions), on the default checkerboard and on an oblique Marschner-Lobb view. The image
// is 40 x 24: six 16 x 16 tiles, which 2 and 3 threads split differently.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "tests/support/process.hpp"
#include "tests/stability/stability_util.hpp"

namespace dvrdiff::stability {
namespace {

struct Case {
  std::string name;
  Spec spec;
  bool records = true;  // supersampled specs keep no records (a record belongs to one ray)
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& info : preset_infos()) out.push_back({std::string(info.name), preset_spec(info.name)});
  Spec s = preset_spec("levoy");
  s.view.projection = Projection::Perspective;
  s.image.supersampling = 2;
  s.reconstruction.termination = 0.9;
  out.push_back({"raycast perspective ss2 termination", s, false});
  s = preset_spec("voltx");
  s.color_lighting.direction = CompositingDirection::BackToFront;
  s.color_lighting.lighting.model = LightingModel::Phong;
  out.push_back({"raycast BF phong", s});
  s = preset_spec("coherent-projection");
  s.view.projection = Projection::Perspective;
  s.color_lighting.direction = CompositingDirection::FrontToBack;
  s.reconstruction.termination = 0.6;
  out.push_back({"cell projection perspective FB termination", s});
  s = preset_spec("splatting");
  s.reconstruction.termination = 0.5;
  s.reconstruction.footprint.radius = 3;
  out.push_back({"splatting termination radius 3", s});
  return out;
}

void expect_deterministic(const Case& c, const Volume& v, const std::string& scene) {
  RenderOptions options;
  options.records = c.records;
  options.threads = 1;
  const Frame one = render(c.spec, v, options);
  ASSERT_EQ(bool(one.records), c.records);
  // Colours may exceed 1: the presets' AS transfer functions emit more than they absorb.
  expect_bounded(one.image, c.name + " " + scene, 1e3);
  for (int threads : {2, 3}) {
    options.threads = threads;
    const Frame many = render(c.spec, v, options);
    EXPECT_TRUE(same_bits(one.image, many.image)) << c.name << " " << scene << ", " << threads << " threads";
    if (c.records) {
      EXPECT_TRUE(bitwise_equal(*one.records, *many.records))
          << c.name << " " << scene << ", " << threads << " threads";
    }
    EXPECT_EQ(one.stats.samples, many.stats.samples) << c.name;
    EXPECT_EQ(one.stats.records, many.stats.records) << c.name;
  }
}

TEST(Determinism, EveryPresetAndBothEnginesForOneTwoAndThreeThreads) {
  // TBB would cap the workers at the core count: allow 3 threads on smaller machines too.
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, 4);
  const Volume checkerboard = data::checkerboard(3, 1, 0, 255);
  const Volume ml = data::marschner_lobb(17);
  for (Case c : cases()) {
    c.spec.image.width = 40;
    c.spec.image.height = 24;
    expect_deterministic(c, checkerboard, "checkerboard");
    Case oblique = c;
    oblique.spec.view.eye = {1.4, 1.1, 2.3};
    oblique.spec.view.up = {0.1, 1, 0};
    // Marschner-Lobb lies in [0, 1]: move the presets' 0..255 items there.
    for (auto& p : oblique.spec.classification.opacity) p[0] /= 255;
    for (auto& p : oblique.spec.classification.color) p[0] /= 255;
    for (auto& p : oblique.spec.classification.gradient_scaling) p[0] /= 255;
    auto& surface = oblique.spec.classification.surface;
    surface.range = {surface.range[0] / 255, surface.range[1] / 255};
    for (auto& iso : surface.contours) iso.value /= 255;
    for (auto& b : surface.boundaries) b.value /= 255;
    expect_deterministic(oblique, ml, "Marschner-Lobb oblique");
  }
}

// `dvrdiff presets` lists exactly the presets this test renders.
TEST(Determinism, CoversEveryPresetTheCommandLists) {
  const auto r = test::run_command(std::string(DVRDIFF_CLI_PATH) + " presets --format json");
  ASSERT_EQ(r.code, 0);
  const Json listed = Json::parse(r.out);
  ASSERT_EQ(listed.size(), preset_infos().size());
  for (const auto& p : listed) {
    const std::string name = p.at("name").get<std::string>();
    bool found = false;
    for (const auto& info : preset_infos()) found = found || info.name == name;
    EXPECT_TRUE(found) << name;
  }
}

}  // namespace
}  // namespace dvrdiff::stability
