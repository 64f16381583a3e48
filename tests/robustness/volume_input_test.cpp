// Bad volume files, as the user meets them: `dvrdiff info FILE` (and `dvrdiff render` of a
// spec naming the file) must exit 3 with one line naming the file and the problem, read no
// more than the header promises, and leave nothing behind. Rows of docs/robustness.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tests/robustness/robustness_util.hpp"

namespace dvrdiff::robustness {
namespace {

const std::string kU8 = "type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";
const std::string kEight = "\x01\x02\x03\x04\x05\x06\x07\x08";

std::string den_file(std::array<int, 3> dims, const std::string& data, int length_fudge = 0) {
  std::vector<std::int16_t> shorts = {1};
  for (int group = 0; group < 3; ++group) {
    for (int a = 0; a < 3; ++a) shorts.push_back(0);
    for (int a = 0; a < 3; ++a) shorts.push_back(std::int16_t(dims[a] - 1));
    for (int a = 0; a < 3; ++a) shorts.push_back(std::int16_t(dims[a]));
  }
  shorts.push_back(0);
  std::string out;
  for (std::int16_t s : shorts) out += char(s & 0xff), out += char((s >> 8) & 0xff);
  const std::uint32_t length = std::uint32_t(dims[0] * dims[1] * dims[2] + length_fudge);
  for (int b = 0; b < 4; ++b) out += char((length >> (8 * b)) & 0xff);
  return out + data;
}

std::string floats(const std::vector<float>& v) {
  std::string out(v.size() * 4, '\0');
  std::memcpy(out.data(), v.data(), out.size());  // little-endian host (x86-64, aarch64)
  return out;
}

struct Case {
  const char* row;        // the docs/robustness.md row
  const char* file;       // created in in/
  std::string bytes;      // its content
  std::string args;       // dvrdiff arguments; {f} is the file
  int code;
  std::string message;    // stderr after "dvrdiff info: {f}: " (the whole line when code 0: stdout must contain it)
  bool prefix = false;    // message is a prefix
};

std::string substitute(std::string s, const std::string& f) {
  for (std::size_t at; (at = s.find("{f}")) != std::string::npos;) s.replace(at, 3, f);
  return s;
}

void run_cases(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    Scratch s;
    const std::string f = s.in(c.file);
    if (std::string(c.file).find("dir") != std::string::npos)
      fs::create_directories(f);
    else
      write_file(f, c.bytes);
    const CliResult r = dvrdiff_cli(s, substitute(c.args, quoted(f)));
    EXPECT_EQ(r.code, c.code) << c.row << "\n" << r.err;
    if (c.code == 0) {
      EXPECT_NE(r.out.find(c.message), std::string::npos) << c.row << "\n" << r.out;
      continue;
    }
    const std::string expected = "dvrdiff info: " + f + ": " + c.message;
    if (c.prefix)
      EXPECT_EQ(r.err.substr(0, expected.size()), expected) << c.row;
    else
      EXPECT_EQ(r.err, expected + "\n") << c.row;
    EXPECT_TRUE(s.left_in_out().empty()) << c.row;
  }
}

TEST(VolumeInput, TruncatedFiles) {
  const std::string cut = gzip_bytes(std::string(5000, 'a') + kEight);
  run_cases({
      {"truncated NRRD (raw)", "t.nrrd", nrrd_header(kU8) + kEight.substr(0, 5), "info {f}", 3,
       "truncated data: expected 8 bytes, found 5"},
      {"truncated NRRD (gzip stream cut short)", "g.nrrd",
       nrrd_header("type: uchar\ndimension: 3\nsizes: 5008 1 1\nencoding: gzip\n") +
           cut.substr(0, cut.size() / 2),
       "info {f}", 3, "truncated data: expected 5008 bytes, found ", true},
      {"truncated NRRD header (no blank line)", "h.nrrd", "NRRD0004\n" + kU8, "info {f}", 3,
       "no data: the header has no blank line before the data and no data file field"},
      {"empty NRRD", "e.nrrd", "", "info {f}", 3, "not a NRRD file (empty file)"},
      {"truncated .den header", "t.den", den_file({2, 2, 2}, "").substr(0, 40), "info {f}", 3,
       "truncated header: expected 62 bytes, found 40"},
      {"truncated .den data", "d.den", den_file({2, 2, 2}, "1234567"), "info {f}", 3,
       "truncated data: expected 8 bytes, found 7"},
      {"truncated raw", "t.raw", std::string(10, '\0'),
       "info {f} --type uint16 --dims 2 2 2", 3, "truncated data: expected 16 bytes, found 10"},
      {"raw with too much data", "m.raw", std::string(10, '\0'),
       "info {f} --type uint8 --dims 2 2 2", 3, "too much data: expected 8 bytes, found 10"},
  });
}

TEST(VolumeInput, OversizedOverflowingAndZeroDims) {
  run_cases({
      {"dims over 2^32 samples", "big.nrrd",
       nrrd_header("type: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n") + kEight,
       "info {f}", 3, "dimensions 100000x100000x100000 exceed the limit of 4294967296 samples"},
      {"dims whose product overflows int64", "over.nrrd",
       nrrd_header("type: uchar\ndimension: 3\nsizes: 4000000000 4000000000 4000000000\nencoding: raw\n"),
       "info {f}", 3,
       "dimensions 4000000000x4000000000x4000000000 exceed the limit of 4294967296 samples"},
      {"a size beyond int64", "i64.nrrd",
       nrrd_header("type: uchar\ndimension: 3\nsizes: 99999999999999999999 1 1\nencoding: raw\n"),
       "info {f}", 3, "line 4: \"99999999999999999999\" is not an integer"},
      {"raw dims over 2^32 samples", "big.raw", kEight,
       "info {f} --type uint8 --dims 1048576 1048576 1048576", 3,
       "dimensions 1048576x1048576x1048576 exceed the limit of 4294967296 samples"},
      {"zero size", "zero.nrrd",
       nrrd_header("type: uchar\ndimension: 3\nsizes: 2 0 2\nencoding: raw\n") + kEight, "info {f}",
       3, "line 4: size 0 on axis 1 (expected >= 1)"},
      {"negative size", "neg.nrrd",
       nrrd_header("type: uchar\ndimension: 3\nsizes: 2 -2 2\nencoding: raw\n") + kEight, "info {f}",
       3, "line 4: size -2 on axis 1 (expected >= 1)"},
      {"raw zero dim", "zero.raw", kEight, "info {f} --type uint8 --dims 0 2 4", 3,
       "dimension 0 is 0 (expected at least 1)"},
      {"negative .den dims", "neg.den", den_file({2, -2, 2}, kEight), "info {f}", 3,
       "dimension 1 is -2 (expected at least 1)"},
      {".den map_length disagreeing with its dims", "len.den", den_file({2, 2, 2}, kEight + "x", 1),
       "info {f}", 3, "inconsistent header: map_length 9 is not the product of map_len 2x2x2"},
  });
}

// Files that no reader takes: info says what the file looks like and what dvrdiff reads,
// naming its own flags (not spec keys); a file named as raw data is asked for them; a file
// of a format read that is not what its name says fails as that reader says.
TEST(VolumeInput, FilesOfNoFormatRead) {
  const std::string reads = "; it reads NRRD, NIfTI, MetaImage, VTK image data, VolPack .den and raw with "
                            "--type and --dims";
  const std::string raw_needs = "a raw file needs its sample type and dims: pass --type and --dims (--endian and "
                                "--header-bytes are optional), or give a file with a header (NRRD, NIfTI, "
                                "MetaImage, VTK image data)";
  const std::string not_nifti = "not a NIfTI file (sizeof_hdr is 67305985, expected 348 for NIfTI-1 or 540 for "
                                "NIfTI-2, in either byte order)";
  const std::string not_meta = "line 1: not a MetaImage header (binary data where a Key = Value line was expected)";
  const std::string looks = "not a volume format dvrdiff reads (it looks like ";
  run_cases({
      {"empty file without an extension", "empty", "", "info {f}", 3, looks + "an empty file)" + reads},
      {"text", "notes.txt", "a few words\n", "info {f}", 3, looks + "text)" + reads},
      {"gzip stream", "v.gz", "\x1f\x8b\x08\x00", "info {f}", 3, looks + "a gzip stream)" + reads},
      {"HDF5", "v.h5", "\x89HDF\r\n\x1a\n", "info {f}", 3, looks + "HDF5)" + reads},
      {"DICOM", "v.dcm", std::string(128, '\0') + "DICM", "info {f}", 3, looks + "DICOM)" + reads},
      {"legacy VTK", "v.vtk", "# vtk DataFile Version 3.0\n", "info {f}", 3, looks + "legacy VTK)" + reads},
      {"legacy VTK by name", "w.vtk", kEight, "info {f}", 3,
       looks + "unknown binary data, legacy VTK by its name)" + reads},
      {"named as raw", "one.bin", "x", "info {f}", 2, raw_needs},
      {"not NIfTI", "sphere.nii", kEight, "info {f}", 3, not_nifti},
      {"not gzipped NIfTI", "sphere.nii.gz", kEight, "info {f}", 3, not_nifti},
      {"not MetaImage", "sphere.mha", kEight, "info {f}", 3, not_meta},
      {"not a MetaImage header", "sphere.MHD", kEight, "info {f}", 3, not_meta},
      {"not VTK image data", "sphere.vti", kEight, "info {f}", 3,
       "not a VTK XML file (it does not begin with an XML tag)"},
      {"NIfTI read as raw when asked", "sphere.nii", kEight, "info {f} --type uint8 --dims 2 2 2", 0,
       "range: 1 .. 8"},
      {"unknown data read as raw when asked", "v.vtk", kEight, "info {f} --type uint8 --dims 2 2 2", 0,
       "range: 1 .. 8"},
  });
  Scratch s;
  write_file(s.in("two.raw"), kEight);
  const CliResult no_type = dvrdiff_cli(s, "info " + quoted(s.in("two.raw")) + " --dims 2 2 2");
  EXPECT_EQ(no_type.code, 2) << no_type.err;
  EXPECT_EQ(no_type.err, "dvrdiff info: --dims: raw data also needs --type (uint8, uint16, int16 or float32)\n");
  const CliResult missing = dvrdiff_cli(s, "info " + quoted(s.in("nothing")));
  EXPECT_EQ(missing.code, 3) << missing.err;
  EXPECT_NE(missing.err.find(s.in("nothing") + ": cannot open: no such file"), std::string::npos) << missing.err;
  // In a spec, the same file is an input error naming the spec keys for raw data.
  const std::string f = s.in("picture");
  write_file(f, "\x89PNG\r\n\x1a\n" + std::string(64, '\0'));
  const CliResult r = dvrdiff_cli(s, "render levoy --set scene.volume.file=" + quoted(f) + " -o " + quoted(s.out("x.exr")));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find(f + ": " + looks + "a PNG image); it reads NRRD, NIfTI, MetaImage, VTK image data, VolPack "
                       ".den and raw with scene.volume.type and scene.volume.dims"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(s.left_in_out().empty());
  // With its dims the same bytes are raw data.
  const CliResult raw = dvrdiff_cli(s, "render levoy --set scene.volume.file=" + quoted(f) +
                                           " --set scene.volume.type=uint8 --set scene.volume.dims=[2,4,9] "
                                           "--set image.width=8 --set image.height=8 -o " + quoted(s.out("x.exr")));
  EXPECT_EQ(raw.code, 0) << raw.err;
  // A file of a format read that is not what its name says fails as the reader says.
  write_file(s.in("sphere.mha"), kEight);
  const CliResult m = dvrdiff_cli(s, "render levoy --set scene.volume.file=" + quoted(s.in("sphere.mha")) + " -o " +
                                         quoted(s.out("y.exr")));
  EXPECT_EQ(m.code, 3) << m.err;
  EXPECT_NE(m.err.find(s.in("sphere.mha") + ": " + not_meta), std::string::npos) << m.err;
}

TEST(VolumeInput, ZeroNegativeAndNonFiniteSpacing) {
  run_cases({
      {"zero spacing", "s0.nrrd", nrrd_header(kU8 + "spacings: 1 0 1\n") + kEight, "info {f}", 3,
       "line 6: spacing 0 on axis 1 (expected a finite value > 0)"},
      {"negative spacing", "sn.nrrd", nrrd_header(kU8 + "spacings: 1 1 -2\n") + kEight, "info {f}",
       3, "line 6: spacing -2 on axis 2 (expected a finite value > 0)"},
      {"infinite spacing", "si.nrrd", nrrd_header(kU8 + "spacings: inf 1 1\n") + kEight, "info {f}",
       3, "line 6: spacing inf on axis 0 (expected a finite value > 0)"},
      {"negative space direction", "sd.nrrd",
       nrrd_header(kU8 + "space directions: (1,0,0) (0,-1,0) (0,0,1)\n") + kEight, "info {f}", 3,
       "line 6: space direction (0,-1,0) of axis 1 has spacing -1 (expected a finite value > 0)"},
      {"NaN spacing (Teem: unknown) reads as 1", "nan.nrrd",
       nrrd_header(kU8 + "spacings: nan 2 nan\n") + kEight, "info {f}", 0,
       "spacing: 1 2 1, origin: 0 0 0"},
  });
}

TEST(VolumeInput, NonFiniteVoxels) {
  std::vector<float> v(8, 1.0f);
  v[6] = NAN;
  const std::string nan_data = floats(v);
  v[6] = 2;
  v[7] = INFINITY;
  const std::string inf_data = floats(v);
  const std::string f32 = "type: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n";
  run_cases({
      {"NaN voxel", "nan.nrrd", nrrd_header(f32) + nan_data, "info {f}", 3,
       "sample 6 at (0,1,1) is NaN (pass allow_nonfinite to accept non-finite samples)"},
      {"Inf voxel (raw)", "inf.raw", inf_data, "info {f} --type float32 --dims 2 2 2", 3,
       "sample 7 at (1,1,1) is +Inf (pass allow_nonfinite to accept non-finite samples)"},
      {"NaN voxel, allowed", "ok.nrrd", nrrd_header(f32) + nan_data, "info {f} --allow-nonfinite",
       0, "non-finite samples: 1"},
  });
}

// Bytes written little-endian and read as big: nothing in the file can tell, so the values
// come out byte-swapped (uint16 1..8 -> 256..2048); floats mostly turn into denormals.
TEST(VolumeInput, WrongEndianness) {
  std::string u16;
  for (int i = 1; i <= 8; ++i) u16 += char(i), u16 += '\0';
  const std::string header =
      "type: ushort\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\n";
  run_cases({
      {"uint16 read with the wrong endianness", "be.nrrd", nrrd_header(header) + u16, "info {f}", 0,
       "range: 256 .. 2048"},
      {"raw uint16 read with the wrong endianness", "be.raw", u16,
       "info {f} --type uint16 --dims 2 2 2 --endian big", 0, "range: 256 .. 2048"},
  });
  std::vector<float> v = {1, 2, 3, 4, 5, 6, 7, 8};
  Scratch s;
  write_file(s.in("f.raw"), floats(v));
  const CliResult r = dvrdiff_cli(s, "info " + quoted(s.in("f.raw")) + " --type float32 --dims 2 2 2 --endian big");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("range: 8.96831e-44 .. 8.04457e-41"), std::string::npos) << r.out;
}

// A gzip bomb: decompression stops one byte past what the header declares, so the memory
// used is the declared size, never the bomb's.
TEST(VolumeInput, GzipBombs) {
  const std::string zeros = gzip_bytes(std::string(std::size_t{1} << 26, '\0'), 1);  // 64 MiB -> 290 KiB
  {
    Scratch s;
    const std::string f = s.in("bomb.nrrd");
    write_file(f, nrrd_header("type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n") + zeros);
    const CliResult r = dvrdiff_cli(s, "info " + quoted(f));
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err, "dvrdiff info: " + f +
                         ": too much data: expected 8 bytes after decompression, found more\n");
  }
  {  // A header declaring 2^32 samples over the same 64 MiB: it grows only as data arrives.
    Scratch s;
    const std::string f = s.in("claim.nrrd");
    write_file(f, nrrd_header("type: uchar\ndimension: 3\nsizes: 65536 65536 1\nencoding: gzip\n") +
                      zeros);
    const CliResult r = dvrdiff_cli(s, "info " + quoted(f));
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err, "dvrdiff info: " + f +
                         ": truncated data: expected 4294967296 bytes, found 67108864 after "
                         "decompression\n");
  }
  // Memory follows the 64 MiB that are there (with room for a sanitizer's quarantine), never
  // the 4 GiB (and 16 GiB of floats) the header claims.
  EXPECT_LT(children_max_rss_mib(), 1024.0);
  {
    Scratch s;
    const std::string f = s.in("corrupt.nrrd");
    write_file(f, nrrd_header("type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n") +
                      "this is not gzip data");
    const CliResult r = dvrdiff_cli(s, "info " + quoted(f));
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.err, "dvrdiff info: " + f + ": gzip data is corrupt (zlib: incorrect header check)\n");
  }
}

