// The MetaImage reader on files written by tests/data/volume_writers: every element type,
// both byte orders, raw and zlib data, attached (.mha) and detached (.mhd) headers, the key
// aliases MetaIO accepts, and every refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "data/metaimage.hpp"
#include "data/volume_file.hpp"
#include "tests/data/test_util.hpp"
#include "tests/data/volume_writers.hpp"

namespace dvrdiff::data {
namespace {

using testing::error_of;
using testing::TempDir;
using testing::write_bytes;
using Fields = std::vector<std::pair<std::string, std::string>>;

using testing::kSampleTypes;
using testing::values_of;


Fields fields_of(const std::string& type, bool msb, const std::string& data_file) {
  return {{"ObjectType", "Image"},
          {"NDims", "3"},
          {"BinaryData", "True"},
          {"BinaryDataByteOrderMSB", msb ? "True" : "False"},
          {"CompressedData", "False"},
          {"TransformMatrix", "1 0 0 0 1 0 0 0 1"},
          {"Offset", "-1 0.1 7"},
          {"CenterOfRotation", "0 0 0"},
          {"AnatomicalOrientation", "RAI"},
          {"ElementSpacing", "0.5 1.25 3"},
          {"DimSize", "3 2 2"},
          {"ElementType", testing::met_type(type)},
          {"ElementDataFile", data_file}};
}

void set(Fields& f, const std::string& key, const std::string& value) {
  for (auto& [k, v] : f)
    if (k == key) {
      v = value;
      return;
    }
  f.insert(f.end() - 1, {key, value});  // before ElementDataFile
}

void drop(Fields& f, const std::string& key) {
  std::erase_if(f, [&](const auto& kv) { return kv.first == key; });
}

FileParams params_of(const std::filesystem::path& path) {
  FileParams p;
  p.path = path.string();
  return p;
}

TEST(MetaImage, ReadsEveryTypeByteOrderAndCompressionAttachedAndDetached) {
  TempDir dir;
  for (const std::string type : kSampleTypes)
    for (bool msb : {false, true})
      for (bool compressed : {false, true})
        for (bool local : {true, false}) {
          SCOPED_TRACE(type + (msb ? " MSB" : " LSB") + (compressed ? " zlib" : " raw") +
                       (local ? " .mha" : " .mhd"));
          const std::vector<double> values = values_of(type);
          std::string data = testing::encode_values(values, type, msb);
          if (compressed) data = testing::zlib_bytes(data);
          Fields f = fields_of(type, msb, local ? "LOCAL" : "v.raw");
          if (compressed) {
            set(f, "CompressedData", "True");
            set(f, "CompressedDataSize", std::to_string(data.size()));
          }
          const auto path = dir / (local ? "v.mha" : "v.mhd");
          if (local) {
            write_bytes(path, testing::metaimage_header(f) + data);
          } else {
            write_bytes(path, testing::metaimage_header(f));
            write_bytes(dir / "v.raw", data);
          }
          const Volume v = read_volume(params_of(path));
          ASSERT_EQ(v.dims(), (Dims{3, 2, 2}));
          for (std::size_t n = 0; n < values.size(); ++n)
            EXPECT_EQ(v.value(std::size_t(n)), static_cast<float>(values[n])) << n;
          EXPECT_EQ(v.spacing(), (std::array<double, 3>{0.5, 1.25, 3}));
          EXPECT_EQ(v.origin(), (std::array<double, 3>{-1, 0.1, 7}));
          const VolumeFileInfo info = inspect_volume_file(params_of(path));
          EXPECT_EQ(info.format, VolumeFormat::MetaImage);
          EXPECT_EQ(info.type, v.source_type());
          EXPECT_EQ(info.encoding, compressed ? "zlib" : "raw");
          EXPECT_TRUE(info.notes.empty());
        }
  write_bytes(dir / "d.mhd", testing::metaimage_header(fields_of("uint16", true, "d.raw")));
  write_bytes(dir / "d.raw", testing::encode_values(values_of("uint16"), "uint16", true));
  EXPECT_EQ(describe_format(inspect_volume_file(params_of(dir / "d.mhd"))),
            "MetaImage, detached header (data in d.raw), uint16, big endian, raw, 3x2x2, "
            "spacing 0.5 1.25 3, origin -1 0.1 7");
  const std::string mha = testing::metaimage_header(fields_of("uint8", false, "LOCAL"));
  write_bytes(dir / "a.mha", mha + testing::encode_values(values_of("uint8"), "uint8", false));
  EXPECT_EQ(describe_format(inspect_volume_file(params_of(dir / "a.mha"))),
            "MetaImage, attached header, uint8, raw, " + std::to_string(mha.size()) +
                " header bytes, 3x2x2, spacing 0.5 1.25 3, origin -1 0.1 7");
}

TEST(MetaImage, ReadsAliasesHeaderSizeListsAndNotesTransforms) {
  TempDir dir;
  const std::vector<double> values = values_of("int16");
  const std::string data = testing::encode_values(values, "int16", false);
  const auto path = dir / "h.mhd";
  auto read_with = [&](const Fields& f, const std::string& raw) {
    write_bytes(path, testing::metaimage_header(f));
    write_bytes(dir / "h.raw", raw);
    return read_volume(params_of(path));
  };
  Fields f = fields_of("int16", false, "h.raw");
  drop(f, "ElementSpacing");
  drop(f, "Offset");
  drop(f, "BinaryDataByteOrderMSB");
  set(f, "ElementSize", "2 2 2");
  set(f, "Position", "1 2 3");
  set(f, "ElementByteOrderMSB", "False");
  set(f, "Comment", "ignored = still ignored");
  Volume v = read_with(f, data);
  EXPECT_EQ(v.spacing(), (std::array<double, 3>{2, 2, 2}));
  EXPECT_EQ(v.origin(), (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(v.value(std::size_t(0)), -32768.0f);
  set(f, "HeaderSize", "5");
  EXPECT_EQ(read_with(f, "12345" + data).value(std::size_t(11)), 4099.0f);
  set(f, "HeaderSize", "-1");
  EXPECT_EQ(read_with(f, "some header of any length" + data).value(std::size_t(1)), 32767.0f);
  // A skip beyond the file, attached: nothing is left, and the header's length does not
  // overflow when the skip is added to it.
  Fields local = fields_of("int16", false, "LOCAL");
  set(local, "HeaderSize", "9223372036854775807");
  write_bytes(dir / "s.mha", testing::metaimage_header(local) + data);
  EXPECT_EQ(inspect_volume_file(params_of(dir / "s.mha")).header_bytes,
            std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(error_of([&] { read_volume(params_of(dir / "s.mha")); }),
            (dir / "s.mha").string() + ": truncated data: expected 24 bytes, found 0");
  drop(f, "HeaderSize");
  set(f, "TransformMatrix", "0 1 0 1 0 0 0 0 1");
  write_bytes(path, testing::metaimage_header(f));
  const VolumeFileInfo info = inspect_volume_file(params_of(path));
  ASSERT_EQ(info.notes.size(), 1u);
  EXPECT_EQ(info.notes[0], "the TransformMatrix is not the identity (a rotation or a flip): the grid "
                           "is placed axis-aligned at its Offset, the rotation ignored");

  // LIST: one z slice per file, named on the lines after the header.
  Fields list = fields_of("int16", false, "LIST");
  write_bytes(dir / "l.mhd", testing::metaimage_header(list) + "s0.raw\ns1.raw\n");
  write_bytes(dir / "s0.raw", data.substr(0, 12));
  write_bytes(dir / "s1.raw", data.substr(12));
  v = read_volume(params_of(dir / "l.mhd"));
  for (std::size_t n = 0; n < values.size(); ++n) EXPECT_EQ(v.value(std::size_t(n)), float(values[n]));
  EXPECT_EQ(inspect_volume_file(params_of(dir / "l.mhd")).data_files.size(), 2u);
  set(list, "ElementDataFile", "LIST 3D");
  write_bytes(dir / "l.mhd", testing::metaimage_header(list) + "h.raw\n");
  write_bytes(dir / "h.raw", data);
  EXPECT_EQ(read_volume(params_of(dir / "l.mhd")).value(std::size_t(11)), 4099.0f);
}

TEST(MetaImage, HeaderErrorsNameTheLineAndWhatWasExpected) {
  TempDir dir;
  const auto path = dir / "e.mha";
  const std::string f = path.string() + ": ";
  const std::string data = testing::encode_values(values_of("uint8"), "uint8", false);
  auto error_with = [&](const std::function<void(Fields&)>& change, std::string bytes = "") {
    Fields fields = fields_of("uint8", false, "LOCAL");
    change(fields);
    write_bytes(path, testing::metaimage_header(fields) + (bytes.empty() ? data : bytes));
    return error_of([&] { read_metaimage(params_of(path)); });
  };
  EXPECT_EQ(error_with([](Fields& x) { set(x, "NDims", "2"); }),
            f + "line 2: NDims 2 (expected 3: dvrdiff reads 3-D scalar volumes)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "DimSize", "3 2"); }),
            f + "line 11: DimSize has 2 values (expected 3)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "DimSize", "3 0 2"); }),
            f + "line 11: DimSize 0 on axis 1 (expected >= 1)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "DimSize", "3 x 2"); }),
            f + "line 11: DimSize: \"x\" is not an integer");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "DimSize", "100000 100000 100000"); }),
            f + "dimensions 100000x100000x100000 exceed the limit of 4294967296 samples");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "DimSize", "1000 1000 1000"); }),
            f + "truncated data: expected 1000000000 bytes, found 12");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementType", "MET_LONG_LONG"); }),
            f + "line 12: ElementType \"MET_LONG_LONG\" is not read (expected MET_UCHAR, "
                "MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT or MET_DOUBLE)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementNumberOfChannels", "3"); }),
            f + "line 13: ElementNumberOfChannels 3 (expected 1: dvrdiff reads scalar volumes)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "BinaryData", "False"); }),
            f + "line 3: BinaryData False: ASCII samples are not read (expected True)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "BinaryDataByteOrderMSB", "maybe"); }),
            f + "line 4: BinaryDataByteOrderMSB: \"maybe\" (expected True or False)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ObjectType", "Mesh"); }),
            f + "line 1: ObjectType \"Mesh\" (expected Image)");
  EXPECT_EQ(error_with([](Fields& x) { drop(x, "NDims"); }), f + "missing field \"NDims\"");
  EXPECT_EQ(error_with([](Fields& x) { x.insert(x.begin() + 1, {"NDims", "3"}); }),
            f + "line 3: field \"NDims\" appears twice");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementSpacing", "1 0 1"); }),
            f + "line 10: spacing 0 on axis 1 (expected a finite value > 0)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementSpacing", "1 1 -2"); }),
            f + "line 10: spacing -2 on axis 2 (expected a finite value > 0)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementSpacing", "1 nan 1"); }),
            f + "line 10: ElementSpacing: \"nan\" is not a finite number");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "Offset", "1 2"); }),
            f + "line 7: Offset has 2 values (expected 3)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "Origin", "0 0 1"); }),
            f + "line 13: Origin \"0 0 1\" disagrees with Offset \"-1 0.1 7\" (they are the same "
                "field)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "HeaderSize", "-2"); }),
            f + "line 13: HeaderSize -2 (expected >= -1)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementDataFile", "slice%03d.raw 1 2 1"); }),
            f + "line 13: ElementDataFile \"slice%03d.raw 1 2 1\": numbered file patterns are not "
                "read (expected LOCAL, a file or LIST)");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementDataFile", "LIST"); }, "a.raw\n"),
            f + "line 13: ElementDataFile LIST names 1 files, expected 2");
  EXPECT_EQ(error_with([](Fields& x) { set(x, "ElementDataFile", "none.raw"); }),
            (dir / "none.raw").string() + ": cannot open: no such file");
  EXPECT_EQ(error_with([](Fields&) {}, data.substr(0, 10)),
            f + "truncated data: expected 12 bytes, found 10");
  EXPECT_EQ(error_with([](Fields&) {}, data + "xy"), f + "too much data: expected 12 bytes, found 14");

  write_bytes(path, "ObjectType = Image\nNDims = 3\nDimSize 3 2 2\n");
  EXPECT_EQ(error_of([&] { read_metaimage(params_of(path)); }),
            f + "line 3: \"DimSize 3 2 2\" is not a field (expected Key = Value)");
  write_bytes(path, "ObjectType = Image\nNDims = 3\n");
  EXPECT_EQ(error_of([&] { read_metaimage(params_of(path)); }),
            f + "no ElementDataFile field in the header (expected it as the last field)");
  write_bytes(path, "");
  EXPECT_EQ(error_of([&] { read_metaimage(params_of(path)); }), f + "not a MetaImage file (empty file)");
  write_bytes(path, "NDims = 3" + std::string(1 << 20, ' '));
  EXPECT_EQ(error_of([&] { read_metaimage(params_of(path)); }),
            f + "no ElementDataFile field in the first 1 MiB (expected a header ending with it)");
}

