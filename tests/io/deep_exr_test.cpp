#include "io/deep_exr.hpp"

#include <ImfChannelList.h>
#include <ImfDeepFrameBuffer.h>
#include <ImfDeepScanLineInputFile.h>
#include <ImfDeepScanLineOutputFile.h>
#include <ImfHeader.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "tests/io/io_test_util.hpp"

namespace dvrdiff::io {
namespace {

using test::ScratchDir;
using test::expect_error;
using test::names;

// Random counts (a quarter of the pixels empty) and one pixel with many samples.
SampleRecords random_records(int w, int h, unsigned seed, std::size_t many = 300) {
  std::mt19937 rng(seed);
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(w) * h);
  for (auto& n : counts) n = rng() % 4 == 0 ? 0 : 1 + rng() % 5;
  counts[counts.size() / 3] = static_cast<std::uint32_t>(many);
  std::size_t total = 0;
  for (auto n : counts) total += n;
  std::vector<SampleRecord> records(total);
  for (SampleRecord& s : records) {
    s.t0 = test::tricky_float(rng);
    s.t1 = test::tricky_float(rng);
    s.scalar = rng() % 3 == 0 ? std::numeric_limits<float>::quiet_NaN() : test::tricky_float(rng);
    s.r = test::tricky_float(rng);
    s.g = test::tricky_float(rng);
    s.b = test::tricky_float(rng);
    s.alpha = test::tricky_float(rng);
    s.alpha_raw = test::tricky_float(rng);
    s.accumulated_alpha = test::tricky_float(rng);
    s.source = rng() % 4 == 0 ? kNoSource : static_cast<std::uint32_t>(rng());
  }
  return SampleRecords::from_counts(w, h, counts, std::move(records));
}

TEST(DeepExr, RoundTripIsBitExact) {
  ScratchDir dir;
  const SampleRecords records = random_records(19, 13, 1);
  ASSERT_EQ(records.count(records.pixel_count() / 3), 300u);
  write_deep_exr(records, dir / "d.exr", R"({"engine": "splat"})");
  const DeepExr back = read_deep_exr(dir / "d.exr");
  EXPECT_TRUE(bitwise_equal(records, back.records));
  EXPECT_EQ(back.spec_json, R"({"engine": "splat"})");
  EXPECT_EQ(dir.listing(), std::vector<std::string>{"d.exr"});
}

TEST(DeepExr, RoundTripOverSeveralBands) {
  ScratchDir dir;  // 300 wide: 218 rows per band of 2^16 pixels, so three bands
  const SampleRecords records = random_records(300, 500, 2, 1000);
  write_deep_exr(records, dir / "d.exr", "");
  EXPECT_TRUE(bitwise_equal(records, read_deep_exr(dir / "d.exr").records));
}

TEST(DeepExr, AllPixelsEmpty) {
  ScratchDir dir;
  write_deep_exr(SampleRecords(5, 4), dir / "d.exr", "");
  const DeepExr back = read_deep_exr(dir / "d.exr");
  EXPECT_TRUE(bitwise_equal(SampleRecords(5, 4), back.records));
}

TEST(DeepExr, LayoutChannelsCompressionAttributes) {
  ScratchDir dir;
  write_deep_exr(random_records(3, 2, 3, 4), dir / "d.exr", "{}");
  Imf::DeepScanLineInputFile file((dir / "d.exr").c_str());
  const Imf::Header& h = file.header();
  EXPECT_EQ(h.type(), Imf::DEEPSCANLINE);
  EXPECT_EQ(h.compression(), Imf::ZIPS_COMPRESSION);
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>(kSpecAttribute).value(), "{}");
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>(kVersionAttribute).value(), writer_version());
  for (const char* name :
       {"Z", "ZBack", "R", "G", "B", "A", "scalar", "alpha_raw", "accumulated_alpha"}) {
    const Imf::Channel* c = h.channels().findChannel(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_EQ(c->type, Imf::FLOAT) << name;
  }
  ASSERT_NE(h.channels().findChannel("source"), nullptr);
  EXPECT_EQ(h.channels().findChannel("source")->type, Imf::UINT);
}

// Writes a deep file with the raw OpenEXR API and only the given standard channels
// (`zback` and `rgb` may be empty; `rgb` is interleaved).
void write_foreign(const std::filesystem::path& path, const Imath::Box2i& window,
                   const std::vector<std::uint32_t>& counts, const std::vector<float>& z,
                   const std::vector<float>& zback, const std::vector<float>& a,
                   const std::vector<float>& rgb) {
  struct Channel {
    std::string name;
    const std::vector<float>* data;
    std::size_t stride, shift;
  };
  std::vector<Channel> channels = {{"Z", &z, 1, 0}, {"A", &a, 1, 0}};
  if (!zback.empty()) channels.push_back({"ZBack", &zback, 1, 0});
  if (!rgb.empty())
    for (std::size_t c = 0; c < 3; ++c) channels.push_back({std::string(1, "RGB"[c]), &rgb, 3, c});

  Imf::Header header(window, window);
  header.setType(Imf::DEEPSCANLINE);
  header.compression() = Imf::ZIPS_COMPRESSION;
  const std::size_t w = static_cast<std::size_t>(window.max.x - window.min.x + 1);
  const auto origin = static_cast<std::uintptr_t>(window.min.y) * w + window.min.x;
  std::vector<std::vector<char*>> tables(channels.size());
  Imf::DeepFrameBuffer fb;
  fb.insertSampleCountSlice(Imf::Slice::Make(Imf::UINT, counts.data(), window));
  for (std::size_t c = 0; c < channels.size(); ++c) {
    header.channels().insert(channels[c].name, Imf::Channel(Imf::FLOAT));
    std::size_t offset = 0;
    for (const std::uint32_t n : counts) {
      const float* first =
          channels[c].data->data() + offset * channels[c].stride + channels[c].shift;
      tables[c].push_back(n == 0 ? nullptr
                                 : const_cast<char*>(reinterpret_cast<const char*>(first)));
      offset += n;
    }
    char* base = reinterpret_cast<char*>(reinterpret_cast<std::uintptr_t>(tables[c].data()) -
                                         origin * sizeof(char*));
    fb.insert(channels[c].name, Imf::DeepSlice(Imf::FLOAT, base, sizeof(char*), sizeof(char*) * w,
                                               sizeof(float) * channels[c].stride));
  }
  Imf::DeepScanLineOutputFile file(path.c_str(), header);
  file.setFrameBuffer(fb);
  file.writePixels(window.max.y - window.min.y + 1);
}

