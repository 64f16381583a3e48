// dvrdiff presets (the taxonomy of the paper's Tables 3 and 4, read from the preset specs
// themselves) and dvrdiff spec show|check|reference.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "base/json_reader.hpp"
#include "specs/preset_tables.hpp"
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
    chosen.run = [format] {
      if (*format == "json")
        std::cout << json_dump(presets_json(), 2, true) << "\n";
      else
        std::cout << presets_text();
      return 0;
    };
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