TEST(MetaImage, CompressedDataErrors) {
  TempDir dir;
  const auto path = dir / "z.mha";
  const std::string f = path.string() + ": ";
  const std::string data = testing::encode_values(values_of("int16"), "int16", false);
  const std::string z = testing::zlib_bytes(data);
  Fields fields = fields_of("int16", false, "LOCAL");
  set(fields, "CompressedData", "True");
  auto error_with = [&](const Fields& x, const std::string& bytes) {
    write_bytes(path, testing::metaimage_header(x) + bytes);
    return error_of([&] { read_metaimage(params_of(path)); });
  };
  EXPECT_EQ(error_with(fields, testing::zlib_bytes(data.substr(0, 20))),
            f + "truncated data: expected 24 bytes, found 20 after decompression");
  EXPECT_NE(error_with(fields, z.substr(0, z.size() - 6)).find("(the zlib stream is cut short)"),
            std::string::npos);
  EXPECT_EQ(error_with(fields, "not zlib at all"),
            f + "zlib data is corrupt (zlib: incorrect header check)");
  EXPECT_EQ(error_with(fields, testing::zlib_bytes(data + "more")),
            f + "too much data: expected 24 bytes after decompression, found more");
  Fields sized = fields;
  set(sized, "CompressedDataSize", std::to_string(z.size() + 1));
  EXPECT_EQ(error_with(sized, z), f + "line 13: CompressedDataSize " + std::to_string(z.size() + 1) +
                                      " but z.mha holds " + std::to_string(z.size()) +
                                      " bytes of data");
  set(fields, "HeaderSize", "4");
  EXPECT_EQ(error_with(fields, z), f + "line 13: HeaderSize 4 with CompressedData (expected 0)");
}

}  // namespace
}  // namespace dvrdiff::data
