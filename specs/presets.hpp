// Presets: the published algorithms of the paper's Tables 3 and 4, each a complete Spec
// (the default scene with the algorithm's specification items). A preset is only a spec.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "specs/spec_json.hpp"

namespace dvrdiff {

// What `dvrdiff presets` says about a preset. The strings live as long as the program.
struct PresetInfo {
  std::string_view name;         // e.g. "levoy", "splatting": what algorithm.preset names
  std::string_view citation;     // the paper the algorithm comes from
  std::string_view description;  // one line
  std::string_view notes;        // choices the paper's tables leave open, as made here
};

// Every preset, in the order of the paper's Tables 3 and 4.
std::span<const PresetInfo> preset_infos();
// The preset called `name` (exact spelling). Throws a Spec error naming algorithm.preset,
// with a suggestion and the list of names, for an unknown name.
const PresetInfo& find_preset(std::string_view name);
// The preset's items as a JSON patch over the default spec (algorithm.preset set to
// `name`). Throws like find_preset().
Json preset_patch(std::string_view name);
// The complete, validated spec of a preset: the default spec with preset_patch() merged in.
// Throws like find_preset().
Spec preset_spec(std::string_view name);

// Builds a spec in layers: `source` is a preset name or a spec file (JSON; it may name a
// preset in algorithm.preset, whose items it then overrides); then each "--set" assignment
// ("path.to.key=value", see parse_set_override), in order. The result is validated.
// Errors carry the file name (or "preset NAME", "--set ...") as context: an Input error
// when `source` is neither a preset nor an existing file (suggesting a preset name) or
// cannot be read, a Spec error for invalid JSON (with line and column) or an invalid spec,
// a Usage error for a malformed assignment.
Spec load_spec(const std::string& source, const std::vector<std::string>& assignments = {});
// The same from already parsed JSON (`origin` names it in messages, e.g. a file name).
Spec spec_from_layers(const Json& file_json, const std::string& origin,
                      const std::vector<std::string>& assignments = {});

}  // namespace dvrdiff
