// What the fuzz targets (fuzz/, scripts/fuzz.sh) and the hand-made bad inputs of
// docs/robustness.md found in the readers and the spec parser, each input generated here.
// Every test states the correct answer (a dvrdiff::Error of the right kind, naming the
// problem).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <utility>

#include "core/presets.hpp"
#include "core/spec_json.hpp"
#include "data/nrrd.hpp"
#include "data/volume_file.hpp"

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

}  // namespace
}  // namespace dvrdiff
