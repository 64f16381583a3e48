// The presets as the paper's Tables 3 and 4, read from the preset specs themselves: what
// `dvrdiff presets` prints, for any program (the Python module, a study's notes).
#pragma once

#include <string>

#include "base/json_reader.hpp"

namespace dvrdiff {

// Table 3 (data location, pipeline order, sampling, transfer function, footprint, engine)
// and Table 4 (surface classification, colour integration, direction, composite colour,
// equation), one row per preset, then each preset's citation, description and notes.
std::string presets_text();
// Every preset: name, citation, description, notes and its complete spec (to_json).
Json presets_json();

}  // namespace dvrdiff
