#include "fuzz/volume_seeds.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "fuzz/seed_corpus.hpp"
#include "tests/data/volume_writers.hpp"

namespace dvrdiff::fuzz {
namespace {

namespace fs = std::filesystem;
namespace w = data::testing;


std::vector<double> eight_values() { return {0, 1, 2, 3, 100, 5, 6, 7}; }

}  // namespace

void nifti_seeds(const fs::path& dir, const fs::path& dict) {
  Corpus c(dir);
  for (int version : {1, 2})
    for (bool big : {false, true})
      for (const std::string type : w::kSampleTypes) {
        w::NiftiHeader h;
        h.version = version;
        h.big = big;
        h.datatype = w::nifti_datatype(type);
        h.dim = {3, 2, 2, 2};
        h.pixdim = {1, 0.5, 1, 2};
        c.add(w::nifti_header(h) + w::encode_values(eight_values(), type, big));
      }
  w::NiftiHeader h;
  h.dim = {3, 2, 2, 2};
  const std::string data = w::encode_values(eight_values(), "uint8", false);
  c.add(w::gzip_bytes(w::nifti_header(h) + data));
  h.scl_slope = 2, h.scl_inter = -1, h.sform_code = 1;
  h.srow = {{{0, 1, 0, 5}, {1, 0, 0, 6}, {0, 0, 1, 7}}};
  c.add(w::nifti_header(h) + data);
  h = w::NiftiHeader{};
  h.dim = {3, 2, 2, 2};
  h.qform_code = 1, h.quatern = {0, 0, 1}, h.pixdim = {-1, 1, 1, 1};
  c.add(w::nifti_header(h) + data);
  h.pair = true;  // in.img (64 bytes) beside it
  h.dim = {3, 4, 4, 4};
  c.add(w::nifti_header(h));
  h.pair = false;
  h.dim = {4, 2, 2, 2, 1};
  c.add(w::nifti_header(h) + data);
  h.dim = {3, 30000, 30000, 30000};
  c.add(w::nifti_header(h) + data);
  h.dim = {3, 2, 2, 2};
  h.vox_offset = 1e30;
  c.add(w::nifti_header(h) + data);
  h.vox_offset = -1;
  h.datatype = 128;
  c.add(w::nifti_header(h) + data);
  w::NiftiHeader two;
  two.version = 2;
  two.dim = {3, 4000000000, 4000000000, 4000000000};
  c.add(w::nifti_header(two) + data);
  write_dict(dict, {std::string("n+1\0", 4), std::string("ni1\0", 4), std::string("n+2\0", 4),
                    std::string("ni2\0", 4), std::string("\x5c\x01\0\0", 4),
                    std::string("\0\0\x01\x5c", 4), std::string("\x1c\x02\0\0", 4),
                    std::string("\x1f\x8b", 2), std::string("\xff\xff\xff\x7f", 4),
                    std::string("\0\0\xc0\x7f", 4), std::string("\0\0\x80\x7f", 4)});
  std::cout << "nifti: " << c.size() << " seeds\n";
}

void metaimage_seeds(const fs::path& dir, const fs::path& dict) {
  Corpus c(dir);
  auto fields = [](const std::string& type, bool msb, const std::string& file) {
    return std::vector<std::pair<std::string, std::string>>{
        {"ObjectType", "Image"},           {"NDims", "3"},
        {"BinaryData", "True"},            {"BinaryDataByteOrderMSB", msb ? "True" : "False"},
        {"CompressedData", "False"},       {"TransformMatrix", "1 0 0 0 1 0 0 0 1"},
        {"Offset", "-1 0.5 7"},            {"ElementSpacing", "0.5 1 2"},
        {"DimSize", "2 2 2"},              {"ElementType", w::met_type(type)},
        {"ElementDataFile", file}};
  };
  for (const std::string type : w::kSampleTypes)
    for (bool msb : {false, true})
      c.add(w::metaimage_header(fields(type, msb, "LOCAL")) +
            w::encode_values(eight_values(), type, msb));
  auto f = fields("uint8", false, "LOCAL");
  f[4].second = "True";
  c.add(w::metaimage_header(f) + w::zlib_bytes(w::encode_values(eight_values(), "uint8", false)));
  c.add(w::metaimage_header(fields("uint8", false, "d8.raw")));
  auto compressed = fields("uint8", false, "z8.raw");
  compressed[4].second = "True";
  c.add(w::metaimage_header(compressed));
  auto list = fields("uint8", false, "LIST");
  c.add(w::metaimage_header(list) + "d8.raw\n");
  list[8].second = "2 2 4";
  c.add(w::metaimage_header(list) + "d8.raw\nd8.raw\n");
  auto skip = fields("uint8", false, "d64.raw");
  skip.insert(skip.end() - 1, {"HeaderSize", "-1"});
  c.add(w::metaimage_header(skip));
  skip[skip.size() - 2].second = "56";
  c.add(w::metaimage_header(skip));
  auto rotated = fields("int16", true, "LOCAL");
  rotated[5].second = "0 1 0 1 0 0 0 0 1";
  rotated.insert(rotated.begin(), {"Comment", "x = y"});
  c.add(w::metaimage_header(rotated) + w::encode_values(eight_values(), "int16", true));
  auto huge = fields("float64", false, "LOCAL");
  huge[8].second = "100000 100000 100000";
  c.add(w::metaimage_header(huge));
  write_dict(dict, {"ObjectType = Image\n", "NDims = 3\n", "DimSize = ", "ElementType = ",
                    "ElementDataFile = ", "LOCAL", "LIST", "LIST 2D", "LIST 3D", "d8.raw",
                    "d64.raw", "z8.raw", "BinaryData = ", "BinaryDataByteOrderMSB = ",
                    "ElementByteOrderMSB = ", "CompressedData = ", "CompressedDataSize = ",
                    "ElementSpacing = ", "ElementSize = ", "Offset = ", "Origin = ",
                    "Position = ", "TransformMatrix = ", "HeaderSize = ",
                    "ElementNumberOfChannels = ", "True", "False", "MET_UCHAR", "MET_CHAR",
                    "MET_USHORT", "MET_SHORT", "MET_UINT", "MET_INT", "MET_FLOAT", "MET_DOUBLE",
                    "MET_LONG", "-1", "nan", "1e308", "9223372036854775807"});
  std::cout << "metaimage: " << c.size() << " seeds\n";
}

void vti_seeds(const fs::path& dir, const fs::path& dict) {
  Corpus c(dir);
  const char* vtk_types[] = {"UInt8", "Int8", "UInt16", "Int16", "UInt32", "Int32", "Float32", "Float64"};
  for (int t = 0; t < 8; ++t)
    for (const char* format : {"ascii", "binary", "appended"})
      for (const char* compressor : {"", "vtkZLibDataCompressor"}) {
        if (std::string(format) == "ascii" && *compressor) continue;
        w::VtiFile v;
        v.type = vtk_types[t];
        v.format = format;
        v.compressor = compressor;
        v.extent = {0, 1, 0, 1, 0, 1};
        v.block_size = 5;
        v.header_type = t % 2 ? "UInt64" : "UInt32";
        v.big = t % 3 == 0;
        v.encoding = t % 2 ? "base64" : "raw";
        c.add(w::vti_file(v, w::encode_values(eight_values(), w::kSampleTypes[t], v.big), "0 1 2 3 100 5 6 7"));
      }
  w::VtiFile v;
  v.extent = {3, 4, -1, 0, 7, 8};
  v.direction = "0 1 0 1 0 0 0 0 1";
  v.extra_arrays = "        <DataArray type=\"Float32\" Name=\"x\" format=\"ascii\">1 2 3 4 5 6 7 8</DataArray>\n";
  c.add(w::vti_file(v, w::encode_values(eight_values(), "uint8", false)));
  v = w::VtiFile{};
  v.extent = {0, 99999, 0, 99999, 0, 99999};
  v.compressor = "vtkZLibDataCompressor";
  c.add(w::vti_file(v, std::string(64, '\0')));
  write_dict(dict, {"<VTKFile", "</VTKFile>", "<ImageData", "</ImageData>", "<Piece", "</Piece>",
                    "<PointData", "</PointData>", "<CellData", "<DataArray", "</DataArray>",
                    "<AppendedData", "</AppendedData>", "<?xml version=\"1.0\"?>", "<!--", "-->",
                    "<![CDATA[", "]]>", "type=\"ImageData\"", "byte_order=\"BigEndian\"",
                    "byte_order=\"LittleEndian\"", "header_type=\"UInt64\"",
                    "compressor=\"vtkZLibDataCompressor\"", "WholeExtent=", "Extent=", "Origin=",
                    "Spacing=", "Direction=", "Scalars=", "Name=", "NumberOfComponents=",
                    "format=\"ascii\"", "format=\"binary\"", "format=\"appended\"", "offset=",
                    "encoding=\"raw\"", "encoding=\"base64\"", "UInt8", "Int8", "UInt16", "Int16",
                    "UInt32", "Int32", "Float32", "Float64", "Int64", "&amp;", "&lt;", "==", "_",
                    "/>"});
  std::cout << "vti: " << c.size() << " seeds\n";
}

}  // namespace dvrdiff::fuzz
