#include "io/png.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "base/error.hpp"
#include "tests/io/io_test_util.hpp"

namespace dvrdiff::io {
namespace {

using test::ScratchDir;
using test::expect_error;
using test::names;

// Values in and out of [0, 1], negative, NaN and infinite, with alpha anywhere.
Image test_image(int w, int h) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.2f, 1.3f);
  Image image(w, h);
  for (Rgba& p : image.pixels()) p = {u(rng), u(rng), u(rng), u(rng)};
  image.at(0, 0) = {std::numeric_limits<float>::quiet_NaN(), 0.5f, 0.5f, 0.5f};
  image.at(1, 0) = {std::numeric_limits<float>::infinity(), 0, 0, 1};
  image.at(2, 0) = {0.1f, 0.2f, 0.3f, std::numeric_limits<float>::quiet_NaN()};
  image.set_channel("depth", std::vector<float>(image.pixel_count(), 3.0f));  // not written
  return image;
}

TEST(Png, PixelsAreCompositedOverBackground) {
  ScratchDir dir;
  const Image image = test_image(21, 9);
  const std::array<float, 3> background = {0.2f, 0.5f, 1.0f};
  write_png(image, background, dir / "a.png", R"({"k": 1})");
  const PngImage back = read_png(dir / "a.png");
  ASSERT_EQ(back.width, 21);
  ASSERT_EQ(back.height, 9);
  ASSERT_EQ(back.rgb.size(), 21u * 9u * 3u);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 21; ++x) {
      const auto expected = to_rgb8_over(image.at(x, y), background);
      const std::size_t i = 3 * image.index(x, y);
      for (int c = 0; c < 3; ++c) ASSERT_EQ(back.rgb[i + c], expected[c]) << x << "," << y;
    }
  EXPECT_EQ(back.spec_json, R"({"k": 1})");
  EXPECT_EQ(dir.listing(), std::vector<std::string>{"a.png"});
}

TEST(Png, LongAndUtf8SpecTextRoundTrips) {
  ScratchDir dir;
  std::string spec = "{\"name\": \"caf\xc3\xa9\", \"pad\": \"";
  spec += std::string(5000, 'x') + "\"}";
  ASSERT_GT(spec.size(), kPngCompressAbove);
  write_png(Image(2, 2), {0, 0, 0}, dir / "a.png", spec);
  EXPECT_EQ(read_png(dir / "a.png").spec_json, spec);
  EXPECT_LT(std::filesystem::file_size(dir / "a.png"), 1000u);  // compressed
  EXPECT_EQ(read_png_header(dir / "a.png").spec_json, spec);
}

TEST(Png, EmptySpecWritesNoText) {
  ScratchDir dir;
  write_png(Image(3, 1), {1, 1, 1}, dir / "a.png", "");
  const PngImage back = read_png(dir / "a.png");
  EXPECT_EQ(back.spec_json, "");
  EXPECT_EQ(back.rgb, std::vector<std::uint8_t>(9, 255));  // transparent over white
}

TEST(Png, EncodedInMemoryAreTheBytesOfTheFile) {
  ScratchDir dir;
  const Image image = test_image(37, 5);
  for (const std::string& spec : {std::string(), std::string("{\"a\": 1}"), std::string(3000, 'y')}) {
    write_png(image, {0.25f, 0.5f, 1}, dir / "a.png", spec);
    std::ifstream in(dir / "a.png", std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(encode_png(image, {0.25f, 0.5f, 1}, spec), file);
  }
  const Error e = expect_error(ErrorKind::Output, [] { encode_png(Image(), {0, 0, 0}, ""); });
  EXPECT_NE(std::string(e.what()).find("empty image"), std::string::npos);
}

TEST(Png, HeaderDescribesRgb8) {
  ScratchDir dir;
  write_png(Image(5, 3), {0, 0, 0}, dir / "a.png", "{}");
  const PngHeader h = read_png_header(dir / "a.png");
  EXPECT_EQ(h.width, 5);
  EXPECT_EQ(h.height, 3);
  EXPECT_EQ(h.bit_depth, 8);
  EXPECT_EQ(h.color_type, "RGB");
  EXPECT_FALSE(h.interlaced);
  EXPECT_EQ(h.spec_json, "{}");
}

TEST(Png, MissingTruncatedAndGarbageFilesAreInputErrors) {
  ScratchDir dir;
  const auto missing = dir / "missing.png";
  EXPECT_TRUE(names(expect_error(ErrorKind::Input, [&] { read_png(missing); }), missing));
  const auto cut = dir / "cut.png";
  write_png(test_image(64, 64), {0, 0, 0}, cut, "{}");
  test::truncate_to_half(cut);
  EXPECT_TRUE(names(expect_error(ErrorKind::Input, [&] { read_png(cut); }), cut));
  const auto garbage = dir / "garbage.png";
  std::ofstream(garbage) << "definitely not a PNG file";
  EXPECT_TRUE(names(expect_error(ErrorKind::Input, [&] { read_png(garbage); }), garbage));
  EXPECT_TRUE(names(expect_error(ErrorKind::Input, [&] { read_png_header(garbage); }), garbage));
}

TEST(Png, WriteIntoMissingDirectoryIsOutputErrorAndLeavesNothing) {
  ScratchDir dir;
  const auto path = dir / "nowhere" / "a.png";
  const Error e = expect_error(ErrorKind::Output, [&] {
    write_png(Image(2, 2), {0, 0, 0}, path, "");
  });
  EXPECT_TRUE(names(e, path)) << e.what();
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(dir.listing().empty());
}

TEST(Png, FailedCommitLeavesNoTemporary) {
  ScratchDir dir;
  const auto path = dir / "a.png";
  std::filesystem::create_directories(path / "occupied");
  expect_error(ErrorKind::Output, [&] { write_png(Image(2, 2), {0, 0, 0}, path, ""); });
  EXPECT_EQ(dir.listing(), std::vector<std::string>{"a.png"});
}

}  // namespace
}  // namespace dvrdiff::io
