// Presets: the published algorithms of the paper's Tables 3 and 4, each a complete Spec
// (the default scene with the algorithm's specification items). A preset is only a spec.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "core/spec_json.hpp"

namespace dvrdiff {

struct PresetInfo {
  std::string_view name;
  std::string_view citation;     // the paper the algorithm comes from
  std::string_view description;  // one line
  std::string_view notes;        // choices the paper's tables leave open, as made here
};

std::span<const PresetInfo> preset_infos();
// Throws a Spec error (with a suggestion) for an unknown name.
const PresetInfo& find_preset(std::string_view name);
// The preset's items as a JSON patch over the default spec.
Json preset_patch(std::string_view name);
// The complete spec of a preset.
Spec preset_spec(std::string_view name);

// Builds a spec in layers: `source` is a preset name or a spec file (JSON; it may name a
// preset in algorithm.preset, whose items it then overrides); then each "--set" assignment.
// Errors carry the file name (or "preset NAME", "--set ...") as context.
Spec load_spec(const std::string& source, const std::vector<std::string>& assignments = {});
// The same from already parsed JSON (`origin` names it in messages).
Spec spec_from_layers(const Json& file_json, const std::string& origin,
                      const std::vector<std::string>& assignments = {});

}  // namespace dvrdiff
