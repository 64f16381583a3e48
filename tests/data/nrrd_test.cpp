// NRRD reading and writing: bit-exact round trips for every type and encoding, detached
// headers, and the message of every header and data error.
#include "data/nrrd.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "data/volume_file.hpp"
#include "tests/data/test_util.hpp"
#include "tests/support/enum_table_check.hpp"

namespace dvrdiff::data {
namespace {

using testing::error_of;
using testing::read_bytes;
using testing::sample_volume;
using testing::TempDir;
using testing::write_bytes;

void expect_same(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.dims(), b.dims());
  EXPECT_EQ(a.spacing(), b.spacing());
  EXPECT_EQ(a.origin(), b.origin());
  EXPECT_EQ(a.source_type(), b.source_type());
  ASSERT_EQ(a.sample_count(), b.sample_count());
  for (std::size_t n = 0; n < std::size_t(a.sample_count()); ++n)
    ASSERT_EQ(std::bit_cast<std::uint32_t>(a.value(n)), std::bit_cast<std::uint32_t>(b.value(n)))
        << "sample " << n;
}

FileParams params_for(const std::filesystem::path& path) {
  FileParams p;
  p.path = path.string();
  return p;
}

Volume read(const std::filesystem::path& path, bool allow_nonfinite = false) {
  FileParams p = params_for(path);
  p.allow_nonfinite = allow_nonfinite;
  return read_volume(p);
}

std::string gzip_bytes(const std::string& data) {
  z_stream zs{};
  deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&zs, uLong(data.size())) + 32, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = uInt(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

// A header with the usual fields for a uint8 2x2x2 volume; `extra` replaces or adds lines.
std::string header(const std::string& fields) { return "NRRD0004\n" + fields + "\n"; }
const std::string kU8Fields = "type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";
const std::string kEightBytes = std::string("\x01\x02\x03\x04\x05\x06\x07\x08", 8);

TEST(Nrrd, RoundTripsEveryTypeAndEncodingBitExactly) {
  TempDir dir;
  for (ScalarType type : {ScalarType::U8, ScalarType::U16, ScalarType::I16, ScalarType::F32})
    for (NrrdEncoding enc : {NrrdEncoding::Raw, NrrdEncoding::Gzip}) {
      SCOPED_TRACE(std::string(enum_name<ScalarType>(kScalarTypes, type)) + " " +
                   std::string(enum_name<NrrdEncoding>(kNrrdEncodings, enc)));
      const Volume v = sample_volume(type);
      const auto path = dir / "v.nrrd";
      write_nrrd(v, path, enc);
      expect_same(v, read(path));
    }
}

TEST(Nrrd, WritesOtherTypesExactlyOrFails) {
  TempDir dir;
  const Volume f(Dims{2, 1, 1}, {3, 250});
  write_nrrd(f, dir / "u8.nrrd", NrrdEncoding::Raw, ScalarType::U8);
  const Volume r = read(dir / "u8.nrrd");
  EXPECT_EQ(r.source_type(), ScalarType::U8);
  EXPECT_EQ(r.at(1, 0, 0), 250.0f);
  const std::string bytes = read_bytes(dir / "u8.nrrd");
  EXPECT_NE(bytes.find("type: uint8\n"), std::string::npos);
  EXPECT_EQ(bytes.find("endian"), std::string::npos);  // 8-bit data has none

  const Volume half(Dims{2, 2, 1}, {0, 1, 2, 3.5f});
  EXPECT_EQ(error_of([&] { write_nrrd(half, dir / "x.nrrd", NrrdEncoding::Raw, ScalarType::U8); },
                     ErrorKind::Output),
            (dir / "x.nrrd").string() +
                ": sample 3 at (1,1,0) is 3.5, which uint8 cannot hold exactly (expected "
                "integers 0..255; write float instead)");
  const Volume big(Dims{1, 1, 1}, {40000});
  EXPECT_NE(error_of([&] { write_nrrd(big, dir / "x.nrrd", NrrdEncoding::Gzip, ScalarType::I16); },
                     ErrorKind::Output)
                .find("is 40000, which int16 cannot hold exactly"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.nrrd"));
}

TEST(Nrrd, RectilinearGridsAreWrittenWithTheirMeanSpacing) {
  TempDir dir;
  const Volume v = Volume::rectilinear(Dims{3, 2, 2}, std::vector<float>(12, 1.0f),
                                       {std::vector<double>{0, 1, 4}, {0, 2}, {1, 2}});
  write_nrrd(v, dir / "r.nrrd");
  EXPECT_NE(read_bytes(dir / "r.nrrd").find("# rectilinear grid"), std::string::npos);
  const Volume r = read(dir / "r.nrrd");
  EXPECT_EQ(r.spacing(), (std::array<double, 3>{2, 2, 1}));
  EXPECT_EQ(r.origin(), (std::array<double, 3>{0, 0, 1}));
}

TEST(Nrrd, DetachedHeadersRawAndGzip) {
  TempDir dir;
  std::filesystem::create_directories(dir / "sub");
  // Big-endian uint16 data in a file beside the header, named relative to it.
  std::string be;
  for (int n = 0; n < 8; ++n) be += char(n), be += char(0x10 + n);
  write_bytes(dir / "sub/data.raw", "skipped line\n" + std::string(3, 'x') + be);
  write_bytes(dir / "sub/head.nhdr",
              "NRRD0005\n# a comment\ntype: unsigned short\ndimension: 3\nsizes: 2 2 2\n"
              "space: right-anterior-superior\nspace directions: (0.5,0,0) (0,2,0) (0,0,3)\n"
              "space origin: (1,2,3)\nendian: big\nencoding: raw\nline skip: 1\n"
              "byte skip: 3\nmy key:=my: value\ndata file: data.raw\n");
  const Volume v = read(dir / "sub/head.nhdr");
  EXPECT_EQ(v.source_type(), ScalarType::U16);
  EXPECT_EQ(v.at(0, 0, 0), float(0x0010));
  EXPECT_EQ(v.at(1, 1, 1), float(0x0717));
  EXPECT_EQ(v.spacing(), (std::array<double, 3>{0.5, 2, 3}));
  EXPECT_EQ(v.origin(), (std::array<double, 3>{1, 2, 3}));

  // gzip: line skip before decompression, byte skip after it.
  write_bytes(dir / "sub/data.gz", "junk\n" + gzip_bytes("ab" + kEightBytes));
  write_bytes(dir / "sub/gz.nhdr", header("type: uchar\ndimension: 3\nsizes: 2 2 2\n"
                                          "encoding: gz\nline skip: 1\nbyte skip: 2\n"
                                          "data file: " +
                                          (dir / "sub/data.gz").string()));
  const Volume g = read(dir / "sub/gz.nhdr");
  EXPECT_EQ(g.at(0, 0, 0), 1.0f);
  EXPECT_EQ(g.at(1, 1, 1), 8.0f);

  // byte skip -1: the data is the last bytes of the file.
  write_bytes(dir / "tail.raw", "whatever comes first" + kEightBytes);
  write_bytes(dir / "tail.nhdr", header(kU8Fields + "byte skip: -1\ndata file: tail.raw"));
  EXPECT_EQ(read(dir / "tail.nhdr").at(0, 1, 0), 3.0f);

  // LIST: one slice per file.
  write_bytes(dir / "s0.raw", kEightBytes.substr(0, 4));
  write_bytes(dir / "s1.raw", kEightBytes.substr(4));
  write_bytes(dir / "list.nhdr", header(kU8Fields + "data file: LIST\ns0.raw\ns1.raw"));
  const Volume l = read(dir / "list.nhdr");
  EXPECT_EQ(l.at(0, 0, 1), 5.0f);
  VolumeFileInfo info = inspect_volume_file(params_for(dir / "list.nhdr"));
  EXPECT_TRUE(info.detached);
  EXPECT_EQ(info.data_files.size(), 2u);
  EXPECT_EQ(describe_format(info),
            "NRRD, detached header (data in s0.raw and 1 more files), uint8, raw, 2x2x2, "
            "spacing 1 1 1, origin 0 0 0");
}

TEST(Nrrd, TypeAliasesAndOldVersions) {
  TempDir dir;
  for (const char* type : {"uchar", "unsigned char", "uint8", "uint8_t"}) {
    write_bytes(dir / "a.nrrd", "NRRD0001\ntype: " + std::string(type) +
                                    "\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" +
                                    kEightBytes);
    EXPECT_EQ(read(dir / "a.nrrd").at(1, 0, 0), 2.0f) << type;
  }
  for (const char* type : {"short", "int16", "signed short", "int16_t", "short int"}) {
    write_bytes(dir / "s.nrrd", "NRRD0003\ntype: " + std::string(type) +
                                    "\ndimension: 3\nsizes: 2 2 1\nendian: little\n"
                                    "encoding: raw\n\n" +
                                    kEightBytes.substr(0, 6) + "\xff\xff");
    EXPECT_EQ(read(dir / "s.nrrd").at(1, 1, 0), -1.0f) << type;
  }
  for (const char* type : {"ushort", "unsigned short", "uint16"}) {
    write_bytes(dir / "u.nrrd", "NRRD0002\ntype: " + std::string(type) +
                                    "\ndimension: 3\nsizes: 2 2 1\nendian: little\n"
                                    "encoding: raw\n\n" +
                                    kEightBytes.substr(0, 6) + "\xff\xff");
    EXPECT_EQ(read(dir / "u.nrrd").at(1, 1, 0), 65535.0f) << type;
  }
}

// --- errors ---

struct BadHeader {
  std::string text;      // the whole file
  std::string expected;  // the message after "<path>: "
};

TEST(Nrrd, HeaderErrorsNameTheLineAndProblem) {
  TempDir dir;
  const std::vector<BadHeader> cases = {
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gz2\n\n",
       "line 5: unknown encoding \"gz2\" (expected raw, gzip)"},
      {"NRRD0004\ntype: int32\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
       "line 2: unknown type \"int32\" (expected uchar, ushort, short or float, or a Teem "
       "alias of them)"},
      {"NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n\n",
       "line 3: dimension 2 (expected 3: dvrdiff reads 3-D scalar volumes)"},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n",
       "line 4: sizes has 2 values but dimension is 3"},
      {header(kU8Fields + "spacings: 1 1\n"), "line 6: spacings has 2 values but dimension is 3"},
      {header(kU8Fields + "spacings: 1 0 1\n"),
       "line 6: spacing 0 on axis 1 (expected a finite value > 0)"},
      {header(kU8Fields + "spacings: 1 1 -2\n"),
       "line 6: spacing -2 on axis 2 (expected a finite value > 0)"},
      {header(kU8Fields + "space directions: (1,0,0) (0,1,0.5) (0,0,1)\n"),
       "line 6: space direction (0,1,0.5) of axis 1 is not along the axis (dvrdiff reads "
       "axis-aligned grids only)"},
      {header(kU8Fields + "space directions: (1,0,0) (0,-1,0) (0,0,1)\n"),
       "line 6: space direction (0,-1,0) of axis 1 has spacing -1 (expected a finite value > 0)"},
      {header(kU8Fields + "spacings: 1 1 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"),
       "line 7: both spacings and space directions are given (expected one)"},
      {"NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
       "missing field \"endian\" (required for int16 data)"},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n\n", "missing field \"encoding\""},
      {header(kU8Fields + "endian: middle\n"),
       "line 6: unknown endian \"middle\" (expected little, big)"},
      {header(kU8Fields + "colour: red\n"), "line 6: unknown field \"colour\""},
      {header(kU8Fields + "type: float\n"), "line 6: field \"type\" appears twice"},
      {header(kU8Fields + "sizes 2 2 2\n"),
       "line 6: \"sizes 2 2 2\" is not a field (\"name: value\")"},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 x 2\nencoding: raw\n\n",
       "line 4: \"x\" is not an integer"},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 0 2\nencoding: raw\n\n",
       "line 4: size 0 on axis 1 (expected >= 1)"},
      {"P5\n2 2\n255\n", "line 1: not a NRRD file (the first line is not NRRD0001..NRRD0005)"},
      {"NRRD0007\n", "line 1: unsupported NRRD version NRRD0007 (expected NRRD0001..NRRD0005)"},
      {header(kU8Fields + "byte skip: -2\n"), "line 6: byte skip -2 (expected >= -1)"},
      {"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\nbyte skip: -1\n\n",
       "line 6: byte skip -1 is allowed only with raw encoding"},
      {header(kU8Fields + "data file: \n"),
       "line 6: data file: names no file (expected a file name or LIST)"},
      {header(kU8Fields + "data file:   \t\n"),
       "line 6: data file: names no file (expected a file name or LIST)"},
      {header(kU8Fields + "data file: LIST\na.raw\n"),
       "line 6: data file: LIST names 1 files, expected 2"},
      {header(kU8Fields + "data file: slice%03d.raw 0 1 1\n"),
       "line 6: data file \"slice%03d.raw 0 1 1\": printf-style file lists are not supported "
       "(use LIST)"},
  };
  for (const BadHeader& c : cases) {
    const auto path = dir / "bad.nrrd";
    write_bytes(path, c.text + kEightBytes);
    EXPECT_EQ(error_of([&] { read(path); }), path.string() + ": " + c.expected) << c.text;
  }
  const auto path = dir / "nodata.nrrd";
  write_bytes(path, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n");
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() +
                ": no data: the header has no blank line before the data and no "
                "data file field");
}

