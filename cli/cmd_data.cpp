// dvrdiff data: generate the paper's test volumes as NRRD files.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "workflow/output_names.hpp"
#include "specs/volume_spec.hpp"
#include "data/generators.hpp"
#include "data/nrrd.hpp"

namespace dvrdiff::cli {

using workflow::check_output_extension;
using workflow::make_parent_folders;
namespace {

// One of a table's names, given by name only: "--type {float32,int16,uint16,uint8}" in the
// help, and a message naming the value and the names for anything else. The name is turned
// into the enum's number, which CLI11 reads into the option's enum.
template <class E>
CLI::Validator one_of(std::span<const EnumEntry<E>> table) {
  std::string names;
  for (const auto& e : table) names += (names.empty() ? "" : ", ") + std::string(e.name);
  CLI::Validator v(
      [table, names](std::string& value) -> std::string {
        for (const auto& e : table)
          if (e.name == value) {
            value = std::to_string(static_cast<long long>(e.value));
            return "";
          }
        return "'" + value + "' (expected one of " + names + ")";
      },
      "");
  return v;
}

template <class E>
std::string names_in_braces(std::span<const EnumEntry<E>> table) {
  std::string out;
  for (const auto& e : table) out += (out.empty() ? "{" : ",") + std::string(e.name);
  return out + "}";
}

struct DataOptions {
  GeneratorParams params;
  std::string output;
  ScalarType type = ScalarType::F32;
  data::NrrdEncoding encoding = data::NrrdEncoding::Raw;
};

// One subcommand with its own options (each generator keeps its own defaults).
CLI::App* add_generator(CLI::App& data, const std::string& name, const std::string& help,
                        std::shared_ptr<DataOptions> o, Command& chosen, Generator generator) {
  o->params.generator = generator;
  CLI::App* sub = data.add_subcommand(name, help);
  set_examples(sub, {"dvrdiff data " + name + " -o " + name + ".nrrd",
                     "dvrdiff data " + name + " --encoding gzip -o " + name + ".nrrd"});
  sub->add_option("-o,--output", o->output, "output NRRD file")->required();
  sub->add_option("--type", o->type, "sample type of the file")
      ->transform(one_of<ScalarType>(kScalarTypes))->type_name(names_in_braces<ScalarType>(kScalarTypes))
      ->default_str("float32");
  sub->add_option("--encoding", o->encoding, "NRRD encoding")
      ->transform(one_of<data::NrrdEncoding>(data::kNrrdEncodings))->type_name(names_in_braces<data::NrrdEncoding>(data::kNrrdEncodings))
      ->default_str("raw");
  sub->callback([o, &chosen, name] {
    chosen.name = "data " + name;
    chosen.run = [o] {
      check_output_extension("-o", o->output, ".nrrd", "the volume is written as a NRRD file");
      VolumeSpec spec;
      spec.generator = o->params;
      const Volume v = data::make_volume(spec);
      make_parent_folders(o->output);
      data::write_nrrd(v, o->output, o->encoding, o->type);
      std::cout << o->output << ": " << v.dims()[0] << "x" << v.dims()[1] << "x" << v.dims()[2]
                << " " << enum_name<ScalarType>(kScalarTypes, o->type) << ", range "
                << v.range().min << " .. " << v.range().max << "\n";
      return 0;
    };
  });
  return sub;
}

}  // namespace

void add_data_command(CLI::App& app, Command& chosen) {
  CLI::App* data = app.add_subcommand("data", "generate the paper's test volumes as NRRD files");
  set_examples(data, {"dvrdiff data checkerboard --n 9 --d 3 -o cb.nrrd",
                      "dvrdiff data marschner-lobb --n 64 -o ml.nrrd"});
  data->require_subcommand(1);
  auto o = std::make_shared<DataOptions>();
  GeneratorParams* p = &o->params;
  CLI::App* cb = add_generator(*data, "checkerboard",
                               "3DCheckerBoard(n, d, L, H), the paper's Eq. 5", o, chosen,
                               Generator::Checkerboard);
  cb->add_option("--n", p->n, "samples per axis")->default_val(3);
  cb->add_option("--d", p->d, "check width")->default_val(1);
  cb->add_option("--low", p->low, "L, the value of odd checks")->default_val(0);
  cb->add_option("--high", p->high, "H, the value of even checks")->default_val(255);
  cb->add_option("--rule", p->rule, "reading of Eq. 5 for d > 1")
      ->transform(one_of<CheckerRule>(kCheckerRules))->type_name(names_in_braces<CheckerRule>(kCheckerRules))
      ->default_str("block_parity");

  o = std::make_shared<DataOptions>();
  p = &o->params;
  CLI::App* ramp = add_generator(*data, "ramp", "Ramp(n, axis, L, H), the paper's Eq. 6-7", o,
                                 chosen, Generator::Ramp);
  ramp->add_option("--n", p->n, "samples per axis")->default_val(4);
  ramp->add_option("--axis", p->axis, "axis along which the value rises")
      ->transform(one_of<RampAxis>(kRampAxes))->type_name(names_in_braces<RampAxis>(kRampAxes))
      ->default_str("x");
  ramp->add_option("--low", p->low, "L, the value at index 0")->default_val(0);
  ramp->add_option("--high", p->high, "H, the value at index n-1")->default_val(255);

  o = std::make_shared<DataOptions>();
  p = &o->params;
  CLI::App* ml = add_generator(*data, "marschner-lobb",
                               "Marschner-Lobb test function on n^3 over [-1,1]^3", o, chosen,
                               Generator::MarschnerLobb);
  ml->add_option("--n", p->n, "samples per axis")->default_val(41);
  ml->add_option("--fm", p->fm, "f_M")->default_val(6.0);
  ml->add_option("--alpha", p->alpha, "alpha")->default_val(0.25);
  ml->add_option("--lattice", p->lattice, "sample lattice")
      ->transform(one_of<Lattice>(kLattices))->type_name(names_in_braces<Lattice>(kLattices))
      ->default_str("node");

  o = std::make_shared<DataOptions>();
  p = &o->params;
  CLI::App* vf = add_generator(*data, "vfcheckerboard",
                               "varying-frequency checkerboard of the paper's Fig. 19 (27x27x9)",
                               o, chosen, Generator::VfCheckerboard);
  vf->add_option("--low", p->low, "L")->default_val(0);
  vf->add_option("--high", p->high, "H")->default_val(255);
}

}  // namespace dvrdiff::cli
