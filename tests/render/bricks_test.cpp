// Brick-parallel rendering (render/bricks.hpp): the bricks' shares, composited in visibility
// order, give the render of the whole volume: images within 1e-6 per channel, the same
// records (every sample the same bits; accumulated opacities within 1e-6), for every
// ray-casting preset and sampling pattern and any number of bricks; early termination's
// difference is bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "data/generators.hpp"
#include "render/bricks.hpp"
#include "render/render.hpp"
#include "specs/presets.hpp"

namespace dvrdiff {
namespace {

// Marschner-Lobb on 0..255 (the presets' transfer functions are for such data), 40 x 36 x
// 32 grid points so that bricks are uneven; the low half of its range is transparent
// (empty macrocells to skip).
Volume test_volume() {
  const Volume ml = crop(data::marschner_lobb(40), {0, 2, 4}, {40, 38, 36});
  std::vector<float> values = ml.float_values();
  for (float& x : values) x *= 255.0f;
  return Volume(ml.dims(), std::move(values), ml.spacing(), ml.origin());
}

Spec variant(const std::string& preset, int size = 48) {
  Spec s = preset_spec(preset);
  s.image.width = s.image.height = size;
  s.view.eye = {1.9, 1.2, 2.3};
  s.reconstruction.termination = 1.0;
  s.classification.opacity = {{0, 0}, {115, 0}, {255, 0.5}};
  return s;
}

struct Difference {
  double image = 0;        // largest per-channel difference (relative above 1)
  double accumulated = 0;  // largest difference of a record's accumulated opacity
  bool counts_equal = true;
  bool samples_equal = true;  // every record's other fields the same bits
};

Difference differ(const Frame& a, const Frame& b) {
  Difference d;
  for (std::size_t p = 0; p < a.image.pixel_count(); ++p) {
    const Rgba &x = a.image.pixels()[p], &y = b.image.pixels()[p];
    // Per channel, relative to values above 1 (opacity-weighted colours reach 5 here).
    auto off = [](double u, double v) { return std::abs(u - v) / std::max(1.0, std::abs(u)); };
    d.image = std::max({d.image, off(x.r, y.r), off(x.g, y.g), off(x.b, y.b), off(x.a, y.a)});
  }
  if (!a.records || !b.records) return d;
  for (std::size_t p = 0; p < a.records->pixel_count(); ++p) {
    const auto ra = a.records->pixel(p), rb = b.records->pixel(p);
    if (ra.size() != rb.size()) {
      d.counts_equal = false;
      continue;
    }
    for (std::size_t i = 0; i < ra.size(); ++i) {
      const SampleRecord &x = ra[i], &y = rb[i];
      SampleRecord same = y;
      same.accumulated_alpha = x.accumulated_alpha;
      if (std::memcmp(&x, &same, sizeof x) != 0) d.samples_equal = false;
      d.accumulated = std::max(d.accumulated, std::abs(double(x.accumulated_alpha) - y.accumulated_alpha));
    }
  }
  return d;
}

// Renders `spec` whole and as 2, 3, 5 and 8 bricks: images within 1e-6, the same records
// (every field the same bits but the accumulated opacity, within 1e-6), the same counters
// and the same loop. Returns the whole render.
Frame expect_bricks_give_the_whole(const Spec& spec, const Volume& v, const RenderOptions& o, const std::string& name) {
  const Frame whole = render(spec, v, o);
  EXPECT_GT(whole.stats.intervals_composited, 1000u) << name;
  for (int count : {2, 3, 5, 8}) {
    const std::string what = name + ", " + std::to_string(count) + " bricks" + (o.records ? "" : ", no records");
    const Frame parts = bricks::render_bricks(spec, v, count, o);
    const Difference d = differ(whole, parts);
    EXPECT_LE(d.image, 1e-6) << what;
    EXPECT_TRUE(d.counts_equal) << what;
    EXPECT_TRUE(d.samples_equal) << what;
    EXPECT_LE(d.accumulated, 1e-6) << what;
    EXPECT_EQ(parts.stats.intervals_composited, whole.stats.intervals_composited) << what;
    // The object-order engines take each cell or voxel once; a ray whose interval rule reads
    // both ends evaluates the first position in each brick behind another twice (it also
    // ends the interval that leaves the brick in front).
    if (spec.algorithm.engine == Engine::Splat) {
      EXPECT_EQ(parts.stats.samples, whole.stats.samples) << what;
    } else {
      EXPECT_GE(parts.stats.samples, whole.stats.samples) << what;
    }
    EXPECT_EQ(parts.stats.records, whole.stats.records) << what;
    EXPECT_EQ(parts.stats.kernel, whole.stats.kernel) << what;  // the whole render's loop
  }
  return whole;
}

TEST(Bricks, SplitPartitionsTheGridAndReadsInsideIt) {
  const Dims dims{40, 36, 32};
  for (int count : {1, 2, 3, 5, 8, 13}) {
    const bricks::Split s = bricks::split(dims, count, 4);
    ASSERT_EQ(s.bricks.size(), std::size_t(count));
    std::int64_t cells = 0;
    for (const bricks::Brick& b : s.bricks) {
      std::int64_t c = 1;
      for (int a = 0; a < 3; ++a) {
        EXPECT_LT(b.lo[a], b.hi[a]);
        EXPECT_EQ(b.read_lo[a], std::max<std::int64_t>(0, b.lo[a] - 4));
        EXPECT_EQ(b.read_hi[a], std::min<std::int64_t>(dims[a], b.hi[a] + 5));
        c *= b.hi[a] - b.lo[a];
      }
      cells += c;
    }
    EXPECT_EQ(cells, 39 * 35 * 31) << count << " bricks";
  }
  EXPECT_THROW(bricks::split({3, 2, 2}, 3, 1), Error);
}

TEST(Bricks, VisibilityOrderFollowsTheView) {
  const Volume v = test_volume();
  const bricks::Split s = bricks::split(v.dims(), 2, 1);  // cut on x, the longest axis
  ASSERT_EQ(s.nodes[0].axis, 0);
  Spec front = variant("levoy");
  front.view.eye = {2.5, 0.5, 0.5};  // looking down -x: the high brick is in front
  EXPECT_EQ(bricks::visibility_order(s, front, v.geometry()), (std::vector<int>{1, 0}));
  front.view.eye = {-1.5, 0.5, 0.5};
  EXPECT_EQ(bricks::visibility_order(s, front, v.geometry()), (std::vector<int>{0, 1}));
  front.view.projection = Projection::Perspective;
  front.view.eye = {0.2, 0.5, 2.5};  // the eye is on the low side of the cut
  EXPECT_EQ(bricks::visibility_order(s, front, v.geometry()), (std::vector<int>{0, 1}));
}

TEST(Bricks, SharesCompositeToTheWholeRender) {
  const Volume v = test_volume();
  std::vector<std::pair<std::string, Spec>> specs;
  for (const char* preset : {"levoy", "shear-warp", "voltx", "opacity-weighting"})
    specs.emplace_back(preset, variant(preset));
  {
    Spec s = variant("levoy");
    s.reconstruction.sampling.origin = RegularOrigin::Global;
    specs.emplace_back("REG on global planes", s);
    s.reconstruction.sampling.step = 0.7;
    s.reconstruction.sampling.jitter = 0.5;
    specs.emplace_back("REG 0.7 on global planes, jitter", s);
  }
  {
    Spec s = variant("levoy");
    s.reconstruction.sampling.step = 0.5;
    s.reconstruction.data_location = DataLocation::Voxel;
    specs.emplace_back("REG 0.5 from the entry, VOXEL", s);
  }
  {
    Spec s = variant("shear-warp");
    s.reconstruction.sampling.faces = CellFaces::All;
    s.color_lighting.direction = CompositingDirection::BackToFront;
    specs.emplace_back("CF all faces, back to front", s);
  }
  {
    Spec s = variant("voltx");
    s.reconstruction.sampling.orientation = SliceOrientation::Object;
    s.pipeline_order = PipelineOrder::Data;
    specs.emplace_back("VS object-aligned, DATA", s);
  }
  {
    Spec s = variant("voltx");
    s.view.projection = Projection::Perspective;
    s.optical_model = OpticalModel::Emission;
    specs.emplace_back("VS view-aligned, perspective, emission", s);
  }
  {
    Spec s = variant("opacity-weighting");
    s.color_lighting.opacity_precision = OpacityPrecision::Float64;
    s.view.eye = {0.5, 0.5, 2.5};  // straight on: positions on brick faces
    specs.emplace_back("front view, float64", s);
  }
  RenderOptions o;
  o.records = true;
  o.threads = 2;
  for (const auto& [name, spec] : specs) {
    const Frame whole = expect_bricks_give_the_whole(spec, v, o, name);
    // (levoy's loop, the bricks' too: the lattice walk)
    if (name == "levoy") {
      EXPECT_EQ(whole.stats.kernel.rfind("lattice/", 0), 0u) << whole.stats.kernel;
    }
  }
}

TEST(Bricks, RecordsStopAtTheirOpacityOverAllBricks) {
  const Volume v = test_volume();
  const Spec s = variant("shear-warp");
  RenderOptions o;
  o.records = true;
  o.records_alpha = 0.3;
  const Frame whole = render(s, v, o);
  const Frame parts = bricks::render_bricks(s, v, 4, o);
  const Difference d = differ(whole, parts);
  EXPECT_TRUE(d.counts_equal);
  EXPECT_TRUE(d.samples_equal);
  EXPECT_LE(d.accumulated, 1e-6);
  RenderOptions all = o;
  all.records_alpha = 1.0;
  EXPECT_LT(whole.stats.records, render(s, v, all).stats.records);
}

// Early termination in a brick sees only that brick's opacity: a pixel that the whole
// render stops in a brick behind the first it meets takes the rest of that brick too, less
// than 1 - termination of every channel. Pixels that stop in the first brick are the same.
TEST(Bricks, EarlyTerminationDiffersByLessThanWhatIsLeft) {
  const Volume v = test_volume();
  Spec s = variant("voltx");
  s.classification.opacity = {{0, 0}, {115, 0}, {255, 1}};
  s.reconstruction.termination = 0.9;
  const Frame whole = render(s, v);
  ASSERT_GT(whole.stats.early_terminations, 100u);
  for (int count : {2, 4}) {
    const Frame parts = bricks::render_bricks(s, v, count, {});
    const Difference d = differ(whole, parts);
    EXPECT_LE(d.image, 1.0 - 0.9 + 1e-6) << count;
    EXPECT_GT(d.image, 1e-6) << count << ": the bound is not tested";
  }
}

// Chained front to back, each brick starts from the composite of the bricks in front and
// stops where the whole render stops: the frame is the whole render's, bit for bit (the same
// arithmetic in the same order), early termination included; the bricks behind skip the
// pixels those in front saturated.
TEST(Bricks, ChainedBricksTerminateAsTheWholeRender) {
  const Volume v = test_volume();
  for (const char* preset : {"voltx", "opacity-weighting"}) {
    Spec s = variant(preset);
    s.classification.opacity = {{0, 0}, {115, 0}, {255, 1}};
    s.reconstruction.termination = 0.9;
    RenderOptions o;
    o.records = true;
    const Frame whole = render(s, v, o);
    ASSERT_GT(whole.stats.early_terminations, 100u);
    for (int count : {2, 3, 5}) {
      const Frame parts = bricks::render_bricks(s, v, count, o, true);
      EXPECT_EQ(parts.image.pixels(), whole.image.pixels()) << preset << ", " << count << " bricks";
      EXPECT_TRUE(bitwise_equal(*parts.records, *whole.records)) << preset << ", " << count << " bricks";
      EXPECT_EQ(parts.stats.early_terminations, whole.stats.early_terminations) << preset << ", " << count;
      EXPECT_EQ(parts.stats.intervals_composited, whole.stats.intervals_composited) << preset << ", " << count;
      // Independent bricks composite more than the whole render does.
      EXPECT_GT(bricks::render_bricks(s, v, count, {}).stats.intervals_composited, whole.stats.intervals_composited);
    }
  }
  // Back to front there is no state to pass on.
  Spec bf = variant("voltx");
  bf.color_lighting.direction = CompositingDirection::BackToFront;
  EXPECT_THROW(bricks::render_bricks(bf, v, 2, {}, true), Error);
}

// With 8-bit opacity a ray's accumulated opacity is rounded to 1/255 after every step, which
// depends on all the steps before: independent bricks are refused, chained ones (each ray
// continuing from the bricks in front) give the whole render bit for bit.
TEST(Bricks, EightBitOpacityRendersChained) {
  const Volume v = test_volume();
  Spec s = variant("opacity-weighting");
  s.color_lighting.opacity_precision = OpacityPrecision::Uint8;
  RenderOptions o;
  o.records = true;
  const Frame whole = render(s, v, o);
  EXPECT_THROW(bricks::render_bricks(s, v, 2, o), Error);
  for (int count : {2, 5}) {
    const Frame parts = bricks::render_bricks(s, v, count, o, true);
    EXPECT_EQ(parts.image.pixels(), whole.image.pixels()) << count << " bricks";
    EXPECT_TRUE(bitwise_equal(*parts.records, *whole.records)) << count << " bricks";
  }
}

// Radix-k's rounds multiply to the rank count, each at most the radix unless a prime factor
// above it; after the last round the positions' parts tile the image; one round composites
// every share per pixel as composite() does, bit for bit, and more rounds (another grouping
// of the same over operations) agree within 1e-6.
TEST(Bricks, RadixKRoundsPartitionTheImage) {
  EXPECT_EQ(bricks::radix_rounds(8, 8), (std::vector<int>{8}));
  EXPECT_EQ(bricks::radix_rounds(8, 2), (std::vector<int>{2, 2, 2}));
  EXPECT_EQ(bricks::radix_rounds(12, 3), (std::vector<int>{3, 2, 2}));
  EXPECT_EQ(bricks::radix_rounds(64, 8), (std::vector<int>{8, 8}));
  EXPECT_EQ(bricks::radix_rounds(22, 8), (std::vector<int>{2, 11}));
  EXPECT_TRUE(bricks::radix_rounds(1, 8).empty());
  EXPECT_THROW(bricks::radix_rounds(4, 1), Error);
  for (int ranks : {2, 5, 12, 16, 22}) {
    const std::vector<int> rounds = bricks::radix_rounds(ranks, 4);
    std::vector<int> covered(97, 0);
    for (int p = 0; p < ranks; ++p) {
      const auto [first, count] = bricks::radix_part(rounds, p, rounds.size(), covered.size());
      for (std::size_t q = first; q < first + count; ++q) ++covered[q];
      for (std::size_t i = 0; i < rounds.size(); ++i)
        for (int d = 0; d < rounds[i]; ++d)
          EXPECT_EQ(bricks::radix_digit(rounds, bricks::radix_member(rounds, p, i, d), i), d);
    }
    EXPECT_EQ(covered, std::vector<int>(97, 1)) << ranks << " ranks";
  }
  const Volume v = test_volume();
  const Spec s = variant("shear-warp", 23);
  const bricks::Split split = bricks::split(v.dims(), 8, bricks::ghost_layers(s));
  std::vector<Frame> shares;
  for (int i : bricks::visibility_order(split, s, v.geometry())) {
    const bricks::Brick& b = split.bricks[std::size_t(i)];
    shares.push_back(bricks::render_share(s, crop(v, b.read_lo, b.read_hi), b, v.geometry(), v.range(), {}));
  }
  std::vector<const Image*> images;
  for (const Frame& f : shares) images.push_back(&f.image);
  const Image direct = bricks::composite_radix(s, {}, images, {8});
  const Image swapped = bricks::composite_radix(s, {}, images, {2, 2, 2});
  const Frame composited = bricks::composite(s, std::move(shares), {});
  EXPECT_EQ(direct.pixels(), composited.image.pixels());
  double d = 0, seen = 0;
  for (std::size_t p = 0; p < direct.pixel_count(); ++p) {
    d = std::max(d, double(std::abs(direct.pixels()[p].a - swapped.pixels()[p].a)));
    d = std::max(d, double(std::abs(direct.pixels()[p].r - swapped.pixels()[p].r)));
    seen = std::max(seen, double(direct.pixels()[p].a));
  }
  EXPECT_LE(d, 1e-6);
  EXPECT_GT(seen, 0.1);
}

TEST(Bricks, SharesTravelAsBytes) {
  const Volume v = test_volume();
  const Spec s = variant("levoy", 20);
  RenderOptions o;
  o.records = true;
  const bricks::Split split = bricks::split(v.dims(), 2, bricks::ghost_layers(s));
  const bricks::Brick& b = split.bricks[1];
  const Frame share = bricks::render_share(s, crop(v, b.read_lo, b.read_hi), b, v.geometry(), v.range(), o);
  const Frame back = bricks::unpack_share(bricks::pack_share(share), 20, 20);
  EXPECT_EQ(back.image.pixels(), share.image.pixels());
  EXPECT_TRUE(bitwise_equal(*back.records, *share.records));
  EXPECT_EQ(back.stats.samples, share.stats.samples);
  EXPECT_EQ(back.stats.kernel, share.stats.kernel);
  EXPECT_THROW(bricks::unpack_share(bricks::pack_share(share), 21, 20), Error);
  // A share whose image goes by radix-k travels without it (and here without records).
  Frame counters = share;
  counters.image = Image();
  counters.records.reset();
  const Frame bare = bricks::unpack_share(bricks::pack_share(counters), 20, 20);
  EXPECT_EQ(bare.image.pixel_count(), 0u);
  EXPECT_FALSE(bare.records);
  EXPECT_EQ(bare.stats.intervals_composited, share.stats.intervals_composited);
}

// Coherent projection splits exactly too: each brick projects the cells between its owned
// grid lines, placed, numbered and sampled as in the whole render (the whole grid's camera,
// coordinates and template cell), and every pixel meets the cells its ray crosses in the
// same order in any visibility order. Images within 1e-6, records the same bits but their
// accumulated opacity, for the preset (BF, averaging) and for the COLOR pipeline, lit DATA,
// perspective (cells projected one by one) and front to back with records past an alpha.
TEST(Bricks, CoherentProjectionSharesCompositeToTheWholeRender) {
  const Volume v = test_volume();
  std::vector<std::pair<std::string, Spec>> specs;
  specs.emplace_back("coherent-projection", variant("coherent-projection", 40));
  {
    Spec s = variant("coherent-projection", 40);
    s.pipeline_order = PipelineOrder::Color;
    s.color_lighting.direction = CompositingDirection::FrontToBack;
    specs.emplace_back("COLOR, FB", s);
  }
  {
    Spec s = variant("coherent-projection", 40);
    s.color_lighting.lighting.model = LightingModel::Phong;
    s.view.projection = Projection::Perspective;
    specs.emplace_back("DATA lit, perspective", s);
  }
  {
    Spec s = variant("coherent-projection", 40);
    s.view.eye = {0.5, 0.5, 2.5};  // straight on: cell faces edge-on along the cuts
    s.color_lighting.opacity_precision = OpacityPrecision::Float64;
    specs.emplace_back("front view, float64", s);
  }
  RenderOptions o;
  o.records = true;
  o.threads = 2;
  for (const auto& [name, spec] : specs) expect_bricks_give_the_whole(spec, v, o, name);
  // Records past an alpha: those of the bricks behind count the opacity in front.
  Spec fb = variant("coherent-projection", 40);
  fb.color_lighting.direction = CompositingDirection::FrontToBack;
  RenderOptions part = o;
  part.records_alpha = 0.3;
  const Frame whole = render(fb, v, part);
  const Difference d = differ(whole, bricks::render_bricks(fb, v, 4, part));
  EXPECT_TRUE(d.counts_equal);
  EXPECT_TRUE(d.samples_equal);
  EXPECT_LE(d.accumulated, 1e-6);
  EXPECT_LT(whole.stats.records, render(fb, v, o).stats.records);
}

// Chained front to back, coherent projection's pixels continue from the bricks in front and
// stop where the whole render stops: bit for bit, early termination included.
TEST(Bricks, ChainedCoherentProjectionTerminatesAsTheWholeRender) {
  const Volume v = test_volume();
  Spec s = variant("coherent-projection", 40);
  s.color_lighting.direction = CompositingDirection::FrontToBack;
  s.classification.opacity = {{0, 0}, {115, 0}, {255, 1}};
  s.reconstruction.termination = 0.9;
  RenderOptions o;
  o.records = true;
  const Frame whole = render(s, v, o);
  ASSERT_GT(whole.stats.tiles_terminated + whole.stats.records, 100u);
  for (int count : {2, 3, 5}) {
    const Frame parts = bricks::render_bricks(s, v, count, o, true);
    EXPECT_EQ(parts.image.pixels(), whole.image.pixels()) << count << " bricks";
    EXPECT_TRUE(bitwise_equal(*parts.records, *whole.records)) << count << " bricks";
    EXPECT_EQ(parts.stats.intervals_composited, whole.stats.intervals_composited) << count;
    // Independent bricks composite more, and differ by less than what is left.
    const Frame independent = bricks::render_bricks(s, v, count, o);
    EXPECT_GT(independent.stats.intervals_composited, whole.stats.intervals_composited) << count;
    const Difference d = differ(whole, independent);
    EXPECT_LE(d.image, 1.0 - 0.9 + 1e-6) << count;
    EXPECT_GT(d.image, 1e-6) << count << ": the bound is not tested";
  }
  Spec bf = s;
  bf.color_lighting.direction = CompositingDirection::BackToFront;
  EXPECT_THROW(bricks::render_bricks(bf, v, 2, {}, true), Error);
}

// Gaussian splatting visits its voxels sheet by sheet along the view's principal axis, and a
// splat reaches the pixels of its neighbours' splats: its bricks are slabs across that axis
// (bricks::split_axis), so each holds whole sheets and every pixel meets the splats in the
// whole render's order. Every splat and sheet buffers, parallel and perspective (the eye
// outside the slabs), with and without records (the SIMD lanes).
TEST(Bricks, GaussianSplattingSlabsCompositeToTheWholeRender) {
  const Volume v = test_volume();
  std::vector<std::pair<std::string, Spec>> specs;
  auto splatting = [] {
    Spec s = variant("splatting", 40);
    s.classification.color_domain = ColorDomain::NonAssociative;
    return s;
  };
  specs.emplace_back("splatting", splatting());
  {
    Spec s = splatting();
    s.reconstruction.footprint.sheet_buffer = true;
    specs.emplace_back("sheet buffers", s);
  }
  {
    Spec s = splatting();
    s.view.projection = Projection::Perspective;
    s.color_lighting.lighting.model = LightingModel::Phong;
    specs.emplace_back("perspective, lit", s);
  }
  {
    Spec s = splatting();
    s.view.eye = {0.5, 0.5, 2.5};  // straight on
    s.color_lighting.opacity_precision = OpacityPrecision::Float64;
    s.color_lighting.direction = CompositingDirection::BackToFront;
    specs.emplace_back("front view, float64, BF", s);
  }
  for (bool records : {true, false}) {
    RenderOptions o;
    o.records = records;
    o.threads = 2;
    for (const auto& [name, spec] : specs) {
      if (!records && name != "splatting") continue;  // (the SIMD lanes: one spec is enough)
      const int axis = bricks::split_axis(spec, v.geometry());
      ASSERT_GE(axis, 0);
      for (int count : {2, 3, 5, 8}) {  // (every cut across the principal axis)
        const bricks::Split split = bricks::split(v.dims(), count, 1, axis);
        for (const auto& node : split.nodes) EXPECT_TRUE(node.axis == -1 || node.axis == axis) << name;
      }
      expect_bricks_give_the_whole(spec, v, o, name);
    }
  }
}

// Cut across the sheets instead (the longest axis), a pixel near a cut meets the splats of
// the two bricks in another order than the whole render does; what that changes is bounded
// by the opacity the splats it reorders carry.
TEST(Bricks, GaussianSplattingCutAcrossSheetsDiffers) {
  const Volume v = test_volume();
  Spec s = variant("splatting", 40);
  s.classification.color_domain = ColorDomain::NonAssociative;
  const Frame whole = render(s, v);
  const int axis = bricks::split_axis(s, v.geometry());
  const int other = axis == 0 ? 1 : 0;
  const bricks::Split split = bricks::split(v.dims(), 2, bricks::ghost_layers(s), other);
  std::vector<Frame> shares;
  for (int i : bricks::visibility_order(split, s, v.geometry())) {
    const bricks::Brick& b = split.bricks[std::size_t(i)];
    shares.push_back(bricks::render_share(s, crop(v, b.read_lo, b.read_hi), b, v.geometry(), v.range(), {}));
  }
  const Frame parts = bricks::composite(s, std::move(shares), {});
  EXPECT_EQ(parts.stats.intervals_composited, whole.stats.intervals_composited);
  // Opacity composites the same in any order (a product of transparencies); a colour lies in
  // [0, opacity] in both (NAS colours in [0, 1]), so they differ by at most the opacity.
  double colour = 0, opacity = 0;
  std::size_t differing = 0;
  for (std::size_t p = 0; p < whole.image.pixel_count(); ++p) {
    const Rgba &x = whole.image.pixels()[p], &y = parts.image.pixels()[p];
    opacity = std::max(opacity, double(std::abs(x.a - y.a)));
    const double c = std::max({std::abs(x.r - y.r), std::abs(x.g - y.g), std::abs(x.b - y.b)});
    EXPECT_LE(c, double(x.a) + 1e-6) << "pixel " << p;
    colour = std::max(colour, c);
    differing += c > 1e-6;
  }
  EXPECT_LE(opacity, 1e-6);
  EXPECT_GT(colour, 1e-6) << "the reordering is not tested";
  std::printf("cut across the sheets: colours differ by up to %.3g in %zu of %zu pixels\n", colour, differing,
              whole.image.pixel_count());
}

// Chained front to back, Gaussian splatting's pixels continue from the slabs in front: bit
// for bit the whole render, early termination included, through the typed loop with records
// and the SIMD lanes without.
TEST(Bricks, ChainedGaussianSplattingTerminatesAsTheWholeRender) {
  const Volume v = test_volume();
  Spec s = variant("splatting", 40);
  s.classification.color_domain = ColorDomain::NonAssociative;
  s.classification.opacity = {{0, 0}, {115, 0}, {255, 1}};
  s.reconstruction.termination = 0.9;
  for (bool records : {true, false}) {
    RenderOptions o;
    o.records = records;
    const Frame whole = render(s, v, o);
    ASSERT_GT(whole.stats.tiles_terminated, 0u);
    for (int count : {2, 5}) {
      const Frame parts = bricks::render_bricks(s, v, count, o, true);
      EXPECT_EQ(parts.image.pixels(), whole.image.pixels()) << count << " bricks";
      if (records) {
        EXPECT_TRUE(bitwise_equal(*parts.records, *whole.records)) << count << " bricks";
      }
      EXPECT_EQ(parts.stats.intervals_composited, whole.stats.intervals_composited) << count;
      EXPECT_EQ(parts.stats.kernel, whole.stats.kernel) << count;
    }
  }
}

TEST(Bricks, MipIsRefusedInABrick) {
  const Volume v = test_volume();
  Spec mip = variant("levoy");
  mip.optical_model = OpticalModel::Mip;
  EXPECT_THROW(bricks::render_bricks(mip, v, 2, {}), Error);
}

}  // namespace
}  // namespace dvrdiff
