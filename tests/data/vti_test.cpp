// The VTK image data reader on files written by tests/data/volume_writers: every type in
// ascii, base64 and appended (raw, base64) form, uncompressed and zlib-compressed in one or
// several blocks, UInt32 and UInt64 headers, both byte orders; placement, the choice of the
// array, and every refusal, including malformed XML.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "data/volume_file.hpp"
#include "data/vti.hpp"
#include "tests/data/test_util.hpp"
#include "tests/data/volume_writers.hpp"

namespace dvrdiff::data {
namespace {

using testing::error_of;
using testing::TempDir;
using testing::VtiFile;
using testing::write_bytes;

struct Type {
  const char* vtk;
  const char* name;
  std::vector<double> values;
};
const std::vector<Type> kTypes = {
    {"UInt8", "uint8", {0, 255, 1, 2, 100, 7, 8, 9, 10, 11, 128, 254}},
    {"Int8", "int8", {-128, 127, 0, -1, 5, 6, 7, 8, 9, 10, 11, -12}},
    {"UInt16", "uint16", {0, 65535, 1, 2, 300, 7, 8, 9, 10, 11, 32768, 4099}},
    {"Int16", "int16", {-32768, 32767, 0, -1, 300, 7, 8, 9, 10, 11, -300, 4099}},
    {"UInt32", "uint32", {0, 4294967295.0, 16777217, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
    {"Int32", "int32", {-2147483648.0, 2147483647, -16777217, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
    {"Float32", "float32", {-0.0, 1e-42, 3.4e38, 1.5, -2.25, 6, 7, 8, 9, 10, 11, 12}},
    {"Float64", "float64", {0.1, 1e-300, -3e38, 1.5, 1e-40, 6, 7, 8, 9, 10, 11, 1.0 / 3}},
};

std::string ascii_of(const Type& t) {
  std::string out;
  for (double v : t.values) {
    char buf[40];
    if (std::string(t.name) == "float32")
      std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
    else
      std::snprintf(buf, sizeof buf, "%.17g", v);
    out += std::string(buf) + (out.size() % 3 ? "\n" : " ");
  }
  return out;
}

FileParams params_of(const std::filesystem::path& path) {
  FileParams p;
  p.path = path.string();
  return p;
}

TEST(Vti, ReadsEveryTypeEncodingCompressionHeaderAndByteOrder) {
  TempDir dir;
  const auto path = dir / "v.vti";
  struct Form {
    const char* format;
    const char* encoding;
  };
  const Form forms[] = {{"ascii", ""}, {"binary", ""}, {"appended", "raw"}, {"appended", "base64"}};
  for (const Type& t : kTypes)
    for (const Form& form : forms)
      for (const char* compressor : {"", "vtkZLibDataCompressor"})
        for (const char* header : {"UInt32", "UInt64"})
          for (bool big : {false, true}) {
            const bool ascii = std::string(form.format) == "ascii";
            if (ascii && (*compressor || big || std::string(header) == "UInt64")) continue;
            // Blocks of 5 bytes (several, the last partial) and of the whole array.
            for (std::size_t block : {std::size_t{5}, std::size_t{1} << 15}) {
              SCOPED_TRACE(std::string(t.vtk) + " " + form.format + " " + form.encoding + " " +
                           compressor + " " + header + (big ? " big" : " little") + " block " +
                           std::to_string(block));
              VtiFile v;
              v.type = t.vtk;
              v.format = form.format;
              v.encoding = form.encoding;
              v.compressor = compressor;
              v.header_type = header;
              v.big = big;
              v.block_size = block;
              v.origin = {-1, 0.1, 7};
              v.spacing = {0.5, 1.25, 3};
              v.direction = "1 0 0 0 1 0 0 0 1";
              write_bytes(path, testing::vti_file(v, testing::encode_values(t.values, t.name, big),
                                                  ascii_of(t)));
              const Volume vol = read_volume(params_of(path));
              ASSERT_EQ(vol.dims(), (Dims{3, 2, 2}));
              for (std::size_t n = 0; n < t.values.size(); ++n)
                EXPECT_EQ(vol.value(std::size_t(n)), static_cast<float>(t.values[n])) << n;
              EXPECT_EQ(vol.spacing(), (std::array<double, 3>{0.5, 1.25, 3}));
              EXPECT_EQ(vol.origin(), (std::array<double, 3>{-1, 0.1, 7}));
              const VolumeFileInfo info = inspect_volume_file(params_of(path));
              EXPECT_EQ(info.format, VolumeFormat::Vti);
              EXPECT_EQ(info.type, vol.source_type());
              EXPECT_TRUE(info.notes.empty());
            }
          }
  VtiFile v;
  v.compressor = "vtkZLibDataCompressor";
  v.type = "Int32";
  write_bytes(path, testing::vti_file(v, testing::encode_values(kTypes[5].values, "int32", false)));
  EXPECT_EQ(describe_format(inspect_volume_file(params_of(path))),
            "VTK image data, appended data, int32 read as float32, little endian, zlib, 3x2x2, "
            "spacing 1 1 1, origin 0 0 0");
  // Exactly two full blocks: VTK writes the last block's size as 0.
  v.block_size = 24;
  write_bytes(path, testing::vti_file(v, testing::encode_values(kTypes[5].values, "int32", false)));
  EXPECT_EQ(read_volume(params_of(path)).value(std::size_t(1)), 2147483647.0f);
}

TEST(Vti, PlacesTheExtentAndPicksTheScalarsArray) {
  TempDir dir;
  const auto path = dir / "p.vti";
  const std::string data = testing::encode_values(kTypes[0].values, "uint8", false);
  VtiFile v;
  v.format = "binary";
  v.extent = {2, 4, 0, 1, -1, 0};
  v.origin = {10, 20, 30};
  v.spacing = {0.5, 2, 4};
  v.direction = "0 1 0 1 0 0 0 0 1";
  write_bytes(path, testing::vti_file(v, data));
  const VolumeFileInfo info = inspect_volume_file(params_of(path));
  EXPECT_EQ(info.origin, (std::array<double, 3>{11, 20, 26}));
  ASSERT_EQ(info.notes.size(), 1u);
  EXPECT_EQ(info.notes[0], "the Direction is not the identity (a rotation or a flip): the grid is "
                           "placed axis-aligned at its Origin, the rotation ignored");
  EXPECT_EQ(read_volume(params_of(path)).value(std::size_t(1)), 255.0f);

  // Scalars names our array after another; without Scalars the first array is read.
  v = VtiFile{};
  v.format = "ascii";
  v.extra_arrays = "        <DataArray type=\"Float32\" Name=\"other\" format=\"ascii\">"
                   "9 9 9 9 9 9 9 9 9 9 9 9</DataArray>\n";
  write_bytes(path, testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 12"));
  EXPECT_EQ(read_volume(params_of(path)).value(std::size_t(0)), 1.0f);
  v.scalars = "";
  write_bytes(path, testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 12"));
  EXPECT_EQ(read_volume(params_of(path)).value(std::size_t(0)), 9.0f);
  v.scalars = "missing";
  write_bytes(path, testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 12"));
  EXPECT_EQ(error_of([&] { read_vti(params_of(path)); }),
            path.string() + ": PointData Scalars \"missing\" names no DataArray in it");
}

// The file of `v` with `from` replaced by `to` (the first occurrence).
std::string edited(const VtiFile& v, const std::string& data, const std::string& from,
                   const std::string& to, const std::string& ascii = "") {
  std::string file = testing::vti_file(v, data, ascii);
  const auto at = file.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) file.replace(at, from.size(), to);
  return file;
}

TEST(Vti, RefusalsNameTheElementAndWhatWasExpected) {
  TempDir dir;
  const auto path = dir / "e.vti";
  const std::string f = path.string() + ": ";
  const std::string data = testing::encode_values(kTypes[0].values, "uint8", false);
  auto error_in = [&](const std::string& file) {
    write_bytes(path, file);
    return error_of([&] { read_vti(params_of(path)); });
  };
  const VtiFile v;
  auto edit = [&](const std::string& from, const std::string& to) {
    return error_in(edited(v, data, from, to));
  };
  EXPECT_EQ(edit("type=\"ImageData\"", "type=\"PolyData\""),
            f + "VTKFile type \"PolyData\" (expected ImageData: dvrdiff reads VTK image data)");
  EXPECT_EQ(edit("LittleEndian", "MiddleEndian"),
            f + "byte_order \"MiddleEndian\" (expected LittleEndian or BigEndian)");
  EXPECT_EQ(edit("header_type=\"UInt32\"", "header_type=\"UInt16\""),
            f + "header_type \"UInt16\" (expected UInt32 or UInt64)");
  EXPECT_EQ(edit("header_type=\"UInt32\"", "header_type=\"UInt32\" compressor=\"vtkLZ4DataCompressor\""),
            f + "compressor \"vtkLZ4DataCompressor\" is not read (expected vtkZLibDataCompressor or none)");
  EXPECT_EQ(edit("WholeExtent=\"0 2 0 1 0 1\"", "WholeExtent=\"0 2 0 1 0\""),
            f + "<ImageData> WholeExtent has 5 values (expected 6)");
  EXPECT_EQ(edit("WholeExtent=\"0 2 0 1 0 1\"", "WholeExtent=\"0 2 1 0 0 1\""),
            f + "WholeExtent: axis 1 from 1 to 0 (expected first <= last)");
  EXPECT_EQ(edit("WholeExtent=\"0 2 0 1 0 1\"", "WholeExtent=\"0 99999 0 99999 0 99999\""),
            f + "the Piece's Extent is not the WholeExtent (expected one piece covering the image)");
  EXPECT_EQ(edit("Spacing=\"1 1 1\"", "Spacing=\"1 0 1\""),
            f + "Spacing 0 on axis 1 (expected a finite value > 0)");
  VtiFile shifted;
  shifted.extent = {2, 4, 0, 1, 0, 1};
  EXPECT_EQ(error_in(edited(shifted, data, "Spacing=\"1 1 1\"", "Spacing=\"1e308 1 1\"")),
            f + "Origin + Spacing * the WholeExtent's first index is inf on axis 0 (expected a "
                "finite position)");
  EXPECT_EQ(edit("Origin=\"0 0 0\"", "Origin=\"0 inf 0\""),
            f + "<ImageData> Origin: \"inf\" is not a finite number");
  EXPECT_EQ(edit("type=\"UInt8\"", "type=\"Int64\""),
            f + "DataArray \"density\": type \"Int64\" is not read (expected Int8, UInt8, Int16, "
                "UInt16, Int32, UInt32, Float32 or Float64)");
  EXPECT_EQ(edit("Name=\"density\"", "Name=\"density\" NumberOfComponents=\"3\""),
            f + "DataArray \"density\": NumberOfComponents 3 (expected 1: dvrdiff reads scalar volumes)");
  EXPECT_EQ(edit("format=\"appended\"", "format=\"hex\""),
            f + "DataArray \"density\": format \"hex\" (expected ascii, binary or appended)");
  EXPECT_EQ(edit("offset=\"0\"", "offset=\"-3\""),
            f + "DataArray \"density\": offset \"-3\" (expected a position within the appended data)");
  EXPECT_EQ(edit("encoding=\"raw\"", "encoding=\"hex\""),
            f + "AppendedData encoding \"hex\" (expected raw or base64)");
  EXPECT_EQ(edit("   _", "   "), f + "AppendedData does not begin with '_' (expected _ before the data)");
  EXPECT_EQ(edit("<PointData Scalars=\"density\">", "<CellData Scalars=\"density\">"),
            f + "byte 333: end tag </PointData> (expected </CellData>)");
  std::string cells = edited(v, data, "<PointData", "<PointDatum");
  cells.replace(cells.find("</PointData>"), 12, "</PointDatum>");
  EXPECT_EQ(error_in(cells), f + "no <PointData> (expected one scalar DataArray in it; cell data is not read)");
  EXPECT_EQ(edit("</Piece>", "</Piece>\n    <Piece Extent=\"0 2 0 1 0 1\"></Piece>"),
            f + "more than one <Piece> (expected one)");
  EXPECT_EQ(edit("<VTKFile", "<VTKFilm"),
            f + "not a VTK XML file (the first element is <VTKFilm>, expected <VTKFile>)");
  EXPECT_EQ(error_in("<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\">\n  <ImageData "),
            f + "byte 51: unterminated start tag <ImageData>");
  EXPECT_EQ(error_in("<VTKFile type=\"ImageData\"><ImageData></VTKFile>"),
            f + "byte 37: end tag </VTKFile> (expected </ImageData>)");
  EXPECT_EQ(error_in("<VTKFile type=\"ImageData\" type=\"x\"/>"),
            f + "byte 26: attribute type given twice in <VTKFile>");
  EXPECT_EQ(error_in("<VTKFile type=ImageData/>"), f + "byte 14: expected a quoted value for attribute type");
  EXPECT_EQ(error_in("<VTKFile type=\"ImageData\">"), f + "byte 26: unterminated element <VTKFile>");
  EXPECT_EQ(error_in("just text"), f + "not a VTK XML file (it does not begin with an XML tag)");
  EXPECT_EQ(error_in("<!-- only a comment -->"), f + "byte 0: no XML element");
  EXPECT_EQ(error_in("<VTKFile type=\"ImageData\"/>"), f + "no <ImageData> element (expected one)");
}

TEST(Vti, DataErrorsNameTheArray) {
  TempDir dir;
  const auto path = dir / "d.vti";
  const std::string f = path.string() + ": DataArray \"density\": ";
  const std::string data = testing::encode_values(kTypes[0].values, "uint8", false);
  auto error_in = [&](const std::string& file) {
    write_bytes(path, file);
    return error_of([&] { read_vti(params_of(path)); });
  };
  VtiFile v;
  std::string file = testing::vti_file(v, data);
  file[file.find("   _") + 4] = 11;  // the byte count
  EXPECT_EQ(error_in(file), f + "the data block has 11 bytes (expected 12 for the extent)");
  file = testing::vti_file(v, data.substr(0, 4));
  file[file.find("   _") + 4] = 12;
  EXPECT_EQ(error_in(file.substr(0, file.find("   _") + 12)),
            path.string() + ": truncated data: expected 12 bytes, found 4");
  v.format = "binary";
  EXPECT_EQ(error_in(edited(v, data, "DAAAAAD/", "DAAA*AD/")),
            f + "base64 data holds '*' (expected A-Z, a-z, 0-9, +, / or =)");
  EXPECT_EQ(error_in(edited(v, data, "==\n        </DataArray>", "=\n        </DataArray>")),
            f + "base64 data ends inside a group of four characters");
  EXPECT_EQ(error_in(edited(v, data, "DAAAAAD/", "DA=AAAD/")),
            f + "base64 data has a misplaced '=' (expected it only at a group's end)");
  v.compressor = "vtkZLibDataCompressor";
  v.format = "appended";
  v.block_size = 5;
  file = testing::vti_file(v, data);
  const std::size_t at = file.find("   _") + 4;
  std::string bad = file;
  bad[at] = 2;  // 2 blocks of 5 bytes, the last 2: 7 bytes
  EXPECT_EQ(error_in(bad), f + "compressed blocks of 2 x 5 bytes (last 2) do not hold 12 bytes "
                               "(expected for the extent)");
  bad = file;
  bad[at + 4] = 0;  // block size 0
  EXPECT_EQ(error_in(bad), f + "compression header of 3 blocks of 0 bytes, the last 2 (expected at "
                               "least one block, none larger than the block size)");
  bad = file;
  bad[at] = 100, bad[at + 4] = 0, bad[at + 5] = 1;  // 100 blocks of 256 bytes
  EXPECT_EQ(error_in(bad), f + "truncated data: the compression header names 100 blocks, but the "
                               "array has " + std::to_string(file.size() - at) + " bytes");
  bad = file;
  bad[at + 12 + 1] = 0x7f;  // the first compressed block's size
  EXPECT_NE(error_in(bad).find("(a compressed block goes past the end of the data)"), std::string::npos);
  bad = file;
  bad[at + 24 + 4] ^= 0x55;  // inside the first zlib stream
  EXPECT_NE(error_in(bad).find(": DataArray \"density\": block 0: "), std::string::npos);

  v = VtiFile{};
  v.format = "ascii";
  EXPECT_EQ(error_in(testing::vti_file(v, "", "1 2 3")), f + "3 values (expected 12 for the extent)");
  EXPECT_EQ(error_in(testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 12 13")),
            f + "more than 12 values (expected 12 for the extent)");
  EXPECT_EQ(error_in(testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 256")),
            f + "256 is beyond the range of uint8");
  EXPECT_EQ(error_in(testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 1.5")),
            f + "\"1.5\" is not a number");
  v.type = "Float32";
  EXPECT_EQ(error_in(testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 1e39")),
            f + "1e39 is beyond the range of float32");
  EXPECT_EQ(error_in(testing::vti_file(v, "", "1 2 3 4 5 6 7 8 9 10 11 nan")),
            path.string() + ": sample 11 at (2,1,1) is NaN (pass allow_nonfinite to accept "
                            "non-finite samples)");
  v = VtiFile{};
  std::string huge = edited(v, data, "WholeExtent=\"0 2 0 1 0 1\"", "WholeExtent=\"0 99999 0 99999 0 99999\"");
  huge.replace(huge.find("Extent=\"0 2 0 1 0 1\""), 20, "Extent=\"0 99999 0 99999 0 99999\"");
  EXPECT_EQ(error_in(huge), path.string() + ": dimensions 100000x100000x100000 exceed the limit of "
                                            "4294967296 samples");
}

}  // namespace
}  // namespace dvrdiff::data