TEST(VolumeInput, NotAVolumeAtAll) {
  run_cases({
      {"a PGM named .nrrd", "p.nrrd", "P5\n2 2\n255\n", "info {f}", 3,
       "line 1: not a NRRD file (the first line is not NRRD0001..NRRD0005)"},
      {"a directory named .nrrd", "dir.nrrd", "", "info {f}", 3, "cannot open: is a directory"},
      {"not a .den file", "x.den", std::string("\x02\x00", 2) + std::string(80, '.'), "info {f}", 3,
       "not a .den file (map_version is neither 1 nor its byte swap)"},
  });
}

// The same problems reach `dvrdiff render` through a spec naming the file: exit 3, the file
// named, no output file.
TEST(VolumeInput, RenderOfABadVolumeLeavesNothing) {
  Scratch s;
  write_file(s.in("t.nrrd"), nrrd_header(kU8) + kEight.substr(0, 5));
  write_file(s.in("spec.json"), R"({"scene": {"volume": {"file": ")" + s.in("t.nrrd") + R"("}},
                                    "image": {"width": 8, "height": 8}})");
  const CliResult r = dvrdiff_cli(s, "render " + quoted(s.in("spec.json")) + " -o " + quoted(s.out("x.exr")) +
                                   " --png " + quoted(s.out("x.png")) + " --records " +
                                   quoted(s.out("r.exr")));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "dvrdiff render: " + s.in("t.nrrd") + ": truncated data: expected 8 bytes, found 5\n");
  EXPECT_TRUE(s.left_in_out().empty()) << joined(s.left_in_out());
  // A raw file named without its dims is a spec error.
  write_file(s.in("raw.json"), R"({"scene": {"volume": {"file": "v.raw", "type": "uint8"}}})");
  const CliResult raw = dvrdiff_cli(s, "render " + quoted(s.in("raw.json")) + " -o " + quoted(s.out("x.exr")));
  EXPECT_EQ(raw.code, 2);
  EXPECT_EQ(raw.err, "dvrdiff render: " + s.in("raw.json") +
                         ": scene.volume.dims: missing (this key is required here)\n");
  EXPECT_TRUE(s.left_in_out().empty()) << joined(s.left_in_out());
}

}  // namespace
}  // namespace dvrdiff::robustness
