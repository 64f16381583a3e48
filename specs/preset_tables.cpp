// The presets as the paper's Tables 3 and 4, read from the preset specs themselves.
#include "specs/preset_tables.hpp"

#include <iomanip>
#include <sstream>

#include "specs/presets.hpp"
#include "specs/spec_json.hpp"

namespace dvrdiff {
namespace {

struct Column {
  const char* title;
  std::string (*cell)(const Spec&);
};

template <class E>
std::string name(std::span<const EnumEntry<E>> table, E value) {
  return std::string(enum_name(table, value));
}

std::string sampling_cell(const Spec& s) {
  const auto& sp = s.reconstruction.sampling;
  if (sp.pattern == SamplingPattern::None) return "";
  std::string cell = name<SamplingPattern>(kSamplingPatterns, sp.pattern);
  if (sp.pattern == SamplingPattern::CellFace && sp.faces == CellFaces::Principal) cell += " (principal)";
  if (sp.pattern == SamplingPattern::VolumeSlicing)
    cell += " (" + name<SliceOrientation>(kSliceOrientations, sp.orientation) + ")";
  return cell;
}

const Column kTable3[] = {
    {"data location",
     [](const Spec& s) { return name<DataLocation>(kDataLocations, s.reconstruction.data_location); }},
    {"pipeline order", [](const Spec& s) { return name<PipelineOrder>(kPipelineOrders, s.pipeline_order); }},
    {"sampling", sampling_cell},
    {"tr fn", [](const Spec& s) { return name<ColorDomain>(kColorDomains, s.classification.color_domain); }},
    {"footprint",
     [](const Spec& s) {
       const auto p = s.reconstruction.footprint.profile;
       return p == FootprintProfile::None ? std::string() : name<FootprintProfile>(kFootprintProfiles, p);
     }},
    {"engine", [](const Spec& s) { return name<Engine>(kEngines, s.algorithm.engine); }},
};

const Column kTable4[] = {
    {"surf. class.",
     [](const Spec& s) {
       const auto t = s.classification.surface.type;
       return t == SurfaceType::None ? std::string() : name<SurfaceType>(kSurfaceTypes, t);
     }},
    {"color integ.",
     [](const Spec& s) { return name<ColorIntegration>(kColorIntegrations, s.color_lighting.integration); }},
    {"direction",
     [](const Spec& s) { return name<CompositingDirection>(kCompositingDirections, s.color_lighting.direction); }},
    {"comp. color",
     [](const Spec& s) { return name<CompositeColor>(kCompositeColors, s.color_lighting.composite_color); }},
    {"comp eq",
     [](const Spec& s) { return name<CompositingEquation>(kCompositingEquations, s.color_lighting.equation); }},
};

void print_table(std::ostream& out, const char* title, std::span<const Column> columns) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header = {"preset"};
  for (const auto& c : columns) header.push_back(c.title);
  rows.push_back(header);
  for (const auto& info : preset_infos()) {
    const Spec s = preset_spec(info.name);
    std::vector<std::string> row = {std::string(info.name)};
    for (const auto& c : columns) row.push_back(c.cell(s));
    rows.push_back(row);
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : rows)
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  out << title << "\n";
  for (const auto& row : rows) {
    out << " ";
    for (std::size_t i = 0; i < row.size(); ++i) out << " " << std::left << std::setw(static_cast<int>(width[i])) << row[i];
    out << "\n";
  }
}

}  // namespace

Json presets_json() {
  Json out = Json::array();
  for (const auto& info : preset_infos())
    out.push_back({{"name", info.name},
                   {"citation", info.citation},
                   {"description", info.description},
                   {"notes", info.notes},
                   {"spec", to_json(preset_spec(info.name))}});
  return out;
}

std::string presets_text() {
  std::ostringstream out;
  print_table(out, "Table 3 (data location, pipeline order, sampling, transfer function, footprint):", kTable3);
  out << "\n";
  print_table(out, "Table 4 (classification, colour and lighting):", kTable4);
  out << "\n";
  for (const auto& info : preset_infos()) {
    out << info.name << ": " << info.citation << "\n  " << info.description << "\n";
    if (!info.notes.empty()) out << "  note: " << info.notes << "\n";
  }
  out << "\n`dvrdiff spec show PRESET` prints a preset's complete spec.\n";
  return out.str();
}

}  // namespace dvrdiff