TEST(DeepExr, ForeignFileGetsDocumentedFills) {
  ScratchDir dir;
  const auto path = dir / "foreign.exr";
  const Imath::Box2i window({0, 0}, {1, 1});
  const std::vector<std::uint32_t> counts = {2, 0, 1, 3};
  const std::vector<float> z = {1, 2, 5, 1, 2, 3};
  const std::vector<float> zback = {1.5f, 2.5f, 6, 2, 3, 4};
  const std::vector<float> a = {0.5f, 0.5f, 1, 0.25f, 0.5f, 1};
  std::vector<float> rgb(18);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.01f * static_cast<float>(i);
  write_foreign(path, window, counts, z, zback, a, rgb);

  const DeepExr back = read_deep_exr(path);
  ASSERT_EQ(back.records.width(), 2);
  ASSERT_EQ(back.records.height(), 2);
  ASSERT_EQ(back.records.total(), 6u);
  EXPECT_EQ(back.records.count(1), 0u);
  const float expected_acc[] = {0.5f, 0.75f, 1, 0.25f, 0.625f, 1};
  for (std::size_t i = 0; i < 6; ++i) {
    const SampleRecord& s = back.records.records()[i];
    EXPECT_EQ(s.t0, z[i]);
    EXPECT_EQ(s.t1, zback[i]);
    EXPECT_EQ(s.r, rgb[3 * i]);
    EXPECT_EQ(s.g, rgb[3 * i + 1]);
    EXPECT_EQ(s.b, rgb[3 * i + 2]);
    EXPECT_EQ(s.alpha, a[i]);
    EXPECT_TRUE(std::isnan(s.scalar));
    EXPECT_EQ(s.alpha_raw, a[i]);
    EXPECT_FLOAT_EQ(s.accumulated_alpha, expected_acc[i]) << i;
    EXPECT_EQ(s.source, kNoSource);
  }
  EXPECT_EQ(back.spec_json, "");
}

TEST(DeepExr, ForeignFileWithoutZBackOrColourAndOffsetWindow) {
  ScratchDir dir;
  const auto path = dir / "foreign.exr";
  const Imath::Box2i window({5, 7}, {7, 7});  // 3 x 1, not at the origin
  write_foreign(path, window, {1, 0, 2}, {4, 8, 9}, {}, {0.5f, 0.5f, 0.5f}, {});
  const DeepExr back = read_deep_exr(path);
  ASSERT_EQ(back.records.width(), 3);
  ASSERT_EQ(back.records.height(), 1);
  ASSERT_EQ(back.records.total(), 3u);
  const auto p2 = back.records.pixel(2, 0);
  ASSERT_EQ(p2.size(), 2u);
  EXPECT_EQ(p2[0].t0, 8.0f);
  EXPECT_EQ(p2[0].t1, 8.0f);  // ZBack = Z
  EXPECT_EQ(p2[1].t1, 9.0f);
  EXPECT_EQ(p2[1].r, 0.0f);
  EXPECT_EQ(p2[1].accumulated_alpha, 0.75f);
}

TEST(DeepExr, MissingAndTruncatedFilesAreInputErrors) {
  ScratchDir dir;
  const auto missing = dir / "missing.exr";
  EXPECT_TRUE(names(expect_error(ErrorKind::Input, [&] { read_deep_exr(missing); }), missing));
  const auto cut = dir / "cut.exr";
  write_deep_exr(random_records(40, 40, 4), cut, "{}");
  test::truncate_to_half(cut);
  EXPECT_TRUE(names(expect_error(ErrorKind::Input, [&] { read_deep_exr(cut); }), cut));
}

TEST(DeepExr, FlatFileIsInputError) {
  ScratchDir dir;
  const auto flat = dir / "flat.exr";
  write_exr(Image(2, 2), flat, "");
  EXPECT_TRUE(names(expect_error(ErrorKind::Input, [&] { read_deep_exr(flat); }), flat));
}

TEST(DeepExr, WriteIntoMissingDirectoryIsOutputErrorAndLeavesNothing) {
  ScratchDir dir;
  const auto path = dir / "nowhere" / "d.exr";
  const Error e =
      expect_error(ErrorKind::Output, [&] { write_deep_exr(random_records(3, 3, 5), path, ""); });
  EXPECT_TRUE(names(e, path)) << e.what();
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(dir.listing().empty());
}

TEST(DeepExr, FailedCommitLeavesNoTemporary) {
  ScratchDir dir;
  const auto path = dir / "d.exr";
  std::filesystem::create_directories(path / "occupied");
  expect_error(ErrorKind::Output, [&] { write_deep_exr(random_records(3, 3, 6), path, ""); });
  EXPECT_EQ(dir.listing(), std::vector<std::string>{"d.exr"});
}

}  // namespace
}  // namespace dvrdiff::io
