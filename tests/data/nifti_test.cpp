// The NIfTI reader on files written by tests/data/volume_writers: both versions, both byte
// orders, every datatype read, gzip, pairs, scaling, placement, and every refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <tuple>

#include "data/nifti.hpp"
#include "data/volume_file.hpp"
#include "tests/data/test_util.hpp"
#include "tests/data/volume_writers.hpp"

namespace dvrdiff::data {
namespace {

using testing::error_of;
using testing::NiftiHeader;
using testing::TempDir;
using testing::write_bytes;

using testing::kSampleTypes;
using testing::values_of;


ScalarType source_of(const std::string& type) {
  if (type == "uint8") return ScalarType::U8;
  if (type == "uint16") return ScalarType::U16;
  if (type == "int8" || type == "int16") return ScalarType::I16;
  return ScalarType::F32;
}

FileParams params_of(const std::filesystem::path& path) {
  FileParams p;
  p.path = path.string();
  return p;
}

NiftiHeader placed(const std::string& type, int version, bool big) {
  NiftiHeader h;
  h.version = version;
  h.big = big;
  h.datatype = testing::nifti_datatype(type);
  h.pixdim = {1, 0.5, -1.25, 3};  // a negative pixdim is read as its magnitude
  h.sform_code = 1;
  h.srow = {{{0.5, 0, 0, -1}, {0, 1.25, 0, 0.1}, {0, 0, 3, 7}}};
  return h;
}

TEST(Nifti, ReadsEveryTypeInBothVersionsAndByteOrders) {
  TempDir dir;
  for (int version : {1, 2})
    for (bool big : {false, true})
      for (const std::string type : kSampleTypes) {
        SCOPED_TRACE("NIfTI-" + std::to_string(version) + (big ? " big " : " little ") + type);
        const auto path = dir / "v.nii";
        const std::vector<double> values = values_of(type);
        write_bytes(path, testing::nifti_header(placed(type, version, big)) +
                              testing::encode_values(values, type, big));
        const Volume v = read_volume(params_of(path));
        ASSERT_EQ(v.dims(), (Dims{3, 2, 2}));
        for (std::size_t n = 0; n < values.size(); ++n)
          EXPECT_EQ(v.value(std::size_t(n)), static_cast<float>(values[n])) << n;
        EXPECT_EQ(v.source_type(), source_of(type));
        EXPECT_EQ(v.storage_type(), source_of(type));  // in memory as the source type
        EXPECT_EQ(v.spacing(), (std::array<double, 3>{0.5, 1.25, 3}));
        EXPECT_EQ(v.origin()[0], -1.0);
        EXPECT_EQ(v.origin()[1], version == 1 ? double(0.1f) : 0.1);  // NIfTI-1 stores floats
        EXPECT_EQ(v.origin()[2], 7.0);
        const VolumeFileInfo info = inspect_volume_file(params_of(path));
        EXPECT_EQ(info.format, VolumeFormat::Nifti);
        EXPECT_EQ(info.dims, v.dims());
        EXPECT_EQ(info.type, v.source_type());
        EXPECT_TRUE(info.notes.empty());
      }
  write_bytes(dir / "d.nii", testing::nifti_header(placed("int32", 2, true)) +
                                 testing::encode_values(values_of("int32"), "int32", true));
  EXPECT_EQ(describe_format(inspect_volume_file(params_of(dir / "d.nii"))),
            "NIfTI-2, single file, int32 read as float32, big endian, raw, 544 header bytes, "
            "3x2x2, spacing 0.5 1.25 3, origin -1 0.1 7");
}

TEST(Nifti, ReadsGzipAndHeaderImagePairs) {
  TempDir dir;
  const std::vector<double> values = values_of("int16");
  const std::string data = testing::encode_values(values, "int16", false);
  NiftiHeader h = placed("int16", 1, false);
  write_bytes(dir / "v.nii.gz", testing::gzip_bytes(testing::nifti_header(h) + data));
  const Volume gz = read_volume(params_of(dir / "v.nii.gz"));
  EXPECT_EQ(gz.value(std::size_t(0)), -32768.0f);
  EXPECT_EQ(gz.value(std::size_t(11)), 4099.0f);
  EXPECT_EQ(inspect_volume_file(params_of(dir / "v.nii.gz")).encoding, "gzip");

  h.pair = true;
  write_bytes(dir / "p.hdr", testing::nifti_header(h));
  write_bytes(dir / "p.img", data);
  for (const char* name : {"p.hdr", "p.img"}) {
    FileParams p = params_of(dir / name);
    p.format = VolumeFormat::Nifti;
    const Volume v = read_volume(p);
    EXPECT_EQ(v.value(std::size_t(1)), 32767.0f) << name;
    EXPECT_EQ(describe_format(inspect_volume_file(p)),
              "NIfTI-1, header and image pair (data in p.img), int16, little endian, raw, "
              "3x2x2, spacing 0.5 1.25 3, origin -1 0.10000000149011612 7")
        << name;
  }
  h.vox_offset = 4;  // a pair's vox_offset is the offset into the .img
  write_bytes(dir / "p.hdr", testing::nifti_header(h));
  write_bytes(dir / "p.img", "skip" + data);
  EXPECT_EQ(read_volume(params_of(dir / "p.hdr")).value(std::size_t(11)), 4099.0f);
}

TEST(Nifti, AppliesSlopeAndInterceptUnlessTheyAreTheIdentity) {
  TempDir dir;
  const auto path = dir / "s.nii";
  const std::vector<double> values = values_of("int16");
  NiftiHeader h = placed("int16", 1, false);
  h.scl_slope = 0.5;
  h.scl_inter = -3;
  write_bytes(path, testing::nifti_header(h) + testing::encode_values(values, "int16", false));
  const Volume v = read_volume(params_of(path));
  for (std::size_t n = 0; n < values.size(); ++n)
    EXPECT_EQ(v.value(std::size_t(n)), static_cast<float>(values[n] * 0.5 - 3)) << n;
  EXPECT_EQ(v.source_type(), ScalarType::F32);
  EXPECT_EQ(v.storage_type(), ScalarType::F32);  // scaled samples are float32
  EXPECT_NE(describe_format(inspect_volume_file(params_of(path)))
                .find("int16 scaled to float32 (slope 0.5, intercept -3)"),
            std::string::npos);
  // No scaling: slope 0, NaN, or (1, 0); a NaN intercept with a slope counts as 0.
  for (auto [slope, inter, expect_scaled] :
       std::vector<std::tuple<double, double, bool>>{{0, 5, false},
                                                     {NAN, 5, false},
                                                     {1, 0, false},
                                                     {2, NAN, true}}) {
    h.scl_slope = slope;
    h.scl_inter = inter;
    write_bytes(path, testing::nifti_header(h) + testing::encode_values(values, "int16", false));
    const Volume s = read_volume(params_of(path));
    EXPECT_EQ(s.source_type(), expect_scaled ? ScalarType::F32 : ScalarType::I16) << slope;
    EXPECT_EQ(s.value(std::size_t(1)), expect_scaled ? 65534.0f : 32767.0f) << slope;
  }
  h.scl_slope = 1e35;
  h.scl_inter = 0;
  write_bytes(path, testing::nifti_header(h) + testing::encode_values(values, "int16", false));
  EXPECT_EQ(error_of([&] { read_volume(params_of(path)); }),
            path.string() +
                ": sample 0 at (0,0,0) is -3.276800134081671e+39 after scaling, beyond the "
                "float32 range (expected a magnitude of at most 3.4028234663852886e+38)");
}

TEST(Nifti, PlacesTheGridByTheSformElseTheQformAndNotesRotations) {
  TempDir dir;
  const auto path = dir / "q.nii";
  const std::string data = testing::encode_values(values_of("uint8"), "uint8", false);
  auto read_info = [&](const NiftiHeader& h) {
    write_bytes(path, testing::nifti_header(h) + data);
    return inspect_volume_file(params_of(path));
  };
  NiftiHeader h = placed("uint8", 2, false);
  h.qform_code = 1;
  h.qoffset = {9, 9, 9};
  EXPECT_EQ(read_info(h).origin, (std::array<double, 3>{-1, 0.1, 7}));  // the sform wins
  h.sform_code = 0;
  EXPECT_EQ(read_info(h).origin, (std::array<double, 3>{9, 9, 9}));
  EXPECT_TRUE(read_info(h).notes.empty());
  h.qform_code = 0;
  EXPECT_EQ(read_info(h).origin, (std::array<double, 3>{0, 0, 0}));
  h.qform_code = 1;
  h.quatern = {0, 0, 1};  // 180 degrees about z
  VolumeFileInfo info = read_info(h);
  ASSERT_EQ(info.notes.size(), 1u);
  EXPECT_EQ(info.notes[0],
            "the qform is not axis-aligned (a rotation or a flip): the grid is placed "
            "axis-aligned at its offset with spacing |pixdim|, the rotation ignored");
  EXPECT_EQ(info.spacing, (std::array<double, 3>{0.5, 1.25, 3}));
  h.quatern = {0, 0, 0};
  h.pixdim[0] = -1;  // qfac: z flipped
  EXPECT_EQ(read_info(h).notes.size(), 1u);
  h = placed("uint8", 1, false);
  h.srow = {{{-0.5, 0, 0, 10}, {0, 1.25, 0, 0}, {0, 0, 3, 0}}};  // LAS
  info = read_info(h);
  EXPECT_EQ(info.origin[0], 10.0);
  ASSERT_EQ(info.notes.size(), 1u);
  EXPECT_EQ(info.notes[0].substr(0, 34), "the sform is not axis-aligned (a r");
}

TEST(Nifti, ReadsTrailingAxesOfSizeOneAndRefusesOtherShapes) {
  TempDir dir;
  const auto path = dir / "d.nii";
  const std::string data = testing::encode_values(values_of("uint8"), "uint8", false);
  auto error_with = [&](std::vector<std::int64_t> dim, int version = 1, std::string bytes = "") {
    NiftiHeader h = placed("uint8", version, false);
    h.dim = std::move(dim);
    write_bytes(path, testing::nifti_header(h) + (bytes.empty() ? data : bytes));
    return error_of([&] { read_volume(params_of(path)); });
  };
  NiftiHeader h = placed("uint8", 1, false);
  h.dim = {5, 3, 2, 2, 1, 1};
  write_bytes(path, testing::nifti_header(h) + data);
  EXPECT_EQ(read_volume(params_of(path)).dims(), (Dims{3, 2, 2}));
  const std::string f = path.string() + ": ";
  EXPECT_EQ(error_with({4, 3, 2, 1, 2}),
            f + "dim[4] is 2 in a 4-D image (expected a 3-D volume: dim[0] 3, or more with every "
                "further dim 1)");
  EXPECT_EQ(error_with({2, 3, 4}), f + "dim[0] is 2: a 2-D image (expected 3: dvrdiff reads 3-D "
                                       "scalar volumes)");
  EXPECT_EQ(error_with({9, 3, 2, 2}), f + "dim[0] is 9 (expected 1 to 7 dimensions)");
  EXPECT_EQ(error_with({3, 3, 0, 2}), f + "dim[2] is 0 (expected >= 1)");
  EXPECT_EQ(error_with({3, 3, -2, 2}), f + "dim[2] is -2 (expected >= 1)");
  EXPECT_EQ(error_with({3, 30000, 30000, 30000}),
            f + "dimensions 30000x30000x30000 exceed the limit of 4294967296 samples");
  EXPECT_EQ(error_with({3, 4000000000, 4000000000, 4000000000}, 2),
            f + "dimensions 4000000000x4000000000x4000000000 exceed the limit of 4294967296 "
                "samples");
  EXPECT_EQ(error_with({3, 1000, 1000, 1000}, 2),
            f + "truncated data: expected 1000000000 bytes, found 12");
}

TEST(Nifti, HeaderErrorsNameTheFieldAndWhatWasExpected) {
  TempDir dir;
  const auto path = dir / "e.nii";
  const std::string f = path.string() + ": ";
  const std::string data = testing::encode_values(values_of("uint8"), "uint8", false);
  auto error_with = [&](const std::function<void(NiftiHeader&)>& change, std::string bytes) {
    NiftiHeader h = placed("uint8", 1, false);
    change(h);
    write_bytes(path, testing::nifti_header(h) + bytes);
    return error_of([&] { read_nifti(params_of(path)); });
  };
  auto none = [](NiftiHeader&) {};
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.datatype = 128; }, data),
            f + "datatype 128 (RGB24) is not read (expected uint8, int8, uint16, int16, uint32, "
                "int32, float32 or float64)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.datatype = 1024; }, data),
            f + "datatype 1024 (int64) is not read (expected uint8, int8, uint16, int16, uint32, "
                "int32, float32 or float64)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.datatype = 3; }, data),
            f + "unknown datatype 3 (expected uint8, int8, uint16, int16, uint32, int32, float32 "
                "or float64)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.bitpix = 16; }, data),
            f + "bitpix 16 does not match datatype 2 (uint8: expected 8)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.pixdim[2] = 0; }, data),
            f + "pixdim[2] is 0 (expected a finite spacing != 0; scene.volume.spacing can give one)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.pixdim[3] = INFINITY; }, data),
            f + "pixdim[3] is inf (expected a finite spacing != 0; scene.volume.spacing can give one)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.vox_offset = 300; }, data),
            f + "vox_offset 300 (expected a whole number of bytes >= 352 in a single-file NIfTI)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.vox_offset = 352.5; }, data),
            f + "vox_offset 352.5 (expected a whole number of bytes >= 352 in a single-file NIfTI)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.srow[1][3] = NAN; }, data),
            f + "srow_y[3] is nan (expected a finite origin)");
  EXPECT_EQ(error_with([](NiftiHeader& h) { h.sizeof_hdr = 349; }, data),
            f + "not a NIfTI file (sizeof_hdr is 349, expected 348 for NIfTI-1 or 540 for NIfTI-2, "
                "in either byte order)");
  EXPECT_EQ(error_with(none, data.substr(0, 10)), f + "truncated data: expected 12 bytes, found 10");
  EXPECT_EQ(error_with(none, data + "x"), f + "too much data: expected 12 bytes, found 13");
  // Parameters: spacing given by the spec stands in for a pixdim of 0.
  FileParams p = params_of(path);
  p.spacing = std::array<double, 3>{1, 2, 3};
  error_with([](NiftiHeader& h) { h.pixdim[1] = 0; }, data);
  EXPECT_EQ(read_nifti(p).spacing()[1], 2.0);

  const std::string header = testing::nifti_header(placed("uint8", 1, false));
  std::string analyze = header;
  analyze.replace(344, 4, std::string(4, '\0'));
  write_bytes(path, analyze + data);
  EXPECT_EQ(error_of([&] { read_nifti(params_of(path)); }),
            f + "an Analyze 7.5 header, not NIfTI (no \"n+1\" or \"ni1\" magic at byte 344)");
  write_bytes(path, header.substr(0, 200));
  EXPECT_EQ(error_of([&] { read_nifti(params_of(path)); }),
            f + "truncated header: expected 348 bytes, found 200");
  write_bytes(path, "\x5c\x01");
  EXPECT_EQ(error_of([&] { read_nifti(params_of(path)); }),
            f + "not a NIfTI file (shorter than its 4-byte sizeof_hdr)");
  EXPECT_EQ(error_of([&] { read_nifti(params_of(dir / "none.nii")); }),
            (dir / "none.nii").string() + ": cannot open: no such file");

  std::vector<double> nan_values(12, 1.0);
  nan_values[4] = NAN;
  NiftiHeader h = placed("float64", 1, false);
  write_bytes(path, testing::nifti_header(h) + testing::encode_values(nan_values, "float64", false));
  EXPECT_EQ(error_of([&] { read_nifti(params_of(path)); }),
            f + "sample 4 at (1,1,0) is NaN (pass allow_nonfinite to accept non-finite samples)");
  nan_values[4] = 1e300;
  write_bytes(path, testing::nifti_header(h) + testing::encode_values(nan_values, "float64", false));
  EXPECT_EQ(error_of([&] { read_nifti(params_of(path)); }),
            f + "sample 4 at (1,1,0) is 1e+300, beyond the float32 range "
                "(expected a magnitude of at most 3.4028234663852886e+38)");
}

