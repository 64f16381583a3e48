// Raw and VolPack .den readers, format dispatch and file descriptions. brainsmall.den is
// VolPack's example volume (Debian's libvolpack1-dev); the test skips when it is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "data/den.hpp"
#include "data/raw.hpp"
#include "data/volume_file.hpp"
#include "tests/data/test_util.hpp"

namespace dvrdiff::data {
namespace {

using testing::error_of;
using testing::TempDir;
using testing::write_bytes;

FileParams raw_params(const std::filesystem::path& path, ScalarType type, Dims dims,
                      Endian endian = Endian::Little, std::int64_t header_bytes = 0) {
  FileParams p;
  p.path = path.string();
  p.format = VolumeFormat::Raw;
  p.type = type;
  p.dims = dims;
  p.endian = endian;
  p.header_bytes = header_bytes;
  return p;
}

TEST(Raw, ReadsEveryTypeAndByteOrder) {
  TempDir dir;
  const auto path = dir / "v.raw";
  write_bytes(path, std::string("HDR\x01\x02\x03\xff\x80\x00", 9));
  const Volume u8 = read_raw(raw_params(path, ScalarType::U8, {3, 2, 1}, Endian::Little, 3));
  EXPECT_EQ(u8.at(2, 1, 0), 0.0f);
  EXPECT_EQ(u8.at(0, 1, 0), 255.0f);
  EXPECT_EQ(u8.source_type(), ScalarType::U8);
  EXPECT_EQ(u8.range().max, 255.0f);
  const Volume le = read_raw(raw_params(path, ScalarType::U16, {1, 1, 3}, Endian::Little, 3));
  EXPECT_EQ(le.at(0, 0, 0), float(0x0201));
  EXPECT_EQ(le.at(0, 0, 2), float(0x0080));
  const Volume be = read_raw(raw_params(path, ScalarType::U16, {1, 1, 3}, Endian::Big, 3));
  EXPECT_EQ(be.at(0, 0, 0), float(0x0102));
  EXPECT_EQ(be.at(0, 0, 1), float(0x03ff));
  const Volume i16 = read_raw(raw_params(path, ScalarType::I16, {3, 1, 1}, Endian::Big, 3));
  EXPECT_EQ(i16.at(2, 0, 0), -32768.0f);
  EXPECT_EQ(i16.source_type(), ScalarType::I16);
  // Integer samples stay in their type in memory, whatever the file's byte order.
  EXPECT_EQ(u8.storage_type(), ScalarType::U8);
  EXPECT_EQ(u8.sample_bytes(), 6u);
  EXPECT_EQ(be.storage_type(), ScalarType::U16);
  EXPECT_EQ(i16.storage_type(), ScalarType::I16);

  const float f[2] = {1.5f, -2.25f};
  std::string le_bytes(8, '\0'), be_bytes;
  std::memcpy(le_bytes.data(), f, 8);
  ASSERT_EQ(std::endian::native, std::endian::little);
  for (int n = 0; n < 2; ++n)
    for (int b = 3; b >= 0; --b) be_bytes += le_bytes[4 * n + b];
  write_bytes(path, be_bytes);
  const Volume f32 = read_raw(raw_params(path, ScalarType::F32, {2, 1, 1}, Endian::Big));
  EXPECT_EQ(f32.at(1, 0, 0), -2.25f);
  FileParams p = raw_params(path, ScalarType::F32, {1, 2, 1}, Endian::Big);
  p.spacing = std::array<double, 3>{1, 2, 3};
  p.origin = std::array<double, 3>{4, 5, 6};
  const Volume placed = read_volume(p);
  EXPECT_EQ(placed.spacing()[2], 3.0);
  EXPECT_EQ(placed.origin()[0], 4.0);
}

TEST(Raw, Errors) {
  TempDir dir;
  const auto path = dir / "e.raw";
  write_bytes(path, std::string(10, '\0'));
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(path, ScalarType::U16, {2, 2, 2}));
            }),
            path.string() + ": truncated data: expected 16 bytes, found 10");
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(path, ScalarType::U8, {2, 2, 2}, Endian::Little, 4));
            }),
            path.string() + ": truncated data: expected 8 bytes, found 6");
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(path, ScalarType::U8, {2, 2, 2}));
            }),
            path.string() + ": too much data: expected 8 bytes, found 10");
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(path, ScalarType::U8, {2, 2, 2}, Endian::Little, 20));
            }),
            path.string() + ": truncated data: expected 8 bytes, found 0");
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(path, ScalarType::U8, {1 << 20, 1 << 20, 1 << 20}));
            }),
            path.string() +
                ": dimensions 1048576x1048576x1048576 exceed the limit of 4294967296 "
                "samples");
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(path, ScalarType::U8, {0, 2, 5}));
            }),
            path.string() + ": dimension 0 is 0 (expected at least 1)");
  EXPECT_EQ(error_of(
                [&] {
                  read_volume(raw_params(path, ScalarType::U8, {0, 0, 0}));
                },
                ErrorKind::Spec),
            path.string() +
                ": a raw file needs its sample type and dims (scene.volume.type, "
                "scene.volume.dims), or a file with a header (NRRD, NIfTI, MetaImage, VTK "
                "image data)");
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(dir / "none.raw", ScalarType::U8, {1, 1, 1}));
            }),
            (dir / "none.raw").string() + ": cannot open: no such file");

  std::vector<float> v(6, 0.0f);
  v[4] = INFINITY;
  std::string bytes(24, '\0');
  std::memcpy(bytes.data(), v.data(), 24);
  write_bytes(path, bytes);
  EXPECT_EQ(error_of([&] {
              read_raw(raw_params(path, ScalarType::F32, {2, 3, 1}));
            }),
            path.string() +
                ": sample 4 at (0,2,0) is +Inf (pass allow_nonfinite to accept "
                "non-finite samples)");
  FileParams ok = raw_params(path, ScalarType::F32, {2, 3, 1});
  ok.allow_nonfinite = true;
  EXPECT_TRUE(std::isinf(read_raw(ok).at(0, 2, 0)));
}