TEST(Nrrd, OverflowingDimsAreRejectedBeforeReading) {
  TempDir dir;
  const auto path = dir / "huge.nrrd";
  write_bytes(path,
              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\n"
              "encoding: raw\n\n" +
                  kEightBytes);
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() +
                ": dimensions 100000x100000x100000 exceed the limit of 4294967296 "
                "samples");
  write_bytes(path,
              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4000000000 4000000000 "
              "4000000000\nencoding: raw\n\n");
  EXPECT_NE(error_of([&] { read(path); }).find("exceed the limit"), std::string::npos);
}

TEST(Nrrd, DataErrors) {
  TempDir dir;
  const auto path = dir / "d.nrrd";
  write_bytes(path, header(kU8Fields) + kEightBytes.substr(0, 5));
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() + ": truncated data: expected 8 bytes, found 5");
  write_bytes(path, header(kU8Fields) + kEightBytes + "!");
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() + ": too much data: expected 8 bytes, found 9");

  const std::string gz = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n";
  write_bytes(path, gz + gzip_bytes(kEightBytes + "extra"));
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() + ": too much data: expected 8 bytes after decompression, found more");
  write_bytes(path, gz + gzip_bytes(kEightBytes.substr(0, 6)));
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() + ": truncated data: expected 8 bytes, found 6 after decompression");
  const std::string cut = gzip_bytes(std::string(5000, 'a') + kEightBytes);
  write_bytes(path, "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5008 1 1\nencoding: gzip\n\n" +
                        cut.substr(0, cut.size() / 2));
  EXPECT_NE(error_of([&] { read(path); }).find(": truncated data: expected 5008 bytes, found "),
            std::string::npos);
  write_bytes(path, gz + "this is not gzip data");
  EXPECT_NE(error_of([&] { read(path); }).find(": gzip data is corrupt (zlib: "),
            std::string::npos);

  // A gzip bomb: a tiny header and 64 MiB of zeros compressed; only 9 bytes are inflated.
  write_bytes(path, gz + gzip_bytes(std::string(std::size_t{1} << 26, '\0')));
  EXPECT_NE(error_of([&] { read(path); }).find("too much data"), std::string::npos);

  write_bytes(dir / "m.nhdr", header(kU8Fields + "data file: missing.raw"));
  EXPECT_EQ(error_of([&] { read(dir / "m.nhdr"); }),
            (dir / "missing.raw").string() + ": cannot open: no such file");
}

