// libFuzzer target: specs as JSON text (specs/spec_json.hpp, specs/presets.hpp). Every input is
// loaded as a spec file (load_spec: parse, preset layer, merge_spec_patch, spec_from_json),
// read directly with spec_from_json, and merged over the default spec; input that is not
// JSON is read as --set assignments, one a line. A spec that is accepted must round-trip
// through to_json() and through the text dump_spec() writes. dvrdiff::Error is an accepted
// answer; any other exception, a crash or a sanitizer report is a finding.
#include <string>
#include <vector>

#include "base/error.hpp"
#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "fuzz/fuzz_util.hpp"

using namespace dvrdiff;

namespace {

void check_round_trip(const Spec& s) {
  const Spec again = spec_from_json(to_json(s));
  DVRDIFF_FUZZ_CHECK(again == s);
  const Spec from_text = spec_from_json(Json::parse(dump_spec(s)));
  DVRDIFF_FUZZ_CHECK(from_text == s);
}

template <class F>
void accepting_errors(F&& f) {
  try {
    f();
  } catch (const Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path path = fuzz::ScratchDir::path() / "spec.json";
  fuzz::write_file(path, text);
  accepting_errors([&] { check_round_trip(load_spec(path.string())); });

  const Json json = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!json.is_discarded()) {
    accepting_errors([&] { check_round_trip(spec_from_json(json)); });
    accepting_errors([&] {
      check_round_trip(spec_from_json(merge_spec_patch(to_json(default_spec()), json)));
    });
    return 0;
  }
  // Not JSON: --set assignments over a preset named on the first line (or the default).
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size() && lines.size() < 64) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    if (end > start) lines.push_back(text.substr(start, end - start));  // blank lines: none
    start = end + 1;
  }
  Json file = Json::object();
  if (!lines.empty() && lines.front().find('=') == std::string::npos) {
    file["algorithm"]["preset"] = lines.front();
    lines.erase(lines.begin());
  }
  accepting_errors([&] {
    for (const auto& line : lines) parse_set_override(line);
  });
  accepting_errors([&] { check_round_trip(spec_from_layers(file, "fuzz", lines)); });
  return 0;
}