// A .den file as VolPack's write_den() writes it, in either byte order.
std::string den_file(Dims dims, const std::string& data, Endian endian, int length_fudge = 0) {
  std::vector<std::int16_t> shorts = {1};
  for (int group = 0; group < 3; ++group) {  // orig, extr, map: min, max, len
    for (int a = 0; a < 3; ++a) shorts.push_back(0);
    for (int a = 0; a < 3; ++a) shorts.push_back(std::int16_t(dims[a] - 1));
    for (int a = 0; a < 3; ++a) shorts.push_back(std::int16_t(dims[a]));
  }
  shorts.push_back(0);  // map_warps
  std::string out;
  auto put = [&](std::uint32_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) {
      const int shift = endian == Endian::Little ? 8 * b : 8 * (bytes - 1 - b);
      out += char((v >> shift) & 0xff);
    }
  };
  for (std::int16_t s : shorts) put(std::uint16_t(s), 2);
  put(std::uint32_t(dims[0] * dims[1] * dims[2] + length_fudge), 4);
  return out + data;
}

TEST(Den, ReadsBothByteOrders) {
  TempDir dir;
  const std::string data("\x00\x10\x20\x30\x40\x50\x60\xf0", 8);
  for (Endian e : {Endian::Little, Endian::Big}) {
    write_bytes(dir / "v.den", den_file({2, 4, 1}, data, e));
    const DenHeader h = read_den_header(dir / "v.den");
    EXPECT_EQ(h.endian, e);
    FileParams p;
    p.path = (dir / "v.den").string();
    const Volume v = read_volume(p);
    EXPECT_EQ(v.dims(), (Dims{2, 4, 1}));
    EXPECT_EQ(v.at(1, 3, 0), 240.0f);
    EXPECT_EQ(v.at(0, 2, 0), 64.0f);
    EXPECT_EQ(v.source_type(), ScalarType::U8);
  }
}