TEST(Nifti, CompressedAndPairErrors) {
  TempDir dir;
  const std::string data = testing::encode_values(values_of("uint8"), "uint8", false);
  NiftiHeader h = placed("uint8", 1, false);
  const std::string file = testing::nifti_header(h) + data;
  const auto gz = dir / "c.nii.gz";
  std::string zipped = testing::gzip_bytes(testing::nifti_header(h) + data.substr(0, 6));
  write_bytes(gz, zipped);
  EXPECT_EQ(error_of([&] { read_nifti(params_of(gz)); }),
            gz.string() + ": truncated data: expected 12 bytes, found 6 after decompression");
  zipped = testing::gzip_bytes(file);
  write_bytes(gz, zipped.substr(0, zipped.size() - 12));
  EXPECT_NE(error_of([&] { read_nifti(params_of(gz)); }).find("(the gzip stream is cut short)"),
            std::string::npos);
  zipped[zipped.size() - 8] ^= 0x55;  // the CRC
  write_bytes(gz, zipped);
  EXPECT_EQ(error_of([&] { read_nifti(params_of(gz)); }),
            gz.string() + ": gzip data is corrupt (zlib: incorrect data check)");
  write_bytes(gz, testing::gzip_bytes(file + "more"));
  EXPECT_EQ(error_of([&] { read_nifti(params_of(gz)); }),
            gz.string() + ": too much data: expected 12 bytes after decompression, found more");

  h.pair = true;
  write_bytes(dir / "p.hdr", testing::nifti_header(h));
  EXPECT_EQ(error_of([&] { read_nifti(params_of(dir / "p.hdr")); }),
            (dir / "p.img").string() + ": cannot open: no such file");
  EXPECT_EQ(error_of([&] { read_nifti(params_of(dir / "q.img")); }),
            (dir / "q.hdr").string() + ": cannot open: no such file");
  h.vox_offset = -4;
  write_bytes(dir / "p.hdr", testing::nifti_header(h));
  EXPECT_EQ(error_of([&] { read_nifti(params_of(dir / "p.hdr")); }),
            (dir / "p.hdr").string() + ": vox_offset -4 (expected a whole number of bytes >= 0)");
}

}  // namespace
}  // namespace dvrdiff::data
