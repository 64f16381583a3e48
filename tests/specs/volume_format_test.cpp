// Which reader a volume file goes to (content first, then name) and what a file no reader
// takes looks like, for the message that says so.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "specs/volume_spec.hpp"
#include "tests/support/temp_dir.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;

class VolumeFormatFiles : public ::testing::Test {
 protected:
  std::string file(const std::string& name, const std::string& bytes) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  }
  static FileParams params(const std::string& path) {
    FileParams p;
    p.path = path;
    return p;
  }
  dvrdiff::test::TempDir temp_{"dvrdiff-volume-format"};  // tests/support/temp_dir.hpp
  fs::path dir_ = temp_.path();
};

std::string nifti1(const char* magic) {
  std::string h(352, '\0');
  h[0] = '\x5c', h[1] = '\x01';  // 348, little endian
  h.replace(344, 4, std::string(magic, 4));
  return h;
}

TEST_F(VolumeFormatFiles, ContentComesBeforeTheName) {
  using F = VolumeFormat;
  EXPECT_EQ(resolve_volume_format(params(file("a.raw", "NRRD0004\ntype: uchar\n"))), F::Nrrd);
  EXPECT_EQ(resolve_volume_format(params(file("a.dat", nifti1("n+1\0")))), F::Nifti);
  std::string big = nifti1("ni1\0");
  big[0] = 0, big[1] = 0, big[2] = '\x01', big[3] = '\x5c';
  EXPECT_EQ(resolve_volume_format(params(file("brain", big))), F::Nifti);
  std::string two(544, '\0');
  two[0] = '\x1c', two[1] = '\x02';  // 540
  two.replace(4, 8, std::string("n+2\0\r\n\032\n", 8));
  EXPECT_EQ(resolve_volume_format(params(file("brain2", two))), F::Nifti);
  EXPECT_EQ(resolve_volume_format(params(file("x.nrrd", "ObjectType = Image\nNDims = 3\n"))), F::MetaImage);
  EXPECT_EQ(resolve_volume_format(params(file("m", "Comment = x\nNDims = 3\n"))), F::MetaImage);
  EXPECT_EQ(resolve_volume_format(params(file("v.xml", "\xEF\xBB\xBF<?xml version=\"1.0\"?>\n<VTKFile "))), F::Vti);
  EXPECT_EQ(resolve_volume_format(params(file("v", "  <VTKFile type=\"ImageData\">"))), F::Vti);
  EXPECT_EQ(resolve_volume_format(params(file("h.nii.gz", "\x1f\x8b\x08"))), F::Nifti);
  EXPECT_EQ(resolve_volume_format(params(file("h.gz", "\x1f\x8b\x08"))), F::Raw);
  // A pair's image goes to the NIfTI reader when its header is beside it.
  file("p.hdr", nifti1("ni1\0"));
  EXPECT_EQ(resolve_volume_format(params(file("p.img", std::string(8, '\0')))), F::Nifti);
  EXPECT_EQ(resolve_volume_format(params(file("q.img", std::string(8, '\0')))), F::Raw);
  // No content says anything: the name decides, and files that do not exist go by name.
  EXPECT_EQ(resolve_volume_format(params(file("b.den", "\x01\x00"))), F::Den);
  EXPECT_EQ(resolve_volume_format(params((dir_ / "none.mhd").string())), F::MetaImage);
  EXPECT_EQ(resolve_volume_format(params((dir_ / "none").string())), F::Raw);
  FileParams raw = params(file("c.nrrd", "NRRD0004\n"));
  raw.format = F::Raw;
  EXPECT_EQ(resolve_volume_format(raw), F::Raw);
}

TEST_F(VolumeFormatFiles, GuessesWhatAFileNoReaderTakesIs) {
  const std::string pad(200, '\0');
  EXPECT_EQ(guess_file_kind(file("a", "\x89PNG\r\n\x1a\n" + pad)), "a PNG image");
  EXPECT_EQ(guess_file_kind(file("b", "\x76\x2f\x31\x01" + pad)), "an OpenEXR image");
  EXPECT_EQ(guess_file_kind(file("c", "\x1f\x8b\x08" + pad)), "a gzip stream");
  EXPECT_EQ(guess_file_kind(file("d", std::string(128, '\0') + "DICM" + pad)), "DICOM");
  EXPECT_EQ(guess_file_kind(file("e", "\x89HDF\r\n\x1a\n" + pad)), "HDF5");
  EXPECT_EQ(guess_file_kind(file("f", "II*" + pad)), "a TIFF image");
  EXPECT_EQ(guess_file_kind(file("g", "# vtk DataFile Version 3.0\nx\nBINARY\n")), "legacy VTK");
  EXPECT_EQ(guess_file_kind(file("h", std::string(208, 'x') + "MAP " + pad)), "MRC");
  EXPECT_EQ(guess_file_kind(file("i", nifti1("\0\0\0\0"))), "an Analyze 7.5 header");
  EXPECT_EQ(guess_file_kind(file("j", "<?xml version=\"1.0\"?><svg/>")), "XML");
  EXPECT_EQ(guess_file_kind(file("k", "  {\"image\": {}}")), "JSON text");
  EXPECT_EQ(guess_file_kind(file("l", "P5\n2 2\n255\n")), "a PNM image");
  EXPECT_EQ(guess_file_kind(file("m", "just some words\n")), "text");
  EXPECT_EQ(guess_file_kind(file("n", "")), "an empty file");
  EXPECT_EQ(guess_file_kind(file("o", std::string("\x01\x02\x03\x04", 4))), "unknown binary data");
  EXPECT_EQ(guess_file_kind(file("o.dcm", std::string("\x01\x02\x03\x04", 4))),
            "unknown binary data, DICOM by its name");
  EXPECT_EQ(guess_file_kind((dir_ / "absent").string()), "no regular file");
}

TEST_F(VolumeFormatFiles, OnlyAFileNoReaderTakesAndNotNamedAsRawGetsTheUnknownMessage) {
  const std::string png = file("picture", "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(unknown_volume_format_message(params(png), "--type and --dims"),
            png + ": not a volume format dvrdiff reads (it looks like a PNG image); it reads NRRD, "
                  "NIfTI, MetaImage, VTK image data, VolPack .den and raw with --type and --dims");
  FileParams with_dims = params(png);
  with_dims.dims = {1, 1, 8};
  EXPECT_EQ(unknown_volume_format_message(with_dims, "--type and --dims"), "");
  FileParams as_raw = params(png);
  as_raw.format = VolumeFormat::Raw;
  EXPECT_EQ(unknown_volume_format_message(as_raw, "--type and --dims"), "");
  for (const char* name : {"v.raw", "v.RAW", "v.vol", "v.bin", "v.dat", "v.img"})
    EXPECT_EQ(unknown_volume_format_message(params(file(name, "\x89PNG")), "x"), "") << name;
  EXPECT_EQ(unknown_volume_format_message(params(file("h.nrrd", "\x89PNG")), "x"), "");  // the reader says
  EXPECT_EQ(unknown_volume_format_message(params((dir_ / "absent").string()), "x"), "");
  EXPECT_EQ(unknown_volume_format_message(params(dir_.string()), "x"), "");
}

}  // namespace
}  // namespace dvrdiff