TEST(Nrrd, NonFiniteSamples) {
  TempDir dir;
  const auto path = dir / "nan.nrrd";
  std::vector<float> v(8, 1.0f);
  v[6] = NAN;
  v[7] = -INFINITY;
  std::string data(32, '\0');
  std::memcpy(data.data(), v.data(), 32);  // test host is little-endian (checked below)
  ASSERT_EQ(std::endian::native, std::endian::little);
  write_bytes(path,
              "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\n"
              "encoding: raw\n\n" +
                  data);
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() +
                ": sample 6 at (0,1,1) is NaN (pass allow_nonfinite to accept "
                "non-finite samples)");
  const Volume r = read(path, true);
  EXPECT_TRUE(std::isnan(r.at(0, 1, 1)));
  EXPECT_EQ(r.range().max, 1.0f);
  v[6] = 2;
  std::memcpy(data.data(), v.data(), 32);
  write_bytes(path,
              "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\n"
              "encoding: raw\n\n" +
                  data);
  EXPECT_EQ(error_of([&] { read(path); }),
            path.string() +
                ": sample 7 at (1,1,1) is -Inf (pass allow_nonfinite to accept "
                "non-finite samples)");
}

TEST(Nrrd, ParamsOverrideSpacingAndOrigin) {
  TempDir dir;
  write_bytes(dir / "o.nrrd",
              header(kU8Fields + "spacings: 2 2 2\naxis mins: 5 5 nan\n") + kEightBytes);
  FileParams p = params_for(dir / "o.nrrd");
  EXPECT_EQ(read_volume(p).origin(), (std::array<double, 3>{5, 5, 0}));
  p.spacing = std::array<double, 3>{0.25, 0.5, 1};
  p.origin = std::array<double, 3>{-1, -2, -3};
  const Volume v = read_volume(p);
  EXPECT_EQ(v.spacing(), *p.spacing);
  EXPECT_EQ(v.origin(), *p.origin);
  p.spacing = std::array<double, 3>{1, 0, 1};
  EXPECT_EQ(error_of([&] { read_volume(p); }, ErrorKind::Spec),
            "scene.volume.spacing: 0 on axis 1 (expected a finite value > 0)");
}

