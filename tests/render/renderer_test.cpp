// Renderer: what it keeps between frames is rebuilt exactly when a spec change invalidates
// it, and every frame is bit-identical to a render without anything kept.
#include <gtest/gtest.h>

#include <cstring>

#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "render/render.hpp"
#include "render/renderer.hpp"

namespace dvrdiff {
namespace {

bool same_bits(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Rgba)) == 0;
}

// levoy (COLOR, ISO surface: gradients at grid points) over Marschner-Lobb with the low
// half of its range transparent, so that there are empty macrocells.
Spec sparse_levoy(int size) {
  Spec s = preset_spec("levoy");
  s.image.width = s.image.height = size;
  s.classification.opacity = {{0, 0}, {0.55, 0}, {1, 0.6}};
  s.classification.color = {{0, 0, 0, 0}, {0.55, 0, 0, 0}, {0.56, 1, 0.5, 0}, {1, 1, 1, 1}};
  s.classification.surface.contours = {{0.7, 1.0, 0.8}};
  return s;
}

// Renders through the renderer and without it, checks that the two frames agree bit for
// bit, and returns the counters' change.
Renderer::Counters frame(Renderer& r, const Spec& s, const Volume& v) {
  const Renderer::Counters before = r.counters();
  RenderOptions o;
  o.records = true;
  const Frame kept = r.render(s, v, o);
  const Frame fresh = render(s, v, o);
  EXPECT_TRUE(same_bits(kept.image, fresh.image)) << dump_spec(s);
  EXPECT_TRUE(bitwise_equal(*kept.records, *fresh.records)) << dump_spec(s);
  EXPECT_EQ(kept.stats.samples, fresh.stats.samples);
  EXPECT_EQ(kept.stats.samples_skipped, fresh.stats.samples_skipped);
  const Renderer::Counters after = r.counters();
  Renderer::Counters d;
  d.voxels_built = after.voxels_built - before.voxels_built;
  d.voxels_reused = after.voxels_reused - before.voxels_reused;
  d.macrocells_built = after.macrocells_built - before.macrocells_built;
  d.macrocells_reused = after.macrocells_reused - before.macrocells_reused;
  d.scenes_built = after.scenes_built - before.scenes_built;
  d.scenes_reused = after.scenes_reused - before.scenes_reused;
  // A frame that reused its classified grid points classified none.
  if (d.voxels_reused) {
    EXPECT_EQ(kept.stats.voxels_classified, 0u);
  }
  if (d.voxels_built) {
    EXPECT_EQ(kept.stats.voxels_classified, std::uint64_t(v.sample_count()));
  }
  return d;
}

// What was built (b) and reused (u) for the voxels, the macrocells and the scene.
void expect(const Renderer::Counters& d, int vb, int vu, int mb, int mu, int sb, int su, const char* what) {
  EXPECT_EQ(d.voxels_built, std::uint64_t(vb)) << what;
  EXPECT_EQ(d.voxels_reused, std::uint64_t(vu)) << what;
  EXPECT_EQ(d.macrocells_built, std::uint64_t(mb)) << what;
  EXPECT_EQ(d.macrocells_reused, std::uint64_t(mu)) << what;
  EXPECT_EQ(d.scenes_built, std::uint64_t(sb)) << what;
  EXPECT_EQ(d.scenes_reused, std::uint64_t(su)) << what;
}

