// dvrdiff explain: which spec items make two renderings differ, and how much of the
// difference each carries (explain/explain.hpp); tables or JSON on stdout, and with -o a
// folder with explain.json, explain.txt and the renderings along the path from A to B.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <tbb/task_arena.h>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "workflow/data_fit.hpp"
#include "workflow/progress.hpp"
#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "specs/presets.hpp"
#include "specs/spec_json.hpp"
#include "data/generators.hpp"
#include "explain/explain.hpp"

namespace dvrdiff::cli {

using workflow::fit_and_advise;
using workflow::progress_bar;
namespace {

namespace fs = std::filesystem;

struct ExplainArgs {
  std::vector<std::string> inputs;
  std::vector<std::string> metrics;
  std::size_t budget = 256;
  int max_exact_groups = 8;
  std::uint64_t seed = 1;
  std::vector<std::string> sets, sets_a, sets_b;
  int threads = 0;
  std::string format = "text";
  std::string output;
  std::string fit;  // --fit-tf
};

std::vector<std::string> split_metrics(const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const auto& g : given) {
    std::stringstream s(g);
    std::string item;
    while (std::getline(s, item, ','))
      if (!item.empty()) out.push_back(item);
  }
  return out;
}

int run_explain(const ExplainArgs& args, std::ostream& out) {
  if (args.inputs.size() != 2)
    throw Error(ErrorKind::Usage, "expected two inputs A B (presets or spec files), got " + std::to_string(args.inputs.size()));
  explain::ExplainOptions options;
  if (!args.metrics.empty()) options.metrics = split_metrics(args.metrics);
  for (const auto& m : options.metrics) {
    try {
      explain::check_metric(m);
    } catch (const Error& e) {
      throw e.with_context("--metric");
    }
  }
  options.budget = args.budget;
  options.max_exact_groups = args.max_exact_groups;
  options.seed = args.seed;
  options.threads = args.threads;
  options.keep_images = !args.output.empty();
  std::optional<AtomicFolder> folder;
  if (!args.output.empty()) folder.emplace(args.output, "explain");  // refused before any render

  std::vector<std::string> sets_a = args.sets, sets_b = args.sets;
  sets_a.insert(sets_a.end(), args.sets_a.begin(), args.sets_a.end());
  sets_b.insert(sets_b.end(), args.sets_b.begin(), args.sets_b.end());
  Spec a = load_spec(args.inputs[0], sets_a);
  Spec b = load_spec(args.inputs[1], sets_b);
  // --fit-tf and the warnings of render/advice.hpp, for each input's own volume (the
  // intermediate specs take the fitted classification of the side they switch to).
  fit_and_advise(a, data::make_volume(a.scene.volume), args.fit, "dvrdiff explain: A (" + args.inputs[0] + ")");
  fit_and_advise(b, data::make_volume(b.scene.volume), args.fit, "dvrdiff explain: B (" + args.inputs[1] + ")");
  options.progress = progress_bar("dvrdiff explain: rendering the intermediate specs:");
  const explain::ExplainResult result = explain::explain(a, b, options);

  const std::string header = "dvrdiff explain " + args.inputs[0] + " " + args.inputs[1] + ": ";
  const std::string text = header + explain::format_text(result);
  Json j = explain::to_json(result);
  j["a"] = args.inputs[0];
  j["b"] = args.inputs[1];
  if (folder) {
    explain::name_path_pictures(result, j);
    folder->build([&](const fs::path& dir) {
      explain::write_folder(result, j, text, "dvrdiff explain " + args.inputs[0] + " " + args.inputs[1], dir);
    });
    folder->commit();
  }
  if (args.format == "json") {
    out << json_dump(j, 2) << "\n";
  } else {
    out << text;
    if (folder) out << "wrote " << (fs::path(args.output) / "explain.txt").string() << "\n";
  }
  return 0;
}

}  // namespace

void add_explain_command(CLI::App& app, Command& chosen) {
  auto a = std::make_shared<ExplainArgs>();
  CLI::App* c = app.add_subcommand(
      "explain", "which spec items make two renderings differ, and how much of it each (Shapley values)");
  set_examples(c, {"dvrdiff explain levoy coherent-projection --set image.width=64 --set image.height=64",
                   "dvrdiff explain levoy levoy --set-b reconstruction.sampling.pattern=CF --metric grey.mae,grey.rmse "
                   "--format json -o levoy-cf"});
  c->add_option("inputs", a->inputs, "A B: presets or spec files")->required();
  c->add_option("--metric", a->metrics,
                "metrics, comma-separated: " + explain::metric_syntax() + "; default grey.mae,nsd.0.95")
      ->allow_extra_args(false);
  c->add_option("--budget", a->budget, "the most renders (distinct specs), A and B included")
      ->default_val(256)
      ->check(CLI::Range(std::size_t{2}, std::size_t{1} << 20));
  c->add_option("--max-exact-groups", a->max_exact_groups,
                "exact Shapley values up to this many groups (and 2^k <= budget); sampled beyond")
      ->default_val(8)
      ->check(CLI::Range(1, 62));
  c->add_option("--seed", a->seed, "seed of the permutation sampling")->default_val(1);
  c->add_option("--set", a->sets, "override an item of both specs: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--set-a", a->sets_a, "override an item of A's spec (repeatable)")->allow_extra_args(false);
  c->add_option("--set-b", a->sets_b, "override an item of B's spec (repeatable)")->allow_extra_args(false);
  c->add_option("--threads", a->threads, "worker threads (0: all)")->default_val(0)->check(CLI::Range(0, 1024));
  add_fit_option(c, a->fit);
  c->add_option("--format", a->format, "what goes to stdout")->check(CLI::IsMember({"text", "json"}))->default_val("text");
  c->add_option("-o,--output", a->output,
                "folder for explain.json, explain.txt and A.png, path-N.png, B.png (new, empty, or written by "
                "dvrdiff before: replaced whole)");
  c->callback([a, &chosen] {
    chosen.name = "explain";
    chosen.run = [a] {
      if (a->threads <= 0) return run_explain(*a, std::cout);
      tbb::task_arena arena(a->threads);
      return arena.execute([&] { return run_explain(*a, std::cout); });
    };
  });
}

}  // namespace dvrdiff::cli
