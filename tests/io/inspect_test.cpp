#include "io/inspect.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "base/error.hpp"
#include "io/deep_exr.hpp"
#include "io/exr.hpp"
#include "io/png.hpp"
#include "tests/io/io_test_util.hpp"

namespace dvrdiff::io {
namespace {

using test::ScratchDir;

std::vector<std::string> channel_names(const FileInfo& info) {
  std::vector<std::string> names;
  for (const auto& c : info.channels) names.push_back(c.name);
  return names;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Inspect, FlatExr) {
  ScratchDir dir;
  Image image(7, 5);
  image.set_channel("NS_0.75", std::vector<float>(35, 1.0f));
  write_exr(image, dir / "a.exr", R"({"a": 1})");
  const FileInfo info = inspect_image_file(dir / "a.exr");
  EXPECT_EQ(info.kind, FileKind::FlatExr);
  EXPECT_EQ(info.width, 7);
  EXPECT_EQ(info.height, 5);
  EXPECT_EQ(channel_names(info), (std::vector<std::string>{"A", "B", "G", "NS_0.75", "R"}));
  for (const auto& c : info.channels) EXPECT_EQ(c.type, "FLOAT");
  EXPECT_EQ(info.compression, "ZIP");
  EXPECT_EQ(info.layout, "scanlineimage");
  EXPECT_EQ(info.spec_json, R"({"a": 1})");
  EXPECT_EQ(info.writer_version, writer_version());
  EXPECT_FALSE(info.samples.has_value());
  const std::string text = format_file_info(info);
  EXPECT_TRUE(contains(text, "kind: flat EXR")) << text;
  EXPECT_TRUE(contains(text, "size: 7 x 5")) << text;
  EXPECT_TRUE(contains(text, "NS_0.75 FLOAT")) << text;
  EXPECT_TRUE(contains(text, R"({"a": 1})")) << text;
}

TEST(Inspect, DeepExrSampleCounts) {
  ScratchDir dir;
  // counts 0, 3, 0, 1, 5, 0 over 3 x 2 pixels
  const std::vector<std::uint32_t> counts = {0, 3, 0, 1, 5, 0};
  const SampleRecords records =
      SampleRecords::from_counts(3, 2, counts, std::vector<SampleRecord>(9));
  write_deep_exr(records, dir / "d.exr", "");
  const FileInfo info = inspect_image_file(dir / "d.exr");
  EXPECT_EQ(info.kind, FileKind::DeepExr);
  EXPECT_EQ(info.width, 3);
  EXPECT_EQ(info.height, 2);
  EXPECT_EQ(info.compression, "ZIPS");
  EXPECT_EQ(info.layout, "deepscanline");
  EXPECT_EQ(info.channels.size(), 10u);
  EXPECT_EQ(info.spec_json, "");
  ASSERT_TRUE(info.samples.has_value());
  EXPECT_EQ(info.samples->total, 9u);
  EXPECT_EQ(info.samples->min, 0u);
  EXPECT_EQ(info.samples->max, 5u);
  EXPECT_DOUBLE_EQ(info.samples->mean, 1.5);
  EXPECT_EQ(info.samples->empty_pixels, 3u);
  for (const auto& c : info.channels) EXPECT_EQ(c.type, c.name == "source" ? "UINT" : "FLOAT");
  const std::string text = format_file_info(info);
  EXPECT_TRUE(contains(text, "kind: deep EXR")) << text;
  EXPECT_TRUE(contains(text,
                       "samples: 9 total; per pixel min 0, max 5, mean 1.500; 3 pixels "
                       "without samples"))
      << text;
  EXPECT_TRUE(contains(text, "spec: none")) << text;
}

TEST(Inspect, Png) {
  ScratchDir dir;
  write_png(Image(4, 6), {0, 0, 0}, dir / "a.png", "{}");
  const FileInfo info = inspect_image_file(dir / "a.png");
  EXPECT_EQ(info.kind, FileKind::Png);
  EXPECT_EQ(info.width, 4);
  EXPECT_EQ(info.height, 6);
  EXPECT_EQ(channel_names(info), (std::vector<std::string>{"R", "G", "B"}));
  for (const auto& c : info.channels) EXPECT_EQ(c.type, "UINT8");
  EXPECT_EQ(info.spec_json, "{}");
  EXPECT_FALSE(info.samples.has_value());
  EXPECT_TRUE(contains(format_file_info(info), "kind: PNG (RGB)"));
}

TEST(Inspect, DetectsByContentNotExtension) {
  ScratchDir dir;
  write_png(Image(2, 2), {0, 0, 0}, dir / "looks_like.exr", "");
  EXPECT_EQ(inspect_image_file(dir / "looks_like.exr").kind, FileKind::Png);
}

TEST(Inspect, UnknownMissingAndTruncatedFilesAreInputErrors) {
  ScratchDir dir;
  std::ofstream(dir / "x.txt") << "hello";
  const auto cut = dir / "cut.exr";
  write_deep_exr(SampleRecords::from_counts(2, 1, std::vector<std::uint32_t>{1, 1},
                                            std::vector<SampleRecord>(2)),
                 cut, "");
  std::filesystem::resize_file(cut, 20);  // magic intact, header cut
  for (const auto& path : {dir / "x.txt", dir / "missing.png", cut}) {
    try {
      inspect_image_file(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
      EXPECT_TRUE(contains(e.what(), path.string())) << e.what();
    }
  }
}

}  // namespace
}  // namespace dvrdiff::io
