// libFuzzer target: the study files of `dvrdiff study` (workflow/study_file.hpp). Every input is
// parsed as a comparison study (parse_study) and as an accuracy study
// (parse_accuracy_study), and each of its first lines as a --vary argument
// (parse_variation). Any dvrdiff::Error is an accepted answer; a crash, a sanitizer report,
// another exception, or an accepted study that breaks its own rules is a finding: image ids
// unique and usable as file names, comparisons and maps naming known images and distinct
// folders, opacities in (0, 1], and every spec a study carries usable as `study run` uses it
// (merged over the base and resolved; varied values written as --set assignments).
#include <set>
#include <string>
#include <vector>

#include "workflow/study_file.hpp"
#include "base/error.hpp"
#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "fuzz/fuzz_util.hpp"

using namespace dvrdiff;

namespace {

template <class F>
void accepting_errors(F&& f) {
  try {
    f();
  } catch (const Error&) {
  }
}

bool usable_name(const std::string& s) {
  return !s.empty() && s.find_first_of("/\\. ") == std::string::npos;
}

void check_study(const workflow::Study& s) {
  DVRDIFF_FUZZ_CHECK(!s.images.empty());
  DVRDIFF_FUZZ_CHECK(!s.comparisons.empty() || !s.maps.empty());
  std::set<std::string> ids, folders;
  for (const auto& im : s.images) {
    DVRDIFF_FUZZ_CHECK(usable_name(im.id));
    DVRDIFF_FUZZ_CHECK(ids.insert(im.id).second);
    DVRDIFF_FUZZ_CHECK(im.spec.is_object());
  }
  for (const auto& c : s.comparisons) {
    DVRDIFF_FUZZ_CHECK(folders.insert(c.name).second);
    for (const auto& id : c.inputs) DVRDIFF_FUZZ_CHECK(ids.count(id));
    DVRDIFF_FUZZ_CHECK(c.reference.empty() ? c.inputs.size() == 2 : ids.count(c.reference) == 1);
    DVRDIFF_FUZZ_CHECK(!c.alphas.empty());
  }
  for (const auto& m : s.maps) {
    DVRDIFF_FUZZ_CHECK(usable_name(m.name));
    DVRDIFF_FUZZ_CHECK(folders.insert(m.name).second);
    DVRDIFF_FUZZ_CHECK(!m.images.empty() && !m.alphas.empty());
    for (const auto& id : m.images) DVRDIFF_FUZZ_CHECK(ids.count(id));
    for (double a : m.alphas) DVRDIFF_FUZZ_CHECK(a > 0 && a <= 1);
  }
  // As `study run` resolves them: the image's patch over the base, written and read back.
  DVRDIFF_FUZZ_CHECK(s.base.is_object());
  int resolved = 0;
  for (const auto& im : s.images) {
    if (++resolved > 4) break;
    const Json merged = merge_spec_patch(s.base, im.spec);
    const std::string text = json_dump(merged, 2);
    accepting_errors([&] { (void)spec_from_layers(parse_json_text(text, im.id), im.id, {}); });
  }
}

void check_variation(const workflow::Variation& v) {
  DVRDIFF_FUZZ_CHECK(!v.key.empty() && !v.values.empty());
  // run_accuracy tries each value alone as a --set assignment.
  for (const Json& value : v.values)
    accepting_errors([&] { (void)parse_set_override(v.key + "=" + json_dump(value)); });
}

void check_plan(const workflow::AccuracyPlan& p) {
  for (const auto& v : p.vary) check_variation(v);
  // Only specs given inline: a preset or file name would make the target read other files.
  if (p.base.json) accepting_errors([&] { (void)p.base.resolve({}); });
  if (p.reference.spec && p.reference.spec->json)
    accepting_errors([&] { (void)p.reference.spec->resolve({}); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  accepting_errors([&] { check_study(workflow::parse_study(text, "fuzz")); });
  accepting_errors([&] { check_plan(workflow::parse_accuracy_study(text, "fuzz", "fuzz")); });
  std::size_t start = 0;
  for (int lines = 0; lines < 8 && start < text.size(); ++lines) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = text.substr(start, end - start);
    accepting_errors([&] { check_variation(workflow::parse_variation(line)); });
    start = end + 1;
  }
  return 0;
}
