// Cross-checks against Teem: teem-unu reads the NRRD files we write (values compared one
// by one), and we read what teem-unu writes (gzip, big endian, detached). Skipped when
// teem-unu (Debian package teem-apps) is not on PATH.
#include <gtest/gtest.h>

#include "tests/support/process.hpp"

#include <bit>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "data/nrrd.hpp"
#include "data/volume_file.hpp"
#include "tests/data/test_util.hpp"

namespace dvrdiff::data {
namespace {

using testing::sample_volume;
using testing::TempDir;

Volume read(const std::filesystem::path& path) {
  FileParams p;
  p.path = path.string();
  return read_volume(p);
}

bool have_unu() { return dvrdiff::test::have_command("teem-unu"); }

std::string run(const std::string& command) {
  const auto result = dvrdiff::test::run_command(command);
  EXPECT_EQ(result.code, 0) << command;
  return result.out;
}

TEST(NrrdTeem, UnuReadsWhatWeWrite) {
  if (!have_unu()) GTEST_SKIP() << "teem-unu is not installed";
  TempDir dir;
  for (ScalarType type : {ScalarType::U8, ScalarType::U16, ScalarType::I16, ScalarType::F32})
    for (NrrdEncoding enc : {NrrdEncoding::Raw, NrrdEncoding::Gzip}) {
      const Volume v = sample_volume(type);
      const auto path = dir / "ours.nrrd";
      write_nrrd(v, path, enc);
      const std::string minmax = run("teem-unu minmax " + path.string());
      std::istringstream mm(minmax);
      std::string label;
      double lo = 0, hi = 0;
      mm >> label >> lo >> label >> hi;
      EXPECT_EQ(float(lo), v.range().min) << minmax;
      EXPECT_EQ(float(hi), v.range().max) << minmax;
      // Every value, as unu prints it in ascii encoding (after the blank line).
      const std::string text = run("teem-unu save -f nrrd -e ascii -i " + path.string() + " -o -");
      const auto body = text.find("\n\n");
      ASSERT_NE(body, std::string::npos) << text;
      std::istringstream values(text.substr(body + 2));
      for (std::size_t n = 0; n < std::size_t(v.sample_count()); ++n) {
        double x = 0;
        ASSERT_TRUE(values >> x) << "sample " << n;
        EXPECT_EQ(float(x), v.value(n)) << "sample " << n;
      }
      const std::string head = run("teem-unu head " + path.string());
      EXPECT_NE(head.find("sizes: 5 4 3"), std::string::npos) << head;
    }
}

TEST(NrrdTeem, WeReadWhatUnuWrites) {
  if (!have_unu()) GTEST_SKIP() << "teem-unu is not installed";
  TempDir dir;
  for (ScalarType type : {ScalarType::U8, ScalarType::U16, ScalarType::I16, ScalarType::F32}) {
    const Volume v = sample_volume(type);
    write_nrrd(v, dir / "ours.nrrd");
    const std::string in = (dir / "ours.nrrd").string();
    run("teem-unu save -f nrrd -e gzip -en big -i " + in + " -o " + (dir / "gz.nrrd").string());
    run("teem-unu save -f nrrd -e raw -en big -i " + in + " -o " + (dir / "det.nhdr").string());
    for (const char* name : {"gz.nrrd", "det.nhdr"}) {
      SCOPED_TRACE(name);
      const Volume r = read(dir / name);
      ASSERT_EQ(r.dims(), v.dims());
      EXPECT_EQ(r.source_type(), type);
      for (std::size_t n = 0; n < std::size_t(v.sample_count()); ++n)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(r.value(n)), std::bit_cast<std::uint32_t>(v.value(n)));
      for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(r.spacing()[a], v.spacing()[a]);
    }
  }
}

}  // namespace
}  // namespace dvrdiff::data