TEST(Den, Errors) {
  TempDir dir;
  const auto path = dir / "bad.den";
  write_bytes(path, den_file({2, 2, 2}, "1234567", Endian::Little));
  FileParams p;
  p.path = path.string();
  EXPECT_EQ(error_of([&] { read_den(p); }),
            path.string() + ": truncated data: expected 8 bytes, found 7");
  write_bytes(path, den_file({2, 2, 2}, "12345678", Endian::Big, 1));
  EXPECT_EQ(error_of([&] { read_den(p); }),
            path.string() +
                ": inconsistent header: map_length 9 is not the product of map_len "
                "2x2x2");
  write_bytes(path, den_file({2, -2, 2}, "12345678", Endian::Little));
  EXPECT_EQ(error_of([&] { read_den(p); }),
            path.string() + ": dimension 1 is -2 (expected at least 1)");
  write_bytes(path, std::string("\x02\x00", 2) + std::string(80, '.'));
  EXPECT_EQ(error_of([&] { read_den(p); }),
            path.string() + ": not a .den file (map_version is neither 1 nor its byte swap)");
  write_bytes(path, den_file({2, 2, 2}, "", Endian::Little).substr(0, 40));
  EXPECT_EQ(error_of([&] { read_den(p); }),
            path.string() + ": truncated header: expected 62 bytes, found 40");
  write_bytes(path, "\x01");
  EXPECT_EQ(error_of([&] { read_den(p); }),
            path.string() + ": not a .den file (shorter than its 2-byte magic number)");
}

TEST(Den, BrainsmallLoads) {
  const std::filesystem::path path = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not installed";
  FileParams p;
  p.path = path.string();
  const Volume v = read_volume(p);
  EXPECT_EQ(v.dims(), (Dims{128, 128, 84}));
  EXPECT_EQ(v.source_type(), ScalarType::U8);
  EXPECT_EQ(v.storage_type(), ScalarType::U8);  // a quarter of float32's memory
  EXPECT_EQ(v.sample_bytes(), std::size_t(128 * 128 * 84));
  // Independently: the samples are the last 128*128*84 bytes, after a 62-byte header.
  const std::string bytes = testing::read_bytes(path);
  ASSERT_EQ(bytes.size(), 62u + 128 * 128 * 84);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + 62;
  const auto [lo, hi] = std::minmax_element(data, data + 128 * 128 * 84);
  EXPECT_EQ(v.range().min, float(*lo));
  EXPECT_EQ(v.range().max, float(*hi));
  EXPECT_LT(*lo, *hi);
  for (int idx : {0, 1000, 128 * 128 * 42 + 64 * 128 + 64, 128 * 128 * 84 - 1})
    EXPECT_EQ(v.value(std::size_t(idx)), float(data[idx])) << idx;
  EXPECT_EQ(describe_format(inspect_volume_file(p)),
            "VolPack .den, uint8, little endian, raw, 62 header bytes, 128x128x84, spacing 1 1 1, "
            "origin 0 0 0");
}

TEST(VolumeFile, FormatByExtension) {
  FileParams p;
  p.path = "a/b.NRRD";
  EXPECT_EQ(resolve_volume_format(p), VolumeFormat::Nrrd);
  p.path = "a/b.nhdr";
  EXPECT_EQ(resolve_volume_format(p), VolumeFormat::Nrrd);
  p.path = "b.den";
  EXPECT_EQ(resolve_volume_format(p), VolumeFormat::Den);
  p.path = "b.vol";
  EXPECT_EQ(resolve_volume_format(p), VolumeFormat::Raw);
  p.format = VolumeFormat::Nrrd;
  EXPECT_EQ(resolve_volume_format(p), VolumeFormat::Nrrd);
}

TEST(VolumeFile, DescribesRawFiles) {
  TempDir dir;
  FileParams p = raw_params(dir / "x.raw", ScalarType::I16, {4, 5, 6}, Endian::Big, 128);
  const VolumeFileInfo info = inspect_volume_file(p);
  EXPECT_EQ(info.format, VolumeFormat::Raw);
  EXPECT_EQ(describe_format(info),
            "raw, int16, big endian, raw, 128 header bytes, 4x5x6, spacing 1 1 1, origin 0 0 0");
  p.dims = {0, 0, 0};
  EXPECT_EQ(error_of([&] { inspect_volume_file(p); }, ErrorKind::Spec),
            p.path +
                ": a raw file needs its sample type and dims (scene.volume.type, "
                "scene.volume.dims)");
}

}  // namespace
}  // namespace dvrdiff::data
