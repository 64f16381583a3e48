// The one render entry point dispatches on algorithm.engine and builds the spec's volume.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>
#include <cstring>

#include "base/error.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "raycast/raycaster.hpp"
#include "render/render.hpp"
#include "splat/splat.hpp"

namespace dvrdiff {
namespace {

Spec small(const std::string& preset) {
  return load_spec(preset, {"image.width=32", "image.height=32"});
}

// reconstruction.geometry: auto (the default) and RL take a rectilinear volume, R refuses it
// with a Spec error naming the key, before anything is rendered; every value takes a
// regular one.
TEST(Render, GeometryIsCheckedAgainstTheVolume) {
  const Volume regular = data::make_volume(small("levoy").scene.volume);
  std::array<std::vector<double>, 3> coords;
  for (int a = 0; a < 3; ++a)
    for (std::int64_t i = 0; i < regular.dims()[std::size_t(a)]; ++i)
      coords[std::size_t(a)].push_back(double(i) + (a == 2 ? 0.1 * double(i * i) : 0.0));  // z uneven
  const Volume rectilinear = Volume::rectilinear(regular.dims(), regular.float_values(), coords);
  ASSERT_EQ(rectilinear.grid(), GridKind::Rectilinear);
  for (const char* preset : {"levoy", "coherent-projection"}) {
    SCOPED_TRACE(preset);
    Spec spec = small(preset);
    EXPECT_EQ(spec.reconstruction.geometry, GeometryRule::Auto);
    EXPECT_GT(render(spec, rectilinear).image.pixel_count(), 0u);
    spec.reconstruction.geometry = GeometryRule::Rectilinear;
    EXPECT_GT(render(spec, rectilinear).image.pixel_count(), 0u);
    EXPECT_GT(render(spec, regular).image.pixel_count(), 0u);
    spec.reconstruction.geometry = GeometryRule::Regular;
    EXPECT_GT(render(spec, regular).image.pixel_count(), 0u);
    try {
      render(spec, rectilinear);
      ADD_FAILURE() << "R rendered a rectilinear volume";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Spec);
      EXPECT_EQ(std::string(e.what()),
                "reconstruction.geometry: R (expected RL or auto: the volume's grid is rectilinear, its spacing "
                "varies along an axis)");
    }
  }
}

TEST(Render, DispatchesToTheEngineTheSpecNames) {
  for (const char* preset : {"levoy", "coherent-projection", "splatting"}) {
    SCOPED_TRACE(preset);
    const Spec spec = small(preset);
    const Volume volume = data::make_volume(spec.scene.volume);
    const Frame direct = spec.algorithm.engine == Engine::Raycast
                             ? raycast::render(spec, volume, {})
                             : splat::render(spec, volume, {});
    const Frame via = render(spec);
    ASSERT_EQ(via.image.pixel_count(), direct.image.pixel_count());
    double sum = 0;
    for (std::size_t i = 0; i < via.image.pixel_count(); ++i) {
      const Rgba& a = via.image.pixels()[i];
      const Rgba& b = direct.image.pixels()[i];
      ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a) << "pixel " << i;
      sum += a.a;
    }
    EXPECT_GT(sum, 0.0) << "the default checkerboard is not all transparent";
  }
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

TEST(Render, VolpackEngineIsASpecItem) {
  Spec spec = load_spec("levoy", {"image.width=24", "image.height=24", "classification.surface.type=NONE",
                                  "algorithm.engine=volpack", "algorithm.volpack_mode=classified"});
  EXPECT_EQ(spec.algorithm.volpack_mode, VolpackMode::Classified);
  // Given with another engine, the mode is an error naming the key.
  try {
    load_spec("levoy", {"algorithm.volpack_mode=raw"});
    FAIL() << "volpack_mode was accepted with the raycast engine";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Spec);
    EXPECT_NE(std::string(e.what()).find("algorithm.volpack_mode"), std::string::npos) << e.what();
  }
  RenderOptions with_records;
  with_records.records = true;
  EXPECT_THROW(render(spec, with_records), Error);
  if (!volpack_available()) {
    EXPECT_THROW(render(spec), Error);
    return;
  }
  const Frame f = render(spec);
  const Frame ray = render(load_spec("levoy", {"image.width=24", "image.height=24",
                                               "classification.surface.type=NONE"}));
  // The 3^3 checkerboard under both: the same silhouette, similar opacity.
  double a = 0, b = 0;
  for (std::size_t i = 0; i < f.image.pixel_count(); ++i) {
    a += f.image.pixels()[i].a;
    b += ray.image.pixels()[i].a;
  }
  EXPECT_GT(a, 0.0);
  EXPECT_NEAR(a / b, 1.0, 0.15);
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// Integer samples are read in their stored type by every engine: a volume of bytes renders
// the same bits (image, records, counters) as the same values stored as float32, for every
// preset and the image-order kernels' fast paths alike.
TEST(Render, IntegerStorageRendersTheSameBitsAsFloat) {
  const Dims dims{12, 10, 9};
  std::vector<std::uint8_t> bytes(std::size_t(dims[0] * dims[1] * dims[2]));
  std::uint32_t x = 12345;
  for (auto& b : bytes) {
    x = x * 1664525u + 1013904223u;
    b = std::uint8_t(x >> 24);
  }
  const Volume narrow(dims, bytes);
  const Volume wide(dims, std::vector<float>(bytes.begin(), bytes.end()), {1, 1, 1}, {0, 0, 0}, ScalarType::U8);
  ASSERT_EQ(narrow.storage_type(), ScalarType::U8);
  ASSERT_EQ(wide.storage_type(), ScalarType::F32);
  RenderOptions options;
  options.records = true;
  for (const PresetInfo& p : preset_infos()) {
    SCOPED_TRACE(std::string(p.name));
    const Spec spec = load_spec(std::string(p.name), {"image.width=20", "image.height=18"});
    if (spec.algorithm.engine == Engine::Volpack && !volpack_available()) continue;
    const Frame a = render(spec, narrow, options);
    const Frame b = render(spec, wide, options);
    ASSERT_EQ(a.image.pixel_count(), b.image.pixel_count());
    EXPECT_EQ(0, std::memcmp(a.image.pixels().data(), b.image.pixels().data(), a.image.pixel_count() * sizeof(Rgba)));
    if (a.records && b.records) {
      EXPECT_TRUE(bitwise_equal(*a.records, *b.records));
    }
    EXPECT_EQ(a.stats.samples, b.stats.samples);
    EXPECT_EQ(a.stats.kernel, b.stats.kernel);  // the same loop ran
  }
}

// Float32 samples that are all integers classify each value once, as integer samples do (the
// same bits, the same loop); one non-integer sample among them turns that off, and the value
// is not truncated.
TEST(Render, IntegralFloatSamplesTakeTheValueTable) {
  const Dims dims{10, 9, 8};
  std::vector<std::uint8_t> bytes(std::size_t(dims[0] * dims[1] * dims[2]));
  for (std::size_t n = 0; n < bytes.size(); ++n) bytes[n] = std::uint8_t((n * 37) % 251);
  const Volume narrow(dims, bytes);
  std::vector<float> floats(bytes.begin(), bytes.end());
  const Volume integral(dims, floats);  // float32 source type
  floats[17] += 0.5f;
  const Volume fractional(dims, floats);
  EXPECT_TRUE(narrow.integral());
  EXPECT_TRUE(integral.integral());
  EXPECT_FALSE(fractional.integral());
  EXPECT_FALSE(Volume({2, 1, 1}, {1.0f, NAN}).integral());
  const Spec spec = load_spec("levoy", {"image.width=24", "image.height=20", "classification.surface.type=NONE"});
  const Frame a = render(spec, narrow);
  const Frame b = render(spec, integral);
  const Frame c = render(spec, fractional);
  EXPECT_EQ(0, std::memcmp(a.image.pixels().data(), b.image.pixels().data(), a.image.pixel_count() * sizeof(Rgba)));
  EXPECT_EQ(a.stats.kernel, b.stats.kernel);
  EXPECT_NE(b.stats.kernel.find("voxels_u8"), std::string::npos) << b.stats.kernel;
  EXPECT_EQ(c.stats.kernel.find("voxels_u8"), std::string::npos) << c.stats.kernel;
  EXPECT_NE(0, std::memcmp(b.image.pixels().data(), c.image.pixels().data(), b.image.pixel_count() * sizeof(Rgba)));
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

TEST(Render, OptionsItCannotHonourAreUsageErrorsNamingTheField) {
  const Spec spec = load_spec("levoy", {"image.width=8", "image.height=8"});
  for (const double alpha : {0.0, -0.5, 1.5, double(NAN)}) {
    RenderOptions o;
    o.records = true;
    o.records_alpha = alpha;
    try {
      render(spec, o);
      ADD_FAILURE() << "records_alpha " << alpha << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage);
      EXPECT_NE(std::string(e.what()).find("records_alpha"), std::string::npos) << e.what();
    }
  }
  RenderOptions o;
  o.threads = -1;
  EXPECT_THROW(render(spec, o), Error);
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// An engine handed a spec for another engine names the engine the spec asks for.
TEST(Render, AnEngineGivenAnotherEnginesSpecNamesIt) {
  Spec s = preset_spec("levoy");
  s.image.width = s.image.height = 8;
  s.algorithm.engine = Engine::Volpack;
  const Volume v({4, 4, 4}, std::vector<float>(64, 1.0f));
  for (auto engine : {+[](const Spec& sp, const Volume& vol) { return raycast::render(sp, vol, {}); },
                      +[](const Spec& sp, const Volume& vol) { return splat::render(sp, vol, {}); }}) {
    try {
      engine(s, v);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("algorithm.engine: volpack (expected ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace dvrdiff

namespace dvrdiff {
namespace {

// RenderOptions::rows: every preset's frame rendered band by band is the whole frame, bit
// for bit in the rows each band renders (pixels, records and what they left out), and the
// rows outside a band are transparent black without records. The bands end off the tiles'
// grid (height 40: a last band of 8 rows).
TEST(Render, RowWindowsRenderTheWholeFrameBandByBand) {
  RenderOptions whole_options;
  whole_options.records = true;
  whole_options.records_alpha = 0.9;
  std::vector<std::vector<std::string>> cases;
  for (const PresetInfo& p : preset_infos()) cases.push_back({std::string(p.name)});
  cases.push_back({"splatting", "reconstruction.footprint.sheet_buffer=true"});
  cases.push_back({"splatting", "view.projection=perspective"});
  cases.push_back({"coherent-projection", "color_lighting.direction=FB"});
  int checked = 0;
  for (const auto& c : cases) {
    std::vector<std::string> sets{"image.width=24", "image.height=40"};
    sets.insert(sets.end(), c.begin() + 1, c.end());
    SCOPED_TRACE(c.back());
    const Spec spec = load_spec(c.front(), sets);
    if (spec.algorithm.engine == Engine::Volpack) continue;
    const Volume volume = data::make_volume(spec.scene.volume);
    RenderOptions o = whole_options;
    o.records = spec.image.supersampling == 1;
    const Frame whole = render(spec, volume, o);
    std::size_t band_records = 0;
    for (const std::array<int, 2> rows : {std::array<int, 2>{0, 16}, {16, 32}, {32, 40}}) {
      o.rows = rows;
      const Frame band = render(spec, volume, o);
      ASSERT_EQ(band.image.width(), 24);
      ASSERT_EQ(band.image.height(), 40);
      for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 24; ++x) {
          const bool inside = y >= rows[0] && y < rows[1];
          const Rgba want = inside ? whole.image.at(x, y) : Rgba{0, 0, 0, 0};
          ASSERT_EQ(0, std::memcmp(&want, &band.image.at(x, y), sizeof(Rgba))) << x << ", " << y;
          if (!whole.records) continue;
          const std::size_t q = band.image.index(x, y);
          const auto got = band.records->pixel(q);
          if (!inside) {
            ASSERT_TRUE(got.empty()) << x << ", " << y;
            continue;
          }
          const auto expected = whole.records->pixel(q);
          ASSERT_EQ(got.size(), expected.size()) << x << ", " << y;
          ASSERT_EQ(0, std::memcmp(got.data(), expected.data(), got.size_bytes())) << x << ", " << y;
          if (!whole.records_complete_to.empty()) {
            EXPECT_EQ(band.records_complete_to[q], whole.records_complete_to[q]);
            EXPECT_EQ(band.records_prefix[q], whole.records_prefix[q]);
          }
          band_records += got.size();
        }
    }
    if (whole.records) {
      EXPECT_EQ(band_records, whole.records->total());
      EXPECT_GT(band_records, 100u);  // something to compare
    }
    ++checked;
  }
  EXPECT_EQ(checked, 9);
}

TEST(Render, RowWindowsAreCheckedAgainstTheImage) {
  const Spec spec = load_spec("levoy", {"image.width=24", "image.height=40"});
  const Volume volume = data::make_volume(spec.scene.volume);
  for (const std::array<int, 2> rows : {std::array<int, 2>{0, 8}, {16, 16}, {32, 48}, {-16, 16}, {20, 40}}) {
    RenderOptions o;
    o.rows = rows;
    try {
      render(spec, volume, o);
      ADD_FAILURE() << rows[0] << ", " << rows[1] << " was taken";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage);
      EXPECT_NE(std::string(e.what()).find("RenderOptions::rows"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace dvrdiff
