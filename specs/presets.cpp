#include "specs/presets.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dvrdiff {
namespace {

// Parameters fitted to the default data (0..255) where a table row names a surface
// classification; combine = multiply keeps the transfer function's colours.
const char* const kIso = R"({"type": "ISO", "color": [1, 1, 1],
    "contours": [{"value": 127.5, "thickness": 1.0, "opacity": 0.8}]})";
const char* const kBinary = R"({"type": "BIN", "range": [128, 255], "color": [1, 1, 1],
    "opacity": 0.45})";
const char* const kRegionBoundary = R"({"type": "RB", "boundaries": [
    {"value": 0, "opacity": 0, "color": [1, 1, 1]},
    {"value": 127, "opacity": 0, "color": [1, 1, 1]},
    {"value": 128, "opacity": 0.45, "color": [1, 1, 1]},
    {"value": 255, "opacity": 0.45, "color": [1, 1, 1]}]})";

struct PresetDef {
  PresetInfo info;
  const char* patch;  // JSON over the default spec
};

// Tables 3 and 4, row by row.
const PresetDef kPresets[] = {
    {{"levoy", "Levoy 1988, Display of surfaces from volume data",
      "ray casting: CELL, COLOR, REG, NAS, ISO, DISC, FB, SINGLE, NAS equation",
      "Table 4 lists ISO and RB; ISO is used (value 127.5, r = 1, opacity 0.8, times the "
      "transfer function)"},
     R"({"reconstruction": {"data_location": "CELL", "sampling": {"pattern": "REG", "step": 1.0}},
         "classification": {"color_domain": "NAS", "surface": ISO, "combine": "multiply"},
         "pipeline_order": "COLOR",
         "color_lighting": {"integration": "DISC", "direction": "FB", "composite_color": "SINGLE",
                            "equation": "NAS", "opacity_correction": {"convention": "none"}},
         "algorithm": {"engine": "raycast"}})"},
    {{"coherent-projection", "Wilhelms & Van Gelder 1991, A coherent projection approach",
      "cell projection: CELL, DATA, CF, NAS, CELL_PROJECTION, INTEG, BF, AVERAGING, AS equation",
      "Table 3 lists CELL and VOXEL data locations; CELL is used"},
     R"({"reconstruction": {"data_location": "CELL", "sampling": {"pattern": "NONE"},
                            "footprint": {"profile": "CELL_PROJECTION"}},
         "classification": {"color_domain": "NAS"},
         "pipeline_order": "DATA",
         "color_lighting": {"integration": "INTEG", "direction": "BF",
                            "composite_color": "AVERAGING", "equation": "AS"},
         "algorithm": {"engine": "splat"}})"},
    {{"splatting", "Westover 1990; Laur & Hanrahan 1991",
      "splatting: VOXEL, DATA, AS, GAUSSIAN, INTEG, FB, SINGLE, AS equation", ""},
     R"({"reconstruction": {"data_location": "VOXEL", "sampling": {"pattern": "NONE"},
                            "footprint": {"profile": "GAUSSIAN"}},
         "classification": {"color_domain": "AS"},
         "pipeline_order": "DATA",
         "color_lighting": {"integration": "INTEG", "direction": "FB", "composite_color": "SINGLE",
                            "equation": "AS"},
         "algorithm": {"engine": "splat"}})"},
    {{"shear-warp", "Lacroute & Levoy 1994, Fast volume rendering using a shear-warp factorization",
      "ray-cast emulation: CELL, COLOR, CF (principal-axis faces), NAS, RB, INTEG, FB, SINGLE, "
      "NAS equation",
      "CF keeps only the crossings of slices perpendicular to the principal axis, as shear-warp "
      "samples; RB boundaries at 127/128 with opacity 0.45, times the transfer function"},
     R"({"reconstruction": {"data_location": "CELL",
                            "sampling": {"pattern": "CF", "faces": "principal"}},
         "classification": {"color_domain": "NAS", "surface": RB, "combine": "multiply",
                            "gradient_scaling": [[0, 0], [127.5, 1]]},
         "pipeline_order": "COLOR",
         "color_lighting": {"integration": "INTEG", "direction": "FB", "composite_color": "SINGLE",
                            "equation": "NAS"},
         "algorithm": {"engine": "raycast"}})"},
    {{"voltx", "Van Gelder & Kim 1996, Direct volume rendering with shading via 3D textures",
      "ray-cast emulation: CELL, COLOR, VS (view-aligned), NAS, BIN, INTEG, FB, AVERAGING, "
      "AS equation",
      "Table 3 lists CELL and VOXEL; CELL is used. BIN range [128, 255], opacity 0.45, times "
      "the transfer function"},
     R"({"reconstruction": {"data_location": "CELL",
                            "sampling": {"pattern": "VS", "spacing": 1.0, "orientation": "view"}},
         "classification": {"color_domain": "NAS", "surface": BIN, "combine": "multiply"},
         "pipeline_order": "COLOR",
         "color_lighting": {"integration": "INTEG", "direction": "FB",
                            "composite_color": "AVERAGING", "equation": "AS"},
         "algorithm": {"engine": "raycast"}})"},
    {{"opacity-weighting", "Wittenbrink, Malzbender & Goss 1998, Opacity-weighted color interpolation",
      "ray casting: CELL, COLOR_OW, REG, AS, BIN, DISC, FB, SINGLE, AS equation",
      "Table 3 lists CELL and VOXEL; CELL is used. BIN range [128, 255], opacity 0.45, times "
      "the transfer function"},
     R"({"reconstruction": {"data_location": "CELL", "sampling": {"pattern": "REG", "step": 1.0}},
         "classification": {"color_domain": "AS", "surface": BIN, "combine": "multiply"},
         "pipeline_order": "COLOR_OW",
         "color_lighting": {"integration": "DISC", "direction": "FB", "composite_color": "SINGLE",
                            "equation": "AS", "opacity_correction": {"convention": "none"}},
         "algorithm": {"engine": "raycast"}})"},
};