TEST(Renderer, RebuildsExactlyWhatASpecChangeInvalidates) {
  const Volume v = data::marschner_lobb(33);
  Renderer r;
  Spec s = sparse_levoy(24);
  expect(frame(r, s, v), 1, 0, 1, 0, 1, 0, "first frame: everything built");
  s.view.eye = {2.0, 1.2, 2.1};
  expect(frame(r, s, v), 0, 1, 0, 1, 0, 1, "another view: everything reused");
  s.image.width = 20;
  s.reconstruction.termination = 0.9;
  s.reconstruction.sampling.step = 0.5;
  expect(frame(r, s, v), 0, 1, 0, 1, 0, 1, "image, termination, step: everything reused");
  // Compositing items that decide whether zero-opacity colour counts for the bounds (Eq. 3
  // DISC adds the colour of transparent points): the classification stays, the occupancy
  // is made again when that changes, or the AS frames would lose the colour of the air.
  const auto colour = s.classification.color;
  s.classification.color = {{0, 0.3, 0.2, 0.1}, {0.55, 0.3, 0.2, 0.1}, {0.56, 1, 0.5, 0}, {1, 1, 1, 1}};
  frame(r, s, v);
  for (const CompositingEquation e : {CompositingEquation::Associated, CompositingEquation::NonAssociated,
                                      CompositingEquation::Associated}) {
    s.color_lighting.equation = e;
    const Renderer::Counters d = frame(r, s, v);
    EXPECT_EQ(d.voxels_reused, 1u);
    EXPECT_EQ(d.macrocells_reused, 1u);
  }
  s.color_lighting.equation = CompositingEquation::NonAssociated;
  s.classification.color = colour;
  frame(r, s, v);
  s.classification.opacity = {{0, 0}, {0.55, 0}, {1, 0.4}};
  expect(frame(r, s, v), 1, 0, 0, 1, 0, 1, "another opacity, the same empty range: the scene stays");
  s.classification.opacity = {{0, 0}, {0.75, 0}, {1, 0.4}};
  s.classification.color = {{0, 0, 0, 0}, {0.75, 0, 0, 0}, {0.76, 1, 0.5, 0}, {1, 1, 1, 1}};
  expect(frame(r, s, v), 1, 0, 0, 1, 1, 0, "a wider empty range: a new scene");
  s.reconstruction.macrocell_size = 4;
  expect(frame(r, s, v), 0, 1, 1, 0, 1, 0, "another macrocell size: new ranges and scene");
  s.reconstruction.interpolation = {};
  s.reconstruction.interpolation.kind = FilterKind::CatmullRom;
  expect(frame(r, s, v), 1, 0, 1, 0, 1, 0, "another filter: gradients, support, scene");
  s.color_lighting.lighting.model = LightingModel::Phong;
  expect(frame(r, s, v), 1, 0, 0, 1, 0, 1, "lighting on");
  s.view.eye = {0.5, 0.5, 2.5};
  expect(frame(r, s, v), 1, 0, 0, 1, 0, 1, "shaded colours depend on the view");
  const Volume other = data::marschner_lobb(29);
  expect(frame(r, s, other), 1, 0, 1, 0, 1, 0, "another volume: everything built");
  expect(frame(r, s, v), 1, 0, 1, 0, 1, 0, "and back");
}

// 8-bit data without gradients classifies through the value table; its codes depend on the
// volume alone.
TEST(Renderer, ValueTableFramesMatchFreshOnes) {
  const Volume f = data::marschner_lobb(33);
  std::vector<float> values = f.float_values();
  for (float& x : values) x = std::round(x * 255.0f);
  const Volume v(f.dims(), std::move(values), f.spacing(), f.origin(), ScalarType::U8);
  Renderer r;
  Spec s = sparse_levoy(24);
  s.classification.surface.type = SurfaceType::None;
  for (auto& p : s.classification.opacity) p[0] *= 255;
  for (auto& p : s.classification.color) p[0] *= 255;
  expect(frame(r, s, v), 1, 0, 1, 0, 1, 0, "first frame");
  s.view.eye = {2.0, 1.2, 2.1};
  expect(frame(r, s, v), 0, 1, 0, 1, 0, 1, "another view");
  s.classification.opacity.back()[1] = 0.3;
  expect(frame(r, s, v), 1, 0, 0, 1, 0, 1, "another opacity");
}

TEST(Renderer, BuildsTheSpecsVolumeOnlyWhenItChanges) {
  Renderer r;
  Spec s = load_spec("levoy", {"image.width=16", "image.height=16"});
  const Frame a = r.render(s);
  s.view.eye = {2.0, 1.2, 2.1};
  const Frame b = r.render(s);
  EXPECT_EQ(r.counters().volumes_built, 1u);
  EXPECT_EQ(r.counters().volumes_reused, 1u);
  EXPECT_TRUE(same_bits(b.image, render(s).image));
  s.scene.volume = load_spec("levoy", {"scene.volume.n=4"}).scene.volume;
  const Frame c = r.render(s);
  EXPECT_EQ(r.counters().volumes_built, 2u);
  EXPECT_TRUE(same_bits(c.image, render(s).image));
  // Engines that keep nothing render as render() does.
  const Spec splat = load_spec("splatting", {"image.width=16", "image.height=16"});
  EXPECT_TRUE(same_bits(r.render(splat).image, render(splat).image));
}

}  // namespace
}  // namespace dvrdiff
