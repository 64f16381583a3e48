// Writes the seed corpora and dictionaries of the fuzz targets (nothing of them is committed):
//   make_seeds DIR  ->  DIR/{nrrd,raw,den,nifti,metaimage,vti,spec,exr,deep,study,png}/seed-NNN
//   and DIR/*.dict
// The seeds are valid files of every kind the readers accept plus near misses of each
// check; the dictionaries hold the NRRD field and type names, every spec key and enum
// value that the presets spell, EXR attribute names and types, PNG chunk types and the keys
// of the study files. EXR and PNG seeds are written by dvrdiff's own writers (io/), the
// study seeds are the files of studies/.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "data/den.hpp"
#include "data/generators.hpp"
#include "data/nrrd.hpp"
#include "fuzz/seed_corpus.hpp"
#include "fuzz/volume_seeds.hpp"
#include "io/deep_exr.hpp"
#include "io/exr.hpp"
#include "io/png.hpp"

namespace fs = std::filesystem;
using namespace dvrdiff;

namespace {

using fuzz::Corpus;
using fuzz::write_dict;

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


std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Replaces the first `from` in `bytes` by `to` (the same length: offsets stay valid).
std::string replaced(std::string bytes, const std::string& from, const std::string& to) {
  const std::size_t at = bytes.find(from);
  if (at != std::string::npos) bytes.replace(at, from.size(), to);
  return bytes;
}

// `bytes` with the int32 size field of attribute NAME (type TYPE) set to `size`.
std::string with_attribute_size(std::string bytes, const std::string& name,
                                const std::string& type, std::int32_t size) {
  const std::string key = name + '\0' + type + '\0';
  const std::size_t at = bytes.find(key);
  if (at != std::string::npos) std::memcpy(bytes.data() + at + key.size(), &size, 4);
  return bytes;
}

Image test_image(int w, int h, const std::vector<std::string>& extras) {
  Image im(w, h);
  for (std::size_t p = 0; p < im.pixels().size(); ++p) {
    const float v = float(p) / float(im.pixels().size());
    im.pixels()[p] = {v, v * 0.5f, 1 - v, p % 3 == 0 ? 0.0f : 1.0f};
  }
  for (std::size_t c = 0; c < extras.size(); ++c) {
    std::vector<float> values(im.pixel_count());
    for (std::size_t p = 0; p < values.size(); ++p) values[p] = float(p * (c + 1)) - 1.5f;
    if (!values.empty()) values[0] = NAN;
    im.set_channel(extras[c], std::move(values));
  }
  return im;
}

void exr_seeds(const fs::path& dir, const fs::path& scratch) {
  Corpus c(dir);
  const fs::path f = scratch / "seed.exr";
  const std::string short_spec = R"({"algorithm": {"preset": "levoy"}})";
  auto written = [&](const Image& im, const std::string& spec, const char* version) {
    io::write_exr(im, f, spec, version);
    return read_bytes(f);
  };
  c.add(written(test_image(1, 1, {}), "", nullptr));
  c.add(written(test_image(2, 2, {}), short_spec, io::writer_version()));
  c.add(written(test_image(3, 2, {"depth"}), short_spec, "0.0.1"));
  c.add(written(test_image(2, 3, {"z", "alpha_raw", "n"}), "", io::writer_version()));
  c.add(written(test_image(4, 1, {"nsd"}), dump_spec(default_spec()), io::writer_version()));
  const std::string base = written(test_image(3, 2, {"b", "a"}), short_spec, "0.1.0");
  c.add(base);
  // Near misses: cut short, a channel renamed (the dvrdiff/channels order no longer
  // matches), attribute sizes beyond the file, negative, or a type of another size.
  c.add(base.substr(0, base.size() / 2));
  c.add(base.substr(0, 400));
  c.add(replaced(base, std::string("b\0", 2), std::string("c\0", 2)));
  c.add(with_attribute_size(base, io::kSpecAttribute, "string", 0x7fffffff));
  c.add(with_attribute_size(base, io::kSpecAttribute, "string", -1));
  c.add(with_attribute_size(base, io::kChannelOrderAttribute, "stringvector", 3));
  c.add(with_attribute_size(base, "dataWindow", "box2i", 15));
  c.add(replaced(base, "dvrdiff/version\0string", std::string("dvrdiff/version\0int\0\0\0\0", 23)));
  // A deep file where a flat one is expected.
  io::write_deep_exr(SampleRecords(1, 1), f, "");
  c.add(read_bytes(f));
  std::cout << "exr: " << c.size() << " seeds\n";
}

void deep_seeds(const fs::path& dir, const fs::path& scratch) {
  Corpus c(dir);
  const fs::path f = scratch / "seed.exr";
  auto written = [&](const SampleRecords& r, const std::string& spec) {
    io::write_deep_exr(r, f, spec);
    return read_bytes(f);
  };
  auto record = [](float t0, float alpha, std::uint32_t source) {
    SampleRecord s;
    s.t0 = t0;
    s.t1 = t0 + 0.5f;
    s.r = s.g = s.b = alpha * 0.5f;
    s.alpha = s.alpha_raw = alpha;
    s.accumulated_alpha = alpha;
    s.scalar = t0 * 10;
    s.source = source;
    return s;
  };
  c.add(written(SampleRecords(1, 1), ""));
  c.add(written(SampleRecords(2, 2), R"({"algorithm": {"preset": "levoy"}})"));
  c.add(written(SampleRecords::from_lists(1, 1, {{record(1, 0.5f, 7)}}), ""));
  const SampleRecords varied = SampleRecords::from_lists(
      3, 2, {{}, {record(0, 0.25f, 1)}, {record(0, 0.1f, 2), record(1, 0.9f, 3)}, {},
             {record(2, 1, kNoSource)}, {record(0, 0, 0), record(0.5f, 0.5f, 1), record(1, 1, 2)}});
  const std::string base = written(varied, R"({"image": {"width": 3, "height": 2}})");
  c.add(base);
  // Near misses: channels of a foreign file (dvrdiff's renamed: the reader fills them in),
  // cut short, the spec's size beyond the file, a flat file where a deep one is expected.
  c.add(replaced(base, std::string("ZBack\0", 6), std::string("ZBacl\0", 6)));
  c.add(replaced(base, std::string("scalar\0", 7), std::string("scalbr\0", 7)));
  c.add(replaced(base, std::string("accumulated_alpha\0", 18), std::string("accumulated_alphb\0", 18)));
  c.add(base.substr(0, base.size() - 20));
  c.add(with_attribute_size(base, io::kSpecAttribute, "string", 0x40000000));
  io::write_exr(test_image(2, 1, {}), f, "");
  c.add(read_bytes(f));
  std::cout << "deep: " << c.size() << " seeds\n";
}

// A PNG chunk: length, type, data, CRC of type and data.
std::string png_chunk(const std::string& type, const std::string& data) {
  std::string out;
  const auto n = static_cast<std::uint32_t>(data.size());
  for (int b = 3; b >= 0; --b) out += char((n >> (8 * b)) & 0xff);
  const std::string body = type + data;
  out += body;
  const auto crc = static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  for (int b = 3; b >= 0; --b) out += char((crc >> (8 * b)) & 0xff);
  return out;
}

// A PNG of one row per string in `rows` (each: filter byte, then the packed samples).
std::string png_bytes(int w, int h, int depth, int colour, int interlace,
                      const std::string& rows, const std::string& extra_chunks = "") {
  std::string ihdr;
  for (std::uint32_t v : {std::uint32_t(w), std::uint32_t(h)})
    for (int b = 3; b >= 0; --b) ihdr += char((v >> (8 * b)) & 0xff);
  ihdr += char(depth);
  ihdr += char(colour);
  ihdr += '\0';
  ihdr += '\0';
  ihdr += char(interlace);
  uLongf size = compressBound(static_cast<uLong>(rows.size()));
  std::string z(size, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(rows.data()),
           static_cast<uLong>(rows.size()));
  z.resize(size);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + extra_chunks +
         png_chunk("IDAT", z) + png_chunk("IEND", "");
}

void png_seeds(const fs::path& dir, const fs::path& scratch) {
  Corpus c(dir);
  const fs::path f = scratch / "seed.png";
  auto written = [&](const Image& im, const std::string& spec) {
    io::write_png(im, {0.1f, 0.2f, 0.3f}, f, spec);
    return read_bytes(f);
  };
  c.add(written(test_image(1, 1, {}), ""));
  c.add(written(test_image(3, 2, {}), R"({"algorithm": {"preset": "levoy"}})"));
  c.add(written(test_image(2, 2, {}), dump_spec(default_spec())));  // compressed text
  const std::string text = png_chunk("tEXt", std::string("dvrdiff-spec\0{}", 15));
  const std::string ztxt = [] {
    std::string z(64, '\0');
    uLongf n = z.size();
    compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>("{}"), 2);
    z.resize(n);
    return png_chunk("zTXt", std::string("dvrdiff-spec\0\0", 14) + z);
  }();
  c.add(png_bytes(2, 1, 1, 0, 0, std::string("\0\x80", 2), text));          // grey, 1 bit
  c.add(png_bytes(1, 2, 4, 0, 0, std::string("\0\xf0\0\x10", 4)));          // grey, 4 bits
  c.add(png_bytes(1, 1, 16, 6, 0, std::string("\0\x12\x34\x56\x78\x9a\xbc\xde\xf0", 9), ztxt));
  c.add(png_bytes(2, 1, 8, 3, 0, std::string("\0\x00\x01", 3),
                  png_chunk("PLTE", std::string("\xff\0\0\0\xff\0", 6)) +
                      png_chunk("tRNS", std::string("\x80", 1))));  // palette
  c.add(png_bytes(1, 1, 8, 4, 1, std::string("\0\x40\x80", 3)));  // grey + alpha, interlaced
  c.add(png_bytes(1, 1, 16, 2, 0, std::string("\0\1\2\3\4\5\6", 7)));
  const std::string base = written(test_image(2, 2, {}), "{}");
  c.add(base.substr(0, base.size() - 12));  // no IEND
  c.add(base.substr(0, 33));                // the IHDR only
  std::cout << "png: " << c.size() << " seeds\n";
}

