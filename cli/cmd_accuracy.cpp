// dvrdiff study accuracy: the command line of the accuracy sweeps (workflow/accuracy.hpp).
#include <cstdlib>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "base/error.hpp"
#include "workflow/accuracy.hpp"

namespace dvrdiff::cli {

using workflow::accuracy_study_names;
using workflow::AccuracyArgs;
using workflow::parse_variation;
using workflow::run_accuracy;


void add_study_accuracy_command(CLI::App& study, Command& chosen) {
  auto a = std::make_shared<AccuracyArgs>();
  auto vary = std::make_shared<std::vector<std::string>>();
  auto alphas = std::make_shared<std::string>("0.75,0.95");
  std::string names;
  for (const auto& n : accuracy_study_names()) names += (names.empty() ? "" : ", ") + n;
  CLI::App* c = study.add_subcommand(
      "accuracy", "time and error of every combination of varied spec items against a reference");
  c->footer("Built-in accuracy studies (studies/accuracy/): " + names +
            ".\nError is against the reference, 0-1 scale; the Pareto front is in (render time, RMSE grey).\n\n"
            "Examples:\n"
            "  dvrdiff study accuracy raycast-step -o out/raycast-step\n"
            "  dvrdiff study accuracy levoy --vary reconstruction.sampling.step=2,1,0.5 "
            "--reference levoy --set reconstruction.sampling.step=0.125 --repeats 1\n\n" +
            exit_code_help());
  c->add_option("spec", a->spec, "a preset, a spec file, or an accuracy study name or file")->required();
  c->add_option("--vary", *vary, "KEY=V1,V2,...: a spec item and its values (repeatable; values read as --set reads them)");
  c->add_option("--reference", a->reference, "a preset, spec file or flat EXR (a study names its own)");
  c->add_option("-o,--output", a->output,
                "folder for accuracy.csv and accuracy.svg (new, empty, or written by dvrdiff before: replaced whole)");
  c->add_option("--repeats", a->repeats, "renders per combination; times are their median")->default_val(3);
  c->add_option("--set", a->sets, "override an item of the spec and of a spec reference (repeatable)");
  c->add_option("--threads", a->threads, "worker threads (0: all)")->default_val(0)->check(CLI::Range(0, 1024));
  add_max_memory_option(c, a->max_memory);
  c->add_option("--alphas", *alphas, "thresholds for the NS-based difference")->default_val("0.75,0.95");
  c->add_option("--format", a->format, "text or json")->check(CLI::IsMember({"text", "json"}));
  c->callback([a, vary, alphas, &chosen] {
    chosen.name = "study accuracy";
    chosen.distributable = true;
    chosen.run = [a, vary, alphas] {
      for (const auto& v : *vary) a->vary.push_back(parse_variation(v));
      a->alphas.clear();
      std::stringstream s(*alphas);
      std::string item;
      while (std::getline(s, item, ',')) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(v > 0 && v <= 1))
          throw Error(ErrorKind::Usage, "--alphas " + *alphas + ": \"" + item + "\" (expected opacities in (0, 1])");
        a->alphas.push_back(v);
      }
      a->transport = distributed_transport();  // set by main() under mpirun
      return run_accuracy(*a);
    };
  });
}

}  // namespace dvrdiff::cli