// A brick of a file (data::ReadBox): its grid points as crop() of the whole volume gives
// them, only their bytes read from raw-encoded NRRD and raw files, the whole file read and
// cut for gzip; a box outside the grid is an Input error naming the file.
TEST(Nrrd, ReadsABoxOfGridPointsAsCropGivesThem) {
  TempDir dir;
  std::vector<float> values(7 * 6 * 5);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = float(i) * 0.25f;
  const Volume v(Dims{7, 6, 5}, values, {0.5, 1, 2}, {1, -2, 3});
  const Dims lo{2, 1, 3}, hi{6, 6, 5};
  const Volume expected = crop(v, lo, hi);
  EXPECT_EQ(expected.origin(), (std::array<double, 3>{2, -1, 9}));
  for (NrrdEncoding enc : {NrrdEncoding::Raw, NrrdEncoding::Gzip}) {
    const auto path = dir / "v.nrrd";
    write_nrrd(v, path, enc);
    ReadBox box{lo, hi};
    expect_same(expected, read_volume(params_for(path), box));
    EXPECT_EQ(box.whole_file, enc == NrrdEncoding::Gzip);
    EXPECT_EQ(box.bytes_read, enc == NrrdEncoding::Raw ? 4u * 40 : 4u * 210);  // 4 x 5 x 2 of 7 x 6 x 5
  }
  // A raw file with a header to skip.
  std::string bytes(16, 'h');
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  write_bytes(dir / "v.raw", bytes);
  FileParams raw = params_for(dir / "v.raw");
  raw.type = ScalarType::F32;
  raw.dims = {7, 6, 5};
  raw.header_bytes = 16;
  raw.spacing = std::array<double, 3>{0.5, 1, 2};
  raw.origin = std::array<double, 3>{1, -2, 3};
  ReadBox box{lo, hi};
  expect_same(expected, read_volume(raw, box));
  EXPECT_FALSE(box.whole_file);
  ReadBox outside{{0, 0, 0}, {7, 7, 5}};
  EXPECT_EQ(error_of([&] { read_volume(raw, outside); }),
            (dir / "v.raw").string() + ": grid points 0 to 7 on axis 1 asked for (expected a range inside its 6)");
  write_bytes(dir / "short.raw", bytes.substr(0, 200));
  raw.path = (dir / "short.raw").string();
  EXPECT_NE(error_of([&] { read_volume(raw, box); }).find("short.raw: truncated data"), std::string::npos);
}

TEST(Nrrd, EncodingTableRoundTrips) { dvrdiff::test::check_table<NrrdEncoding>(kNrrdEncodings); }

}  // namespace
}  // namespace dvrdiff::data
