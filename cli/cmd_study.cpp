// dvrdiff study list | show | run: the command line of the comparison studies
// (workflow/study.hpp); `study accuracy` is in cli/cmd_accuracy.cpp.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "base/error.hpp"
#include "workflow/embedded_studies.hpp"
#include "workflow/study.hpp"

namespace dvrdiff::cli {

using workflow::embedded_studies;
using workflow::names_of_studies;
using workflow::parse_study;
using workflow::Study;

void add_study_command(CLI::App& app, Command& chosen) {
  CLI::App* study = app.add_subcommand("study", "the paper's experiments as studies: list, show, run, accuracy");
  set_examples(study, {"dvrdiff study list", "dvrdiff study run fig6 -o out/fig6"});
  study->require_subcommand(1);
  add_study_accuracy_command(*study, chosen);  // cli/cmd_accuracy.cpp

  auto format = std::make_shared<std::string>("text");
  CLI::App* list = study->add_subcommand("list", "name every built-in study");
  set_examples(list, {
               "dvrdiff study list",
               "dvrdiff study list --format json"});
  list->add_option("--format", *format, "text or json")->check(CLI::IsMember({"text", "json"}));
  list->callback([format, &chosen] {
    chosen.name = "study list";
    chosen.run = [format] {
      Json all = Json::array();
      for (const auto& e : embedded_studies()) {
        const Study s = parse_study(std::string(e.text), "study " + std::string(e.name));
        if (*format == "json")
          all.push_back({{"name", s.name}, {"title", s.title}, {"paper", s.paper},
                         {"images", s.images.size()}, {"comparisons", s.comparisons.size()},
                         {"maps", s.maps.size()}});
        else
          std::cout << s.name << "  " << s.title << (s.paper.empty() ? "" : " (" + s.paper + ")") << "\n";
      }
      if (*format == "json") std::cout << all.dump(2) << "\n";
      return 0;
    };
  });

  auto shown = std::make_shared<std::string>();
  CLI::App* show = study->add_subcommand("show", "print a built-in study file");
  set_examples(show, {
               "dvrdiff study show fig6",
               "dvrdiff study show fig11 > my-study.json"});
  show->add_option("study", *shown, "a study name")->required();
  show->callback([shown, &chosen] {
    chosen.name = "study show";
    chosen.run = [shown] {
      for (const auto& e : embedded_studies())
        if (e.name == *shown) {
          std::cout << e.text;
          return 0;
        }
      throw Error(ErrorKind::Usage, "study \"" + *shown + "\": no such built-in study (" + names_of_studies() + ")");
    };
  });

  auto run = std::make_shared<workflow::StudyRunArgs>();
  CLI::App* r = study->add_subcommand("run", "render a study's specs, run its comparisons, write its report");
  set_examples(r, {
               "dvrdiff study run fig6 -o out/fig6",
               "dvrdiff study run fig11 -o out/fig11 --scale 0.25 --only A-B"});
  r->add_option("study", run->study, "a built-in study name or a study file")->required();
  r->add_option("-o,--output", run->output, "output folder (new, empty, or written by dvrdiff before: replaced whole)")
      ->required();
  r->add_option("--scale", run->scale, "scale every image size by this factor (quick runs: 0.25)")->default_val(1.0);
  r->add_option("--threads", run->threads, "worker threads (0: all)")->default_val(0)->check(CLI::Range(0, 1024));
  add_max_memory_option(r, run->max_memory);
  add_fit_option(r, run->fit);
  r->add_option("--report", run->report,
                "each comparison's report: single (one file, the ray viewer at cell centres) or folder (every "
                "pixel's rays in side files, tens of MB per comparison)")
      ->check(CLI::IsMember({"single", "folder"}))
      ->default_val("single");
  r->add_option("--only", run->only, "run only these comparisons (repeatable)");
  r->callback([run, &chosen] {
    chosen.name = "study run";
    chosen.distributable = true;
    chosen.run = [run] {
      run->transport = distributed_transport();  // set by main() under mpirun
      return run_study(*run);
    };
  });
}

}  // namespace dvrdiff::cli
