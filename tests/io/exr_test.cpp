#include "io/exr.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <half.h>

#include <fstream>

#include "base/error.hpp"
#include "io/deep_exr.hpp"
#include "tests/io/io_test_util.hpp"

namespace dvrdiff::io {
namespace {

using test::ScratchDir;
using test::expect_error;
using test::names;

Image tricky_image(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  Image image(w, h);
  for (Rgba& p : image.pixels())
    p = {test::tricky_float(rng), test::tricky_float(rng), test::tricky_float(rng),
         test::tricky_float(rng)};
  // Deliberately not in EXR's (sorted) channel order.
  for (const char* name : {"NS_0.75", "Corr", "depth"}) {
    std::vector<float> values(image.pixel_count());
    for (float& v : values) v = test::tricky_float(rng);
    image.set_channel(name, std::move(values));
  }
  return image;
}

TEST(Exr, RoundTripIsBitExact) {
  ScratchDir dir;
  const Image image = tricky_image(37, 23, 1);
  const std::string spec = R"({"renderer": "raycast", "step": 0.5, "name": "caf\u00e9 é"})";
  write_exr(image, dir / "a.exr", spec);
  const ExrImage back = read_exr(dir / "a.exr");
  EXPECT_TRUE(test::images_bitwise_equal(image, back.image));
  EXPECT_EQ(back.spec_json, spec);
  EXPECT_EQ(dir.listing(), std::vector<std::string>{"a.exr"});  // no temporary left
}

TEST(Exr, TopRowIsFirstScanline) {
  ScratchDir dir;
  Image image(2, 3);
  image.at(1, 0) = {1, 2, 3, 1};
  write_exr(image, dir / "a.exr", "");
  Imf::InputFile file((dir / "a.exr").c_str());
  EXPECT_EQ(file.header().lineOrder(), Imf::INCREASING_Y);
  EXPECT_EQ(file.header().dataWindow().min, Imath::V2i(0, 0));
  EXPECT_EQ(file.header().dataWindow().max, Imath::V2i(1, 2));
  std::vector<float> r(6);
  Imf::FrameBuffer fb;
  fb.insert("R", Imf::Slice::Make(Imf::FLOAT, r.data(), file.header().dataWindow()));
  file.setFrameBuffer(fb);
  file.readPixels(0, 2);
  EXPECT_EQ(r, (std::vector<float>{0, 1, 0, 0, 0, 0}));
}

TEST(Exr, LayoutChannelsCompressionAttributes) {
  ScratchDir dir;
  write_exr(tricky_image(4, 4, 2), dir / "a.exr", "{}", "9.9.9");
  Imf::InputFile file((dir / "a.exr").c_str());
  const Imf::Header& h = file.header();
  EXPECT_EQ(h.compression(), Imf::ZIP_COMPRESSION);
  std::vector<std::string> names;
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    names.push_back(it.name());
    EXPECT_EQ(it.channel().type, Imf::FLOAT) << it.name();
  }
  EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "Corr", "G", "NS_0.75", "R", "depth"}));
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>(kSpecAttribute).value(), "{}");
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>(kVersionAttribute).value(), "9.9.9");
}

TEST(Exr, EmptySpecWritesNoAttributeAndDefaultVersion) {
  ScratchDir dir;
  write_exr(Image(3, 2), dir / "a.exr", "");
  Imf::InputFile file((dir / "a.exr").c_str());
  EXPECT_EQ(file.header().find(kSpecAttribute), file.header().end());
  EXPECT_STREQ(writer_version(), "0.1.0");
  EXPECT_EQ(file.header().typedAttribute<Imf::StringAttribute>(kVersionAttribute).value(),
            writer_version());
  EXPECT_EQ(read_exr(dir / "a.exr").spec_json, "");
}

TEST(Exr, ForeignFileMissingChannelsReadsWithDefaults) {
  ScratchDir dir;
  const auto path = dir / "foreign.exr";
  {
    Imf::Header header(2, 1);
    header.channels().insert("G", Imf::Channel(Imf::HALF));
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    std::vector<half> g = {half(0.5f), half(-2.0f)};
    std::vector<float> y = {7.0f, 8.0f};
    Imf::FrameBuffer fb;
    fb.insert("G", Imf::Slice::Make(Imf::HALF, g.data(), header.dataWindow()));
    fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, y.data(), header.dataWindow()));
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(1);
  }
  const ExrImage back = read_exr(path);
  EXPECT_EQ(back.image.at(0, 0), (Rgba{0, 0.5f, 0, 1}));
  EXPECT_EQ(back.image.at(1, 0), (Rgba{0, -2.0f, 0, 1}));
  ASSERT_EQ(back.image.channels().size(), 1u);
  EXPECT_EQ(back.image.channels()[0].name, "Y");
  EXPECT_EQ(back.image.channels()[0].values, (std::vector<float>{7, 8}));
  EXPECT_EQ(back.spec_json, "");
}

TEST(Exr, MissingFileIsInputErrorNamingFile) {
  ScratchDir dir;
  const auto path = dir / "nothing.exr";
  const Error e = expect_error(ErrorKind::Input, [&] { read_exr(path); });
  EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
}

TEST(Exr, TruncatedFileIsInputErrorNamingFile) {
  ScratchDir dir;
  const auto path = dir / "cut.exr";
  write_exr(tricky_image(64, 64, 3), path, "{}");
  test::truncate_to_half(path);
  const Error e = expect_error(ErrorKind::Input, [&] { read_exr(path); });
  EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
}

TEST(Exr, GarbageAndDeepFilesAreInputErrors) {
  ScratchDir dir;
  const auto garbage = dir / "garbage.exr";
  std::ofstream(garbage) << "not an image at all";
  const Error e = expect_error(ErrorKind::Input, [&] { read_exr(garbage); });
  EXPECT_NE(std::string(e.what()).find(garbage.string()), std::string::npos) << e.what();
  const auto deep = dir / "deep.exr";
  write_deep_exr(SampleRecords(2, 2), deep, "");
  expect_error(ErrorKind::Input, [&] { read_exr(deep); });
}

TEST(Exr, WriteIntoMissingDirectoryIsOutputErrorAndLeavesNothing) {
  ScratchDir dir;
  const auto path = dir / "no" / "such" / "a.exr";
  const Error e = expect_error(ErrorKind::Output, [&] { write_exr(Image(2, 2), path, ""); });
  EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(dir.listing().empty());
}

TEST(Exr, FailedCommitLeavesNoTemporary) {
  ScratchDir dir;
  // The target is a non-empty directory: the data is written, the rename fails.
  const auto path = dir / "a.exr";
  std::filesystem::create_directories(path / "occupied");
  expect_error(ErrorKind::Output, [&] { write_exr(Image(2, 2), path, ""); });
  EXPECT_EQ(dir.listing(), std::vector<std::string>{"a.exr"});
  EXPECT_TRUE(std::filesystem::is_directory(path / "occupied"));
}

TEST(Exr, FailedWriteLeavesNoTargetAndNoTemporary) {
  ScratchDir dir;
  const auto path = dir / "a.exr";
  Image image(2, 2);
  image.set_channel(std::string(300, 'x'), std::vector<float>(4));  // too long for EXR
  const Error e = expect_error(ErrorKind::Output, [&] { write_exr(image, path, ""); });
  EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(dir.listing().empty());
}

}  // namespace
}  // namespace dvrdiff::io
