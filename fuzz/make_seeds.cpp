// Writes the seed corpora and dictionaries of the fuzz targets (nothing of them is committed):
//   make_seeds DIR  ->  DIR/{nrrd,raw,den,spec}/seed-NNN and DIR/{nrrd,spec}.dict
// The seeds are valid files of every kind the readers accept plus near misses of each
// check; the dictionaries hold the NRRD field and type names and every spec key and enum
// value that the presets spell.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "core/presets.hpp"
#include "core/spec_json.hpp"
#include "data/den.hpp"
#include "data/generators.hpp"
#include "data/nrrd.hpp"

namespace fs = std::filesystem;
using namespace dvrdiff;

namespace {

class Corpus {
 public:
  Corpus(const fs::path& dir) : dir_(dir) { fs::create_directories(dir); }
  void add(const std::string& bytes) {
    char name[32];
    std::snprintf(name, sizeof name, "seed-%03d", n_++);
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  }
  int size() const { return n_; }

 private:
  fs::path dir_;
  int n_ = 0;
};

void write_dict(const fs::path& path, const std::set<std::string>& words) {
  std::ofstream out(path);
  for (const std::string& w : words) {
    out << '"';
    for (char c : w) {
      if (c == '"' || c == '\\') out << '\\' << c;
      else if (c == '\n') out << "\\x0A";
      else out << c;
    }
    out << "\"\n";
  }
}

// nrrd_file_bytes without its comment lines (the harness skips headers naming paths).
std::string strip_comments(const std::string& file) {
  std::string out;
  std::size_t pos = 0;
  bool in_header = true;
  while (in_header && pos < file.size()) {
    const std::size_t end = file.find('\n', pos);
    const std::string line = file.substr(pos, end - pos);
    if (line.empty()) in_header = false;
    if (line.empty() || line[0] != '#') out += line + "\n";
    pos = end + 1;
  }
  return out + file.substr(pos);
}

void nrrd_seeds(const fs::path& dir) {
  Corpus c(dir);
  const Volume small = data::ramp(2, RampAxis::X, 0, 200);
  for (ScalarType t : {ScalarType::U8, ScalarType::U16, ScalarType::I16, ScalarType::F32})
    for (data::NrrdEncoding e : {data::NrrdEncoding::Raw, data::NrrdEncoding::Gzip})
      c.add(strip_comments(data::nrrd_file_bytes(small, e, t)));
  c.add(strip_comments(data::nrrd_file_bytes(data::checkerboard(3, 1, 0, 255),
                                             data::NrrdEncoding::Gzip, ScalarType::U8)));
  const std::string u8 = "type: uchar\ndimension: 3\nsizes: 2 2 2\n";
  const std::string eight(8, '\x11');
  c.add("NRRD0004\n" + u8 + "encoding: raw\n\n" + eight);
  c.add("NRRD0001\n" + u8 + "encoding: raw\nspacings: 1 nan 2\naxis mins: 0 nan 1\n\n" + eight);
  c.add("NRRD0005\n" + u8 + "encoding: raw\nspace: right-anterior-superior\n"
        "space directions: (1,0,0) (0,0.5,0) (0,0,2)\nspace origin: (1,2,3)\n\n" + eight);
  c.add("NRRD0004\n" + u8 + "encoding: raw\nline skip: 2\nbyte skip: 3\n\nab\ncd\nxyz" + eight);
  c.add("NRRD0004\n" + u8 + "encoding: raw\nbyte skip: -1\n\nsome junk before" + eight);
  c.add("NRRD0004\n" + u8 + "encoding: raw\nbyte skip: 9223372036854775807\n\n" + eight);
  c.add("NRRD0004\n" + u8 + "encoding: gzip\nbyte skip: 9223372036854775000\n\n" + eight);
  c.add("NRRD0004\n" + u8 + "encoding: raw\nline skip: 9223372036854775807\n\n" + eight);
  c.add("NRRD0004\n" + u8 + "encoding: raw\ndata file: d8.raw\n");
  c.add("NRRD0004\n" + u8 + "encoding: gzip\ndata file: d8.gz\n");
  c.add("NRRD0004\n" + u8 + "encoding: raw\ndata file: d64.raw\nbyte skip: 56\n");
  c.add("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 4\nencoding: raw\n"
        "data file: LIST 3\nd8.raw\nd8.raw\n");
  c.add("NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
        "encoding: raw\ndata file: LIST 2\nd8.raw\nd8.raw\n");
  c.add("NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 4\nendian: little\nencoding: raw\n"
        "data file: d64.raw\n");
  c.add("NRRD0004\ntype: short\ndimension: 3\nsizes: 4294967296 1 1\nendian: little\n"
        "encoding: gzip\n\n");
  c.add("NRRD0004\n" + u8 + "encoding: raw\ncontent: x\nkinds: domain domain domain\n"
        "centers: cell cell cell\nkey:=value\n\n" + eight);
  c.add("NRRD0004\r\n" + std::string("type: uchar\r\ndimension: 3\r\nsizes: 2 2 2\r\n") +
        "encoding: raw\r\n\r\n" + eight);
  std::cout << "nrrd: " << c.size() << " seeds\n";
}

std::string option_bytes(int type, int flags, Dims dims, std::int64_t header_bytes,
                         std::array<double, 3> spacing = {1, 1, 1},
                         std::array<double, 3> origin = {0, 0, 0}) {
  std::string out(82, '\0');
  out[0] = char(type);
  out[1] = char(flags);
  for (int a = 0; a < 3; ++a) std::memcpy(out.data() + 2 + 8 * a, &dims[a], 8);
  std::memcpy(out.data() + 26, &header_bytes, 8);
  for (int a = 0; a < 3; ++a) {
    std::memcpy(out.data() + 34 + 8 * a, &spacing[a], 8);
    std::memcpy(out.data() + 58 + 8 * a, &origin[a], 8);
  }
  return out;
}

void raw_seeds(const fs::path& dir) {
  Corpus c(dir);
  const std::string bytes = "\x00\x01\x02\x03\x7f\x80\xfe\xff\x00\x00\x80\x3f\x00\x00\xc0\x7f";
  for (int type = 0; type < 4; ++type)
    for (int flags : {0, 1, 2, 3, 12, 15}) {
      const std::int64_t size = type == 0 ? 1 : (type == 3 ? 4 : 2);
      c.add(option_bytes(type, flags, {16 / size, 1, 1}, 0, {0.5, 1, 2}, {-1, 0, 1}) +
            std::string(bytes.data(), 16));
    }
  c.add(option_bytes(0, 0, {2, 2, 2}, 8) + std::string(16, 'h'));
  c.add(option_bytes(3, 2, {2, 1, 1}, 0) + std::string("\x00\x00\xc0\x7f\x00\x00\x80\xff", 8));
  c.add(option_bytes(0, 4, {2, 2, 2}, 0, {0, -1, NAN}) + std::string(8, 'x'));
  c.add(option_bytes(0, 8, {2, 2, 2}, 0, {1, 1, 1}, {INFINITY, 0, 0}) + std::string(8, 'x'));
  c.add(option_bytes(1, 0, {1 << 20, 1 << 20, 1 << 20}, 0) + std::string(8, 'x'));
  c.add(option_bytes(0, 0, {INT64_MAX, 2, 2}, INT64_MAX) + std::string(8, 'x'));
  c.add(option_bytes(0, 0, {0, 0, 0}, -1));
  std::cout << "raw: " << c.size() << " seeds\n";
}

std::string den_bytes(Dims dims, bool big, std::int64_t extra_length, const std::string& data) {
  std::vector<std::int16_t> shorts = {1};
  for (int group = 0; group < 3; ++group) {
    for (int a = 0; a < 3; ++a) shorts.push_back(0);
    for (int a = 0; a < 3; ++a) shorts.push_back(std::int16_t(dims[a] - 1));
    for (int a = 0; a < 3; ++a) shorts.push_back(std::int16_t(dims[a]));
  }
  shorts.push_back(0);
  std::string out;
  auto put = [&](std::uint32_t v, int n) {
    for (int b = 0; b < n; ++b) out += char((v >> (big ? 8 * (n - 1 - b) : 8 * b)) & 0xff);
  };
  for (std::int16_t s : shorts) put(std::uint16_t(s), 2);
  put(std::uint32_t(dims[0] * dims[1] * dims[2] + extra_length), 4);
  return out + data;
}

void den_seeds(const fs::path& dir) {
  Corpus c(dir);
  for (bool big : {false, true}) {
    c.add(den_bytes({2, 2, 2}, big, 0, std::string(8, '\x40')));
    c.add(den_bytes({3, 1, 2}, big, 0, "abcdef"));
    c.add(den_bytes({2, 2, 2}, big, 1, std::string(9, '\x40')));
    c.add(den_bytes({2, -2, 2}, big, 0, std::string(8, '\x40')));
    c.add(den_bytes({32767, 32767, 32767}, big, 0, ""));
  }
  c.add(den_bytes({2, 2, 2}, false, 0, "").substr(0, 40));
  c.add("\x01");
  std::cout << "den: " << c.size() << " seeds\n";
}

void collect_words(const Json& j, std::set<std::string>& words) {
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) {
      words.insert("\"" + it.key() + "\"");
      collect_words(*it, words);
    }
  else if (j.is_array())
    for (const Json& e : j) collect_words(e, words);
  else if (j.is_string())
    words.insert(j.dump());
}

