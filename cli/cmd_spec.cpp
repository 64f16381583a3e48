// dvrdiff presets (the taxonomy of the paper's Tables 3 and 4, read from the preset specs
// themselves) and dvrdiff spec show|check|reference.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "base/json_reader.hpp"
#include "specs/presets.hpp"
#include "specs/spec_reference.hpp"
#include "io/inspect.hpp"

namespace dvrdiff::cli {
namespace {

// A preset, a spec file, or an image dvrdiff rendered (its embedded spec, as `info` shows).
Spec load_spec_or_embedded(const std::string& source, const std::vector<std::string>& sets) {
  if (!std::filesystem::is_regular_file(source) || io::image_magic(source) == io::Magic::Unknown)
    return load_spec(source, sets);
  const io::FileInfo info = io::inspect_image_file(source);
  if (info.spec_json.empty())
    throw Error(ErrorKind::Input, source + ": a " + io::file_kind_name(info.kind) +
                                      " without an embedded spec (expected a preset, a spec file, or an image "
                                      "dvrdiff rendered)");
  const std::string origin = source + " (its embedded spec)";
  return spec_from_layers(parse_json_text(info.spec_json, origin), origin, sets);
}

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

void print_table(const char* title, std::span<const Column> columns) {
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
  std::cout << title << "\n";
  for (const auto& row : rows) {
    std::cout << " ";
    for (std::size_t i = 0; i < row.size(); ++i)
      std::cout << " " << std::left << std::setw(static_cast<int>(width[i])) << row[i];
    std::cout << "\n";
  }
}

int run_presets(const std::string& format) {
  if (format == "json") {
    Json out = Json::array();
    for (const auto& info : preset_infos())
      out.push_back({{"name", info.name},
                     {"citation", info.citation},
                     {"description", info.description},
                     {"notes", info.notes},
                     {"spec", to_json(preset_spec(info.name))}});
    std::cout << json_dump(out, 2, true) << "\n";
    return 0;
  }
  print_table("Table 3 (data location, pipeline order, sampling, transfer function, footprint):",
              kTable3);
  std::cout << "\n";
  print_table("Table 4 (classification, colour and lighting):", kTable4);
  std::cout << "\n";
  for (const auto& info : preset_infos()) {
    std::cout << info.name << ": " << info.citation << "\n  " << info.description << "\n";
    if (!info.notes.empty()) std::cout << "  note: " << info.notes << "\n";
  }
  std::cout << "\n`dvrdiff spec show PRESET` prints a preset's complete spec.\n";
  return 0;
}

struct SpecOptions {
  std::string source;
  std::vector<std::string> sets;
};

}  // namespace

void add_presets_command(CLI::App& app, Command& chosen) {
  auto format = std::make_shared<std::string>("text");
  CLI::App* presets = app.add_subcommand(
      "presets", "the published algorithms as presets (the paper's Tables 3 and 4)");
  set_examples(presets, {
               "dvrdiff presets",
               "dvrdiff presets --format json"});
  presets->add_option("--format", *format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->default_str("text");
  presets->callback([format, &chosen] {
    chosen.name = "presets";
    chosen.run = [format] { return run_presets(*format); };
  });
}

void add_spec_command(CLI::App& app, Command& chosen) {
  CLI::App* spec = app.add_subcommand("spec", "show or check specs; list every spec key");
  set_examples(spec, {"dvrdiff spec show levoy > my-spec.json", "dvrdiff spec check my-spec.json"});
  spec->require_subcommand(1);

  auto show = std::make_shared<SpecOptions>();
  CLI::App* s = spec->add_subcommand("show", "print the complete resolved spec as JSON");
  set_examples(s, {
               "dvrdiff spec show levoy",
               "dvrdiff spec show my-spec.json --set image.width=512",
               "dvrdiff spec show head.exr > head-spec.json"});
  s->add_option("spec", show->source, "a preset name, a spec file, or an EXR or PNG file dvrdiff rendered")
      ->required();
  s->add_option("--set", show->sets, "override an item: path.to.key=value (repeatable)");
  s->callback([show, &chosen] {
    chosen.name = "spec show";
    chosen.run = [show] {
      std::cout << dump_spec(load_spec_or_embedded(show->source, show->sets));
      return 0;
    };
  });

  auto check = std::make_shared<SpecOptions>();
  CLI::App* c = spec->add_subcommand("check", "validate a spec; exit 0 when it is valid");
  set_examples(c, {
               "dvrdiff spec check my-spec.json",
               "dvrdiff spec check levoy --set reconstruction.sampling.step=0.5"});
  c->add_option("spec", check->source, "a preset name or a spec file")->required();
  c->add_option("--set", check->sets, "override an item: path.to.key=value (repeatable)");
  c->callback([check, &chosen] {
    chosen.name = "spec check";
    chosen.run = [check] {
      const Spec s = load_spec_or_embedded(check->source, check->sets);
      std::cout << check->source << ": valid ("
                << (s.algorithm.preset.empty() ? std::string("no preset")
                                               : "preset " + s.algorithm.preset)
                << ", engine " << enum_name<Engine>(kEngines, s.algorithm.engine) << ")\n";
      return 0;
    };
  });

  auto format = std::make_shared<std::string>("markdown");
  CLI::App* r = spec->add_subcommand(
      "reference", "every spec key with its values, default and meaning (docs/spec-reference.md)");
  set_examples(r, {
               "dvrdiff spec reference > spec-reference.md",
               "dvrdiff spec reference --format json"});
  r->add_option("--format", *format, "markdown or json")
      ->check(CLI::IsMember({"markdown", "json"}))
      ->default_str("markdown");
  r->callback([format, &chosen] {
    chosen.name = "spec reference";
    chosen.run = [format] {
      if (*format == "json")
        std::cout << spec_reference_json().dump(2, ' ', true) << "\n";
      else
        std::cout << spec_reference_markdown();
      return 0;
    };
  });
}

}  // namespace dvrdiff::cli