void study_seeds(const fs::path& dir, const fs::path& dict) {
  Corpus c(dir);
  std::set<std::string> words = {"{", "}", "[", "]", ":", ",", "\"id\"", "\"images\"",
                                 "\"comparisons\"", "\"maps\"", "\"vary\"", "\"key\"",
                                 "\"values\"", "\"reference\"", "\"alphas\"", "1e400",
                                 "\"a.exr\"", "=", "image.width=", "0.5,1"};
  const fs::path root = DVRDIFF_SOURCE_DIR;
  for (const fs::path folder : {root / "studies", root / "studies" / "accuracy"}) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(folder))
      if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
      const std::string text = read_bytes(p);
      c.add(text);
      const Json j = Json::parse(text, nullptr, false);
      if (!j.is_discarded()) collect_words(j, words);
    }
  }
  c.add(R"({"name": "n", "title": "t", "images": [{"id": "A", "spec": {}}, {"id": "B"}],
 "comparisons": [{"name": "A-B", "inputs": ["A", "B"], "alphas": [0.5, 1]}],
 "maps": [{"name": "M", "images": ["A"], "alphas": [0.25]}]})");
  c.add(R"({"spec": {"algorithm": {"preset": "levoy"}}, "vary": [{"key": "image.width",
 "values": [8, 16]}], "reference": {"image": {"width": 32}}})");
  c.add(R"({"spec": "levoy", "vary": [{"key": "k", "values": ["a"]}], "reference": "ref.exr"})");
  c.add("image.width=8,16,[1,2],{\"a\":1}\nreconstruction.sampling.step=\"0.5\",1e400\n");
  write_dict(dict, words);
  std::cout << "study: " << c.size() << " seeds, " << words.size() << " dictionary words\n";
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
  fuzz::nifti_seeds(out / "nifti", out / "nifti.dict");
  fuzz::metaimage_seeds(out / "metaimage", out / "metaimage.dict");
  fuzz::vti_seeds(out / "vti", out / "vti.dict");
  spec_seeds(out / "spec", out / "spec.dict");
  const fs::path scratch = out / "scratch";
  fs::create_directories(scratch);
  exr_seeds(out / "exr", scratch);
  deep_seeds(out / "deep", scratch);
  png_seeds(out / "png", scratch);
  fs::remove_all(scratch);
  study_seeds(out / "study", out / "study.dict");
  const std::set<std::string> exr_words = {
      std::string("\x76\x2f\x31\x01", 4), std::string("\x02\0\0\0", 4),
      std::string("\x02\x02\0\0", 4), std::string("\x02\x08\0\0", 4),
      std::string("\x02\x10\0\0", 4), std::string("\xff\xff\xff\x7f", 4),
      std::string("\0\0\0\x80", 4), "channels", "chlist", "compression", "dataWindow",
      "displayWindow", "box2i", "box2f", "lineOrder", "pixelAspectRatio", "float",
      "screenWindowCenter", "screenWindowWidth", "v2f", "string", "stringvector", "int",
      "dvrdiff/spec", "dvrdiff/version", "dvrdiff/channels", "tiles", "tiledesc", "type",
      "scanlineimage", "tiledimage", "deepscanline", "deeptile", "chunkCount", "name",
      "version", "maxSamplesPerPixel", "R", "G", "B", "A", "Z", "ZBack", "scalar", "alpha_raw",
      "accumulated_alpha", "source", "opaque"};
  write_dict(out / "exr.dict", exr_words);
  write_dict(out / "deep.dict", exr_words);
  write_dict(out / "png.dict",
             {std::string("\x89PNG\r\n\x1a\n", 8), "IHDR", "IDAT", "IEND", "PLTE", "tEXt",
              "zTXt", "iTXt", "tRNS", "gAMA", "sRGB", "bKGD", "dvrdiff-spec",
              std::string("\xff\xff\xff\x7f", 4), std::string("\0\0\0\0", 4)});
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
