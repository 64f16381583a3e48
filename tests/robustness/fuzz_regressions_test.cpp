// What the fuzz targets (fuzz/, scripts/fuzz.sh) and the hand-made bad inputs of
// docs/robustness.md found in the readers and the spec parser, each input generated here.
// Every test states the correct answer (a dvrdiff::Error of the right kind, naming the
// problem).
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "workflow/study_file.hpp"
#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "data/nrrd.hpp"
#include "data/volume_file.hpp"
#include "io/deep_exr.hpp"
#include "io/exr.hpp"
#include "io/inspect.hpp"
#include "io/png.hpp"

namespace dvrdiff {
namespace {

namespace fs = std::filesystem;

class TempFile {
 public:
  TempFile(const std::string& name, const std::string& bytes) {
    static std::atomic<int> n{0};
    path_ = fs::temp_directory_path() /
            ("dvrdiff-fuzzreg-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + "-" + name);
    std::ofstream(path_, std::ios::binary) << bytes;
  }
  ~TempFile() {
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

// The message of the dvrdiff::Error `f` throws, checking its kind; any other exception fails.
template <class F>
std::string error_of(F&& f, ErrorKind kind) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(kind)) << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw " << typeid(e).name() << " instead of dvrdiff::Error: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no dvrdiff::Error thrown";
  return {};
}

Volume read(const std::string& path) {
  FileParams p;
  p.path = path;
  return data::read_volume(p);
}

const std::string kHeader = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n";

// nrrd fuzzer, crash-ce6bd775: data/samples.cpp:56 read_raw_source() adds the byte skip to
// the attached header's length in int64: "runtime error: signed integer overflow: 93 +
// 9223372036854775807 cannot be represented in type 'long'". Without UBSan the offset wraps
// negative and the message is "too much data: expected 8 bytes, found 9223372036854775...".
TEST(FuzzRegressions, NrrdByteSkipPastInt64) {
  const TempFile f("skip.nrrd", kHeader + "encoding: raw\nbyte skip: 9223372036854775807\n\n" +
                                    std::string(8, 'x'));
  EXPECT_EQ(error_of([&] { read(f.str()); }, ErrorKind::Input),
            f.str() + ": truncated data: expected 8 bytes, found 0");
}

// The same skip with gzip encoding: read_gzip_source() computes byte_skip + expected (+ 1),
// and the wrapped size reaches std::string::resize: std::length_error escapes the reader,
// and the command says "internal error: basic_string::_M_replace_aux" (exit 4).
TEST(FuzzRegressions, NrrdGzipByteSkipPastInt64) {
  const TempFile f("skip.nrrd", kHeader + "encoding: gzip\nbyte skip: 9223372036854775807\n\n" +
                                    std::string(8, 'x'));
  const std::string message = error_of([&] { read(f.str()); }, ErrorKind::Input);
  EXPECT_EQ(message.rfind(f.str() + ": ", 0), 0u) << message;
}

// A byte skip that fits int64 is the truncated-data error it should be.
TEST(FuzzRegressions, NrrdLargeByteSkipIsTruncatedData) {
  const TempFile f("skip.nrrd", kHeader + "encoding: raw\nbyte skip: 4611686018427387904\n\n" +
                                    std::string(8, 'x'));
  EXPECT_EQ(error_of([&] { read(f.str()); }, ErrorKind::Input),
            f.str() + ": truncated data: expected 8 bytes, found 0");
}

// spec fuzzer, crash-237ce65e and crash-63514dd5: a --set value that is not UTF-8 becomes a
// JSON string nlohmann cannot dump; the error message's json_brief() (called from
// ObjectReader's constructor and from enumeration()) throws nlohmann::type_error 316, which
// the command reports as "internal error" (exit 4) instead of a spec error naming the key.
TEST(FuzzRegressions, SetValueThatIsNotUtf8) {
  const std::pair<const char*, const char*> cases[] = {
      {"image.width=\xff", "image.width"},          // json_integer
      {"gradient=ph\xd8", "gradient"},              // ObjectReader: not an object
      {"pipeline_order=CF\x8a", "pipeline_order"},  // enumeration: not a name
  };
  for (const auto& [assignment, key] : cases) {
    const std::string message =
        error_of([&] { load_spec("levoy", {assignment}); }, ErrorKind::Spec);
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
}

// A volume file whose name is not UTF-8 (a Latin-1 "café.nrrd") loads, but the spec cannot be
// written into the output files: dump_spec() throws nlohmann::type_error after the render.
TEST(FuzzRegressions, FileNameThatIsNotUtf8) {
  try {
    const Spec s = load_spec("levoy", {"scene.volume.file=caf\xe9.nrrd"});
    EXPECT_NO_THROW(dump_spec(s));
  } catch (const Error&) {
    SUCCEED();  // refusing the name up front, with a spec error, is also an answer
  }
}

// A number beyond double range: nlohmann's parser throws out_of_range 406, not parse_error,
// so load_spec() lets it through and the command says "internal error" (exit 4).
TEST(FuzzRegressions, NumberOutOfDoubleRange) {
  const TempFile f("big.json", R"({"reconstruction": {"termination": 1e400}})");
  const std::string message = error_of([&] { load_spec(f.str()); }, ErrorKind::Spec);
  EXPECT_EQ(message.rfind(f.str() + ": ", 0), 0u) << message;
}

// A key given twice in one object is a spec error naming it (JSON leaves the meaning
// undefined; taking the last silently would hide a typo); the same key in two objects is not.
TEST(FuzzRegressions, DuplicateKeysAreAnError) {
  const TempFile f("dup.json", R"({"image": {"width": 8, "width": 16}})");
  EXPECT_EQ(error_of([&] { load_spec(f.str()); }, ErrorKind::Spec),
            f.str() + ": invalid JSON: key \"width\" given twice in one object");
  const TempFile g("two.json", R"({"image": {"width": 8}, "scene": {"background": [0, 0, 0]},
                                  "view": {"eye": [0, 0, 4], "up": [0, 1, 0]}})");
  EXPECT_EQ(load_spec(g.str()).image.width, 8);
}

// ---- EXR headers that claim more than the file holds --------------------------------------

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The bytes of a small flat EXR written by write_exr, with a spec attribute of `spec_bytes`.
std::string small_exr(std::size_t spec_bytes = 2000) {
  Image image(4, 3);
  const TempFile f("small.exr", "");
  io::write_exr(image, f.str(), "{\"n\": \"" + std::string(spec_bytes, 'x') + "\"}");
  return file_bytes(f.str());
}

// Overwrites the little-endian value at `at` (an int32 or the four int32 of a box2i).
template <class T>
void poke(std::string& bytes, std::size_t at, T value) {
  ASSERT_LE(at + sizeof value, bytes.size());
  std::memcpy(bytes.data() + at, &value, sizeof value);
}

// Where the value of header attribute `name` of type `type` starts (its size field is the
// four bytes before).
std::size_t value_at(const std::string& bytes, const std::string& name, const std::string& type) {
  const std::string key = name + '\0' + type + '\0';
  const std::size_t at = bytes.find(key);
  EXPECT_NE(at, std::string::npos) << name;
  return at == std::string::npos ? 0 : at + key.size() + 4;
}

// A 36 KB EXR whose "dvrdiff/spec" claims 2 GiB made OpenEXR allocate 2.1 GB and spend 14 s
// in Imf::InputFile's constructor before "early end of file" (read_exr, inspect and so
// `dvrdiff info` and `compare`). The header is now read first and the claim refused before
// anything is allocated: the message names the attribute, the size and the file size.
TEST(FuzzRegressions, ExrAttributeClaimingMoreThanTheFileIsRefusedUpFront) {
  std::string bytes = small_exr(36000);
  poke(bytes, value_at(bytes, io::kSpecAttribute, "string") - 4, std::int32_t{0x7fffffff});
  const TempFile f("claims.exr", bytes);
  const std::string expected = f.str() +
                               ": header attribute \"dvrdiff/spec\" (string) claims 2147483647 "
                               "bytes, but the file has " + std::to_string(bytes.size()) + " bytes";
  EXPECT_EQ(error_of([&] { io::read_exr(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::inspect_image_file(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::read_deep_exr(f.str()); }, ErrorKind::Input), expected);
  poke(bytes, value_at(bytes, io::kSpecAttribute, "string") - 4, std::int32_t{-5});
  const TempFile g("negative.exr", bytes);
  EXPECT_EQ(error_of([&] { io::read_exr(g.str()); }, ErrorKind::Input),
            g.str() + ": header attribute \"dvrdiff/spec\" (string) has a negative size -5");
}

// A data window as tall as int allows needs 2^27 chunk offsets (ZIP: 16 lines a chunk) in a
// file of a few KB; OpenEXR would allocate the 1 GiB table first.
TEST(FuzzRegressions, ExrDataWindowNeedingMoreChunkOffsetsThanTheFileIsRefused) {
  std::string bytes = small_exr();
  const std::size_t window = value_at(bytes, "dataWindow", "box2i");
  poke(bytes, window + 12, std::int32_t{(1 << 30) - 1});  // ymax
  const TempFile f("tall.exr", bytes);
  const std::string expected = f.str() + ": data window 4x1073741824 needs 67108864 chunk "
                               "offsets (536870912 bytes), but the file has " +
                               std::to_string(bytes.size()) + " bytes";
  EXPECT_EQ(error_of([&] { io::read_exr(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::inspect_image_file(f.str()); }, ErrorKind::Input), expected);
}

// A window 2^28 wide and 3 high is one ZIP chunk, but decoding it takes 2^28 * 3 * (16 + 4
// per channel) bytes: line buffers in OpenEXR, the Image in read_exr.
TEST(FuzzRegressions, ExrDataWindowDecodingToMoreThanTheFileCanHoldIsRefused) {
  std::string bytes = small_exr();
  const std::size_t window = value_at(bytes, "dataWindow", "box2i");
  poke(bytes, window + 8, std::int32_t{(1 << 28) - 1});  // xmax
  const TempFile f("wide.exr", bytes);
  const std::string expected = f.str() + ": data window 268435456x3 with 4 channels: " +
                               std::to_string((std::uint64_t{1} << 28) * 3 * 32) +
                               " bytes to decode, more than 16384 times the file's " +
                               std::to_string(bytes.size()) + " bytes";
  EXPECT_EQ(error_of([&] { io::read_exr(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::inspect_image_file(f.str()); }, ErrorKind::Input), expected);
}

// A chunkCount (multipart and deep files) beyond the file is refused the same way.
TEST(FuzzRegressions, ExrChunkCountBeyondTheFileIsRefused) {
  SampleRecords records(2, 2);
  const TempFile f("deep.exr", "");
  io::write_deep_exr(records, f.str(), "");
  std::string bytes = file_bytes(f.str());
  const std::size_t at = bytes.find(std::string("chunkCount\0int\0", 15));
  if (at == std::string::npos) GTEST_SKIP() << "this OpenEXR writes no chunkCount";
  poke(bytes, at + 15 + 4, std::int32_t{0x7fffffff});
  const TempFile g("chunks.exr", bytes);
  EXPECT_EQ(error_of([&] { io::read_deep_exr(g.str()); }, ErrorKind::Input),
            g.str() + ": chunkCount 2147483647 needs 17179869176 bytes of chunk offsets, but the "
                      "file has " + std::to_string(bytes.size()) + " bytes");
}

// exr fuzzer (a unit of 3.3 s, RSS 300 MB): OpenEXR 3.1 reads a channel list, and every
// attribute of a fixed-size type, by its own layout and ignores the size field; the scan
// skipped by the size field. A 657-byte file whose "channels" claimed 18 bytes more than its
// list made the two part ways: OpenEXR read the next bytes as attributes the scan never
// saw, one of an unknown type claiming hundreds of MB, which it allocated and cleared
// before "early end of file". An attribute whose size disagrees with its value is refused.
TEST(FuzzRegressions, ExrAttributeSizesThatDisagreeWithTheirValuesAreRefused) {
  const std::string base = small_exr();
  auto size_at = [&](const std::string& bytes, std::size_t value) {
    std::int32_t size = 0;
    std::memcpy(&size, bytes.data() + value - 4, 4);
    return size;
  };
  std::string longer = base;
  const std::size_t channels = value_at(longer, "channels", "chlist");
  const std::int32_t list = size_at(longer, channels);
  poke(longer, channels - 4, list + 18);
  const TempFile f("chlist.exr", longer);
  const std::string expected = f.str() + ": header attribute \"channels\" (chlist) has size " +
                               std::to_string(list + 18) + ", but its value ends after " +
                               std::to_string(list) + " bytes";
  EXPECT_EQ(error_of([&] { io::read_exr(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::inspect_image_file(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::read_deep_exr(f.str()); }, ErrorKind::Input), expected);

  std::string shorter = base;
  poke(shorter, channels - 4, list - 18);  // the list's end falls in its last channel
  const TempFile g("short.exr", shorter);
  EXPECT_EQ(error_of([&] { io::read_exr(g.str()); }, ErrorKind::Input),
            g.str() + ": header attribute \"channels\" (chlist) has size " +
                std::to_string(list - 18) + ", but its value has no end (an empty channel "
                "name) within it");

  std::string fixed = base;
  poke(fixed, value_at(fixed, "compression", "compression") - 4, std::int32_t{5});
  const TempFile h("compression.exr", fixed);
  EXPECT_EQ(error_of([&] { io::read_exr(h.str()); }, ErrorKind::Input),
            h.str() + ": header attribute \"compression\" (compression) has size 5, but its "
                      "value is 1 bytes");

  // A string of a stringvector longer than the attribute: OpenEXR allocates its length.
  Image image(2, 2);
  image.set_channel("depth", std::vector<float>(4, 1.0f));
  const TempFile w("order.exr", "");
  io::write_exr(image, w.str(), "");
  std::string order = file_bytes(w.str());
  const std::size_t names = value_at(order, io::kChannelOrderAttribute, "stringvector");
  poke(order, names, std::int32_t{0x7fffffff});
  const TempFile v("vector.exr", order);
  EXPECT_EQ(error_of([&] { io::read_exr(v.str()); }, ErrorKind::Input),
            v.str() + ": header attribute \"" + io::kChannelOrderAttribute +
                "\" (stringvector) has size " + std::to_string(size_at(order, names)) +
                ", but its value holds a string of 2147483647 bytes at byte 0 of it");
  EXPECT_EQ(io::read_exr(w.str()).image.channels().size(), 1u);
}

// deep fuzzer, timeout-827b0d35: a name of 35 bytes in a file without the long-names flag.
// The scan read names of at most 31 bytes there and stopped, leaving the rest to OpenEXR,
// but OpenEXR 3.1 reads names of up to 255 bytes whatever the flag: the string attribute
// behind the name claimed 1.98 GB, which OpenEXR allocated and cleared (20 s under ASan).
TEST(FuzzRegressions, ExrLongAttributeNameDoesNotHideItsClaimFromTheScan) {
  std::string bytes = small_exr();
  const std::string key = std::string(io::kSpecAttribute) + '\0' + "string" + '\0';
  const std::size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::string name = io::kSpecAttribute + std::string(23, 'q');
  bytes.insert(at + std::string(io::kSpecAttribute).size(), std::string(23, 'q'));
  poke(bytes, at + name.size() + 8, std::int32_t{0x76000024});
  const TempFile f("name.exr", bytes);
  const std::string expected = f.str() + ": header attribute \"" + name + "\" (string) claims "
                               "1979711524 bytes, but the file has " +
                               std::to_string(bytes.size()) + " bytes";
  EXPECT_EQ(error_of([&] { io::read_deep_exr(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::read_exr(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::inspect_image_file(f.str()); }, ErrorKind::Input), expected);
}

// The sample counts of a deep file are known only after OpenEXR has read them; records for
// 53 million samples (2 GiB) in a file of a few hundred bytes are refused before they are
// allocated.
TEST(FuzzRegressions, DeepExrSampleCountsBeyondTheFileAreRefused) {
  SampleRecord r;
  r.t1 = 1;
  r.alpha = 0.5f;
  const SampleRecords records = SampleRecords::from_lists(1, 1, {{r}});
  const TempFile f("one.exr", "");
  io::write_deep_exr(records, f.str(), "");
  std::string bytes = file_bytes(f.str());
  // The one chunk: int32 y, uint64 packed count table size, packed and unpacked data sizes,
  // then the count table (one cumulative int32, stored as is: too short to compress).
  std::size_t chunk = 0;
  for (std::size_t at = 8; at + 8 <= bytes.size(); ++at) {
    std::uint64_t offset = 0;
    std::memcpy(&offset, bytes.data() + at, 8);
    if (offset == at + 8) {  // the offset table's one entry points just past itself
      chunk = offset;
      break;
    }
  }
  ASSERT_NE(chunk, 0u);
  std::uint64_t table_bytes = 0;
  std::memcpy(&table_bytes, bytes.data() + chunk + 4, 8);
  ASSERT_EQ(table_bytes, 4u);
  // OpenEXR checks the count against the chunk's unpacked data size (10 channels of 4 bytes
  // a sample), which the chunk states and only OpenEXR's own 2^31 limit bounds: claim both.
  constexpr std::int32_t kSamples = 0x7fffffff / 40;
  poke(bytes, chunk + 28, kSamples);
  poke(bytes, chunk + 20, std::uint64_t{kSamples} * 40);
  const TempFile g("counts.exr", bytes);
  EXPECT_EQ(error_of([&] { io::read_deep_exr(g.str()); }, ErrorKind::Input),
            g.str() + ": " + std::to_string(kSamples) + " samples: " +
                std::to_string(std::uint64_t{kSamples} * sizeof(SampleRecord)) +
                " bytes to decode, more than 16384 times the file's " +
                std::to_string(bytes.size()) + " bytes");
}

// ---- PNG headers that claim more than the file holds ---------------------------------------

// A PNG chunk: big-endian length, type, data, CRC-32 of type and data.
std::string png_chunk(const std::string& type, const std::string& data) {
  auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  const std::string body = type + data;
  const auto crc = static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  return be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc);
}

// An 8-bit RGB PNG whose IHDR claims w x h, with at most one scan line of pixel data, and
// `after_header` (raw bytes) between IHDR and IDAT.
std::string png_claiming(std::uint32_t w, std::uint32_t h, const std::string& after_header = "") {
  std::string ihdr;
  for (std::uint32_t v : {w, h})
    for (int b = 3; b >= 0; --b) ihdr += char((v >> (8 * b)) & 0xff);
  ihdr += std::string{8, 2, 0, 0, 0};  // depth 8, RGB, deflate, filter 0, no interlace
  const std::string row(1 + 3 * std::size_t{std::min<std::uint32_t>(w, 64)}, '\0');
  uLongf size = compressBound(static_cast<uLong>(row.size()));
  std::string z(size, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(row.data()),
           static_cast<uLong>(row.size()));
  z.resize(size);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + after_header +
         png_chunk("IDAT", z) + png_chunk("IEND", "");
}

// png fuzzer, timeout-c21c3630: a 94-byte PNG whose tEXt chunk (at byte 33, after IHDR)
// claims 0x7a00000f bytes. libpng 1.6 allocates and clears the chunk's length before it
// reads it: 2 GB and 38 s (under ASan) before "Read Error", in read_png, read_png_header and
// so `dvrdiff info`. The chunk lengths are now checked against the file before libpng runs.
TEST(FuzzRegressions, PngChunkLongerThanTheFileIsRefusedBeforeLibpngAllocatesIt) {
  const std::string bytes =
      png_claiming(2, 1, std::string("\x7a\x00\x00\x0ftEXtdvrdiff-spec\0{}", 23));
  const TempFile f("text.png", bytes);
  const std::string expected = f.str() + ": PNG chunk \"tEXt\" at byte 33 claims 2046820367 "
                               "bytes, but the file has " + std::to_string(bytes.size()) +
                               " bytes (truncated?)";
  EXPECT_EQ(error_of([&] { io::read_png(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::read_png_header(f.str()); }, ErrorKind::Input), expected);
  EXPECT_EQ(error_of([&] { io::inspect_image_file(f.str()); }, ErrorKind::Input), expected);
  // A file cut inside its image data is reported the same way, naming the chunk.
  const std::string whole = png_claiming(2, 1);
  const TempFile g("cut.png", whole.substr(0, whole.size() - 16));
  EXPECT_NE(error_of([&] { io::read_png(g.str()); }, ErrorKind::Input).find(": PNG chunk \"IDAT\" at byte 33 claims "),
            std::string::npos);
  EXPECT_EQ(io::read_png(TempFile("whole.png", whole).str()).width, 2);
}

// png fuzzer (peak RSS 2.3 GB and slow units): libpng accepts an IHDR of up to 10^6 x 10^6,
// and read_png allocated width * height * 3 bytes and the row pointers before reading a
// line, so a 70-byte file claiming 10^6 x 10^6 asked malloc for 3 TB (and 20000 x 20000
// cost 1.2 GB, touched while the missing lines were filled). The size is now checked
// against the file first, as the EXR readers do; the header alone still reads.
TEST(FuzzRegressions, PngSizeBeyondTheFileIsRefusedBeforeAllocating) {
  const std::string bytes = png_claiming(1000000, 1000000);
  const TempFile f("huge.png", bytes);
  const std::uint64_t claimed = std::uint64_t{1000000} * 1000000 * 3 + 1000000 * sizeof(void*);
  EXPECT_EQ(error_of([&] { io::read_png(f.str()); }, ErrorKind::Input),
            f.str() + ": image 1000000x1000000: " + std::to_string(claimed) +
                " bytes to decode, more than 16384 times the file's " +
                std::to_string(bytes.size()) + " bytes");
  const io::PngHeader header = io::read_png_header(f.str());
  EXPECT_EQ(header.width, 1000000);
  EXPECT_EQ(header.height, 1000000);
  EXPECT_EQ(io::inspect_image_file(f.str()).width, 1000000);
  // Just above the 64 MiB floor a small file is refused; below it the truncation is reported.
  const TempFile g("wide.png", png_claiming(8192, 2731));
  const std::uint64_t just_over = std::uint64_t{8192} * 2731 * 3 + 2731 * sizeof(void*);
  ASSERT_GT(just_over, std::uint64_t{64} << 20);
  EXPECT_NE(error_of([&] { io::read_png(g.str()); }, ErrorKind::Input)
                .find(": image 8192x2731: " + std::to_string(just_over) +
                      " bytes to decode, more than 16384 times"),
            std::string::npos);
  const TempFile h("short.png", png_claiming(64, 64));
  EXPECT_EQ(error_of([&] { io::read_png(h.str()); }, ErrorKind::Input).find("bytes to decode"),
            std::string::npos);
}

// ---- Study files and --vary arguments -----------------------------------------------------

// study fuzzer, crash-71d19692: parse_variation read each value with Json::parse and caught
// parse_error only; "1e400" throws out_of_range 406, which escaped `dvrdiff study accuracy
// --vary reconstruction.sampling.step=0.5,1e400` as an internal error (exit 4). Values are
// now read as --set reads them: a number beyond the double range is the string itself, and
// the spec check names it.
TEST(FuzzRegressions, VaryValueBeyondTheDoubleRange) {
  const workflow::Variation v = workflow::parse_variation("reconstruction.sampling.step=0.5,1e400,-1e999");
  ASSERT_EQ(v.values.size(), 3u);
  EXPECT_EQ(v.values[0], Json(0.5));
  EXPECT_EQ(v.values[1], Json("1e400"));
  EXPECT_EQ(v.values[2], Json("-1e999"));
  const std::string deep = "k=" + std::string(300, '[') + std::string(300, ']');
  EXPECT_EQ(error_of([&] { workflow::parse_variation(deep); }, ErrorKind::Spec),
            "--vary k: invalid JSON: nested deeper than 256 levels");
}

// The accuracy study parser read its file with Json::parse without exceptions and its
// "name", "title" and "notes" with Json::value, which throws type_error 302 for a value
// that is not a string: {"name": 1} was an internal error. It now reads the file as
// comparison studies are read (parse_json_text: position, depth, duplicate keys) and
// checks each text field's type.
TEST(FuzzRegressions, AccuracyStudyFieldsOfTheWrongType) {
  for (const char* key : {"name", "title", "notes"})
    EXPECT_EQ(error_of([&] {
                workflow::parse_accuracy_study(std::string("{\"") + key + "\": 1}", "a.json", "a");
              }, ErrorKind::Spec),
              std::string("a.json.") + key + ": 1 (expected a string)");
  EXPECT_EQ(error_of([&] { workflow::parse_accuracy_study("{\"name\": 1e400}", "a.json", "a"); },
                     ErrorKind::Spec),
            "a.json: line 1, column 10: invalid JSON: number 1e400 (expected a number within the "
            "double range)");
  EXPECT_EQ(error_of([&] { workflow::parse_accuracy_study("{\"spec\": {}, \"spec\": {}}", "a.json", "a"); },
                     ErrorKind::Spec),
            "a.json: invalid JSON: key \"spec\" given twice in one object");
  EXPECT_EQ(workflow::parse_accuracy_study("{\"name\": \"n\"}", "a.json", "a").title, "n");
}

}  // namespace
}  // namespace dvrdiff
