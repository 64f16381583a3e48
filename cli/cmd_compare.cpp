// dvrdiff compare: the command line of workflow::run_compare (workflow/compare.hpp).
#include <tbb/task_arena.h>

#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "metrics/report.hpp"
#include "workflow/compare.hpp"

namespace dvrdiff::cli {

using workflow::CompareArgs;
using workflow::run_compare;
using metrics::kReportForms;

void add_compare_command(CLI::App& app, Command& chosen) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* c = app.add_subcommand(
      "compare", "compare renderings at the image and the data level (the paper's Tables 8-9, maps, report)");
  set_examples(c, {
               "dvrdiff compare levoy splatting -o levoy-vs-splatting",
               "dvrdiff compare a.exr b.exr c.exr --reference a.exr --fail-above rmse=2 --format json"});
  c->add_option("inputs", a->inputs,
                "A B: presets, spec files, or EXR files (flat, deep, or FLAT.exr+DEEP.exr); more with --reference")
      ->required();
  c->add_option("--reference", a->reference, "compare every input against this one (the paper's Fig. 8)");
  c->add_option("--alpha", a->alphas, "opacity thresholds for NS, NSD and Corr, comma-separated, each in (0, 1]")
      ->default_val("0.75,0.95");
  c->add_option("-o,--output", a->output,
                "folder for difference images, metric maps, metrics.exr/json, report.html (new, empty, or "
                "written by dvrdiff before: replaced whole)");
  c->add_option("--format", a->format, "what goes to stdout")->check(CLI::IsMember({"text", "json"}))->default_val("text");
  c->add_option("--fail-above", a->fail_above,
                "exit 1 when a metric exceeds its bound: metric=value,... (e.g. rmse=2,nsd_abs_0.95=3)")
      ->allow_extra_args(false);
  c->add_option("--set", a->sets, "override an item of every spec input: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--set-a", a->sets_a, "override an item of the first input's spec (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--set-b", a->sets_b, "override an item of the second input's spec (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--pairing", a->pairing, "how Corr pairs the sample vectors")
      ->check(CLI::IsMember({"auto", "index", "registered"}))
      ->default_val("auto");
  c->add_option("--corr", a->corr,
                "the reading of Corr, KEY=VALUE,...: values=composited|classified|accumulated, "
                "form=pearson|cosine, leading=keep|drop (docs/metrics.md); default "
                "values=composited,form=pearson,leading=keep");
  c->add_option("--threads", a->threads, "worker threads (0: all)")->default_val(0)->check(CLI::Range(0, 1024));
  add_max_memory_option(c, a->max_memory);
  add_fit_option(c, a->fit);
  {
    std::vector<std::string> forms;
    std::string help = "the HTML report's form:";
    for (const auto& f : kReportForms) {
      forms.emplace_back(f.name);
      help += std::string(" ") + std::string(f.name) + ": " + std::string(f.description) + ";";
    }
    help.back() = '.';
    c->add_option("--report", a->report, help)->check(CLI::IsMember(forms))->default_val("folder");
  }
  c->callback([a, &chosen] {
    chosen.name = "compare";
    std::string line = "dvrdiff compare";
    for (const auto& s : a->inputs) line += " " + s;
    if (!a->reference.empty()) line += " --reference " + a->reference;
    line += " --alpha " + a->alphas;
    for (const auto& s : a->sets) line += " --set " + s;
    for (const auto& s : a->sets_a) line += " --set-a " + s;
    for (const auto& s : a->sets_b) line += " --set-b " + s;
    if (a->pairing != "auto") line += " --pairing " + a->pairing;
    if (!a->corr.empty()) line += " --corr " + a->corr;
    if (a->report != "folder") line += " --report " + a->report;
    a->command_line = line;
    chosen.run = [a] {
      if (a->threads <= 0) return run_compare(*a);
      tbb::task_arena arena(a->threads);  // the image metrics and the maps too
      return arena.execute([&] { return run_compare(*a); });
    };
  });
}

}  // namespace dvrdiff::cli