void spec_seeds(const fs::path& dir, const fs::path& dict) {
  Corpus c(dir);
  std::set<std::string> words = {"{", "}", "[", "]", ":", ",", "=", ".", "true", "false",
                                 "null", "1e308", "1e999", "-1e999", "-0", "1e-320", "1e-999",
                                 "NaN", "\"view\"", "\\u0000", "\\ud800"};
  c.add(dump_spec(default_spec()));
  c.add("{}");
  for (const auto& info : preset_infos()) {
    const Spec s = preset_spec(info.name);
    collect_words(to_json(s), words);
    words.insert("\"" + std::string(info.name) + "\"");
    c.add(dump_spec(s));
    c.add(preset_patch(info.name).dump());
    c.add(std::string(info.name) + "\nimage.width=8\nimage.height=8\n");
  }
  c.add(R"({"algorithm": {"preset": "voltx"},
 "scene": {"volume": {"generator": "ramp", "n": 4, "axis": "x"}},
 "reconstruction": {"sampling": {"spacing": 0.5}}})");
  c.add(R"({"scene": {"volume": {"file": "v.raw", "type": "uint16", "endian": "big",
 "dims": [4, 4, 2], "header_bytes": 16, "spacing": [1, 1, 2], "origin": [0, 0, 0],
 "allow_nonfinite": true}}})");
  c.add(R"({"scene": {"volume": {"file": "v.nrrd", "spacing": [1, 1, 2]}},
 "classification": {"surface": {"type": "RB", "boundaries": [
   {"value": 0, "opacity": 0, "color": [0, 0, 0]}, {"value": 255, "opacity": 1, "color": 1}]}}})");
  c.add(R"({"classification": {"surface": {"type": "ISO", "contours": [
   {"value": 100, "thickness": 2, "opacity": 0.5}]}}, "gradient": {"method": "FILTER"}})");
  c.add(R"({"scene": {"lights": [{"direction": "view"}, {"direction": [1, 0, 0], "color": 0.5}]}})");
  c.add(R"({"color_lighting": {"lighting": "phong", "opacity_correction": {"convention": "exponential", "unit": 2}}})");
  c.add("levoy\nreconstruction.sampling.pattern=CF\ncolor_lighting.lighting.model=phong\n");
  c.add("image.width=1e400\nview.eye=[0,0,0]\nscene.volume.file=x.den\n");
  c.add("splatting\nreconstruction.footprint.radius=0\n");
  write_dict(dict, words);
  std::cout << "spec: " << c.size() << " seeds, " << words.size() << " dictionary words\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  fs::create_directories(out);
  nrrd_seeds(out / "nrrd");
  raw_seeds(out / "raw");
  den_seeds(out / "den");
  spec_seeds(out / "spec", out / "spec.dict");
  write_dict(out / "nrrd.dict",
             {"NRRD0001", "NRRD0004", "NRRD0005", "type: ", "dimension: ", "sizes: ",
              "spacings: ", "space directions: ", "space origin: ", "axis mins: ",
              "encoding: ", "endian: ", "data file: ", "datafile: ", "line skip: ",
              "byte skip: ", "lineskip: ", "byteskip: ", "space: ", "space dimension: ",
              "content: ", "kinds: ", "centers: ", "units: ", "uchar", "ushort", "short",
              "float", "uint8", "unsigned short int", "signed short", "int16_t", "raw",
              "gzip", "gz", "little", "big", "LIST", "LIST 2", "d8.raw", "d64.raw", "d8.gz",
              "none", "nan", "inf", "-1", "(1,0,0)", "9223372036854775807", "4294967296",
              "\n\n", ":="});
  return 0;
}
