// dvrdiff data: generate the paper's test volumes as NRRD files.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/volume_spec.hpp"
#include "data/generators.hpp"
#include "data/nrrd.hpp"

namespace dvrdiff::cli {
namespace {

template <class E>
std::map<std::string, E> choices(std::span<const EnumEntry<E>> table) {
  std::map<std::string, E> out;
  for (const auto& e : table) out.emplace(std::string(e.name), e.value);
  return out;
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
  sub->add_option("-o,--output", o->output, "output NRRD file")->required();
  sub->add_option("--type", o->type, "sample type of the file")
      ->transform(CLI::CheckedTransformer(choices<ScalarType>(kScalarTypes)))
      ->default_str("float32");
  sub->add_option("--encoding", o->encoding, "NRRD encoding")
      ->transform(CLI::CheckedTransformer(choices<data::NrrdEncoding>(data::kNrrdEncodings)))
      ->default_str("raw");
  sub->callback([o, &chosen, name] {
    chosen.name = "data " + name;
    chosen.run = [o] {
      VolumeSpec spec;
      spec.generator = o->params;
      const Volume v = data::make_volume(spec);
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
      ->transform(CLI::CheckedTransformer(choices<CheckerRule>(kCheckerRules)))
      ->default_str("block_parity");

  o = std::make_shared<DataOptions>();
  p = &o->params;
  CLI::App* ramp = add_generator(*data, "ramp", "Ramp(n, axis, L, H), the paper's Eq. 6-7", o,
                                 chosen, Generator::Ramp);
  ramp->add_option("--n", p->n, "samples per axis")->default_val(4);
  ramp->add_option("--axis", p->axis, "axis along which the value rises")
      ->transform(CLI::CheckedTransformer(choices<RampAxis>(kRampAxes)))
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
      ->transform(CLI::CheckedTransformer(choices<Lattice>(kLattices)))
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