std::string expand(std::string text) {
  const std::pair<const char*, const char*> subs[] = {
      {"ISO", kIso}, {"BIN", kBinary}, {"RB", kRegionBoundary}};
  for (const auto& [word, json] : subs) {
    const std::string key = std::string("\"surface\": ") + word;
    const auto at = text.find(key);
    if (at != std::string::npos)
      text.replace(at, key.size(), std::string("\"surface\": ") + json);
  }
  return text;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::Input, path + ": cannot open spec file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::span<const PresetInfo> preset_infos() {
  static const std::vector<PresetInfo> infos = [] {
    std::vector<PresetInfo> v;
    for (const auto& p : kPresets) v.push_back(p.info);
    return v;
  }();
  return infos;
}

const PresetInfo& find_preset(std::string_view name) {
  for (const auto& p : kPresets)
    if (p.info.name == name) return p.info;
  std::vector<std::string> names;
  std::string allowed;
  for (const auto& p : kPresets) {
    names.emplace_back(p.info.name);
    allowed += (allowed.empty() ? "" : ", ") + std::string(p.info.name);
  }
  std::string message = "algorithm.preset: unknown preset \"" + std::string(name) + "\"";
  const std::string suggestion = closest_match(name, names);
  if (!suggestion.empty()) message += "; did you mean \"" + suggestion + "\"?";
  throw Error(ErrorKind::Spec, message + " expected " + allowed);
}

Json preset_patch(std::string_view name) {
  find_preset(name);
  for (const auto& p : kPresets)
    if (p.info.name == name) {
      Json patch = Json::parse(expand(p.patch));
      patch["algorithm"]["preset"] = std::string(name);
      return patch;
    }
  return {};
}

Spec preset_spec(std::string_view name) {
  return spec_from_json(merge_spec_patch(to_json(default_spec()), preset_patch(name)));
}

Spec spec_from_layers(const Json& file_json, const std::string& origin,
                      const std::vector<std::string>& assignments) {
  Json merged = to_json(default_spec());
  try {
    if (!file_json.is_object()) fail_value("spec", file_json, "a JSON object");
    const auto a = file_json.find("algorithm");
    if (a != file_json.end() && a->is_object()) {
      const auto p = a->find("preset");
      // "" (or null) names no preset: the spec starts from the defaults alone.
      if (p != a->end() && p->is_string() && !p->get<std::string>().empty())
        merged = merge_spec_patch(merged, preset_patch(p->get<std::string>()));
    }
    merged = merge_spec_patch(merged, file_json);
  } catch (const Error& e) {
    throw e.with_context(origin);
  }
  for (const auto& assignment : assignments) {
    try {
      merged = merge_spec_patch(merged, parse_set_override(assignment));
    } catch (const Error& e) {
      throw e.with_context("--set " + assignment);
    }
  }
  try {
    return spec_from_json(merged);
  } catch (const Error& e) {
    throw e.with_context(assignments.empty() ? origin : origin + " with --set overrides");
  }
}

Spec load_spec(const std::string& source, const std::vector<std::string>& assignments) {
  for (const auto& p : kPresets)
    if (p.info.name == source) {
      Json file = Json::object();
      file["algorithm"]["preset"] = source;
      return spec_from_layers(file, "preset " + source, assignments);
    }
  if (!std::filesystem::exists(source)) {
    std::vector<std::string> names;
    for (const auto& p : kPresets) names.emplace_back(p.info.name);
    std::string message = source + ": no such spec file or preset";
    const std::string suggestion = closest_match(source, names);
    if (!suggestion.empty()) message += "; did you mean the preset \"" + suggestion + "\"?";
    throw Error(ErrorKind::Input, message);
  }
  const std::string text = read_text_file(source);
  const Json json = parse_json_text(text, source);
  return spec_from_layers(json, source, assignments);
}

}  // namespace dvrdiff
