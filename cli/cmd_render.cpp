// dvrdiff render and dvrdiff plan: render a spec (image, optional PNG and sample records,
// optional frame stats as JSON), or print what rendering it would compute.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "workflow/data_fit.hpp"
#include "workflow/memory_limit.hpp"
#include "workflow/output_names.hpp"
#include "workflow/progress.hpp"
#include "base/atomic_file.hpp"
#include "pipeline/plan.hpp"
#include "specs/presets.hpp"
#include "data/generators.hpp"
#include "io/deep_exr.hpp"
#include "io/exr.hpp"
#include "io/png.hpp"
#include "render/render.hpp"
#include "render/renderer.hpp"
#include "workflow/bricks.hpp"

namespace dvrdiff::cli {

using workflow::check_output_extension;
using workflow::make_parent_folders;
using workflow::parse_record_limit;
using workflow::fit_and_advise;
using workflow::progress_bar;
using workflow::record_limit_error;
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string source;
  std::vector<std::string> sets;
  std::string output;
  std::string png;
  std::string records;
  double records_alpha = 1.0;
  std::string max_memory;  // --max-memory, as given
  std::string fit;         // --fit-tf
  int threads = 0;
  int simd_lanes = 0;
  int repeat = 1;
  bool stats = false;
  bool plan_records = false;  // dvrdiff plan --records
  std::string brick_termination = "independent";  // under mpirun
  int radix = 8;                                   // under mpirun: radix-k compositing
};

// The options -o, --records, --threads and the like give.
RenderOptions render_options(const RenderArgs& a, std::uint64_t record_limit) {
  RenderOptions options;
  options.threads = a.threads;
  options.simd_lanes = a.simd_lanes;
  options.records = !a.records.empty();
  options.records_alpha = a.records_alpha;
  options.max_record_bytes = record_limit;
  return options;
}

// The outputs of a render, written all or none once the frame is made.
void write_outputs(const RenderArgs& a, const Spec& spec, const Frame& frame) {
  const std::string json = dump_spec(spec);
  for (const std::string* path : {&a.output, &a.png, &a.records})
    if (!path->empty()) make_parent_folders(*path);
  AtomicFileSet outputs;  // all of -o, --png, --records, or none
  outputs.add(a.output, [&](const fs::path& p) { io::write_exr(frame.image, p, json); });
  if (!a.png.empty()) {
    const auto& bg = spec.scene.background;
    outputs.add(a.png, [&](const fs::path& p) {
      io::write_png(frame.image, {float(bg[0]), float(bg[1]), float(bg[2])}, p, json);
    });
  }
  if (frame.records)
    outputs.add(a.records, [&](const fs::path& p) { io::write_deep_exr(*frame.records, p, json); });
  outputs.commit();
}

// Under mpirun with N > 1 ranks: a brick-parallel render, one brick per rank; rank 0
// composites the shares and writes the outputs (docs/scale-out.md).
int run_render_bricks(const RenderArgs& a, const Spec& spec, std::uint64_t record_limit, workflow::Transport& ranks) {
  if (!a.fit.empty())
    throw Error(ErrorKind::Usage, "--fit-tf " + a.fit + " under mpirun (expected none: a brick-parallel render's "
                                  "ranks each hold one brick; fit once with dvrdiff render, dvrdiff spec show, "
                                  "and render the fitted spec)");
  if (a.repeat != 1)
    throw Error(ErrorKind::Usage, "--repeat " + std::to_string(a.repeat) + " under mpirun (expected 1)");
  const RenderOptions options = render_options(a, record_limit);
  workflow::BrickRun run;
  std::optional<Frame> frame;
  try {
    frame = workflow::render_over_ranks(ranks, spec, options, a.radix, &run, a.brick_termination == "across");
  } catch (const RecordLimitError& e) {
    throw record_limit_error(e, a.source + " with --records " + a.records, record_limit, "--records-alpha");
  }
  if (!frame) return 0;  // not rank 0: the share is sent
  write_outputs(a, spec, *frame);
  if (a.stats) {
    Json j = frame->stats.to_json();
    const Json distribution = run.to_json();
    for (const auto& [key, value] : distribution.items()) j[key] = value;
    std::cout << j.dump() << "\n";
  }
  return 0;
}

int run_render(const RenderArgs& a) {
  check_output_extension("-o", a.output, ".exr",
                  "the image is written as OpenEXR" + std::string(a.png.empty() ? "; --png writes an 8-bit PNG" : ""));
  check_output_extension("--png", a.png, ".png", "an 8-bit PNG is written there");
  check_output_extension("--records", a.records, ".exr", "the records are written as a deep OpenEXR file");
  Spec spec = load_spec(a.source, a.sets);
  if (a.records_alpha <= 0 || a.records_alpha > 1)
    throw Error(ErrorKind::Usage, "--records-alpha " + std::to_string(a.records_alpha) +
                                      " (expected an opacity in (0, 1])");
  const std::uint64_t record_limit = parse_record_limit(a.max_memory);
  workflow::Transport* ranks = distributed_transport();
  if (ranks && ranks->size() > 1) return run_render_bricks(a, spec, record_limit, *ranks);
  const Volume volume = data::make_volume(spec.scene.volume);
  fit_and_advise(spec, volume, a.fit, "dvrdiff render");
  RenderOptions options = render_options(a, record_limit);
  options.progress = progress_bar("dvrdiff render:");
  // --repeat N: N frames in one process through one Renderer (from the second on, what
  // depends only on the volume and the unchanged spec items is reused); the last is kept.
  Renderer renderer;
  Frame frame;
  Json frame_ms = Json::array();
  try {
    for (int i = 0; i < a.repeat; ++i) {
      frame = renderer.render(spec, volume, options);
      frame_ms.push_back(frame.stats.render_ms);
    }
  } catch (const RecordLimitError& e) {
    throw record_limit_error(e, a.source + " with --records " + a.records, record_limit, "--records-alpha");
  }
  // The frame is made: the folders the outputs go to may be created now.
  write_outputs(a, spec, frame);
  if (a.stats) {
    Json j = frame.stats.to_json();
    if (a.repeat > 1) j["repeat_render_ms"] = frame_ms;
    std::cout << j.dump() << "\n";
  }
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, Command& chosen) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* r = app.add_subcommand("render", "render a spec or preset to an OpenEXR image");
  set_examples(r, {
               "dvrdiff render levoy -o levoy.exr --png levoy.png",
               "dvrdiff render splatting --set scene.volume.file=head.nrrd --records records.exr --stats -o splat.exr",
               "dvrdiff render levoy --set scene.volume.file=brainsmall.den --fit-tf percentiles -o head.exr",
               "mpirun -n 4 dvrdiff render levoy --set scene.volume.file=big.nrrd --stats -o big.exr"});
  r->add_option("spec", a->source, "a preset name or a spec file")->required();
  r->add_option("--set", a->sets, "override an item: path.to.key=value (repeatable)");
  r->add_option("-o,--output", a->output, "output image (OpenEXR, float RGBA)")->required();
  r->add_option("--png", a->png, "also write an 8-bit PNG over the background");
  r->add_option("--records", a->records, "write the sample records as a deep OpenEXR file");
  r->add_option("--records-alpha", a->records_alpha,
                "stop recording a pixel once its accumulated opacity reaches this, in (0, 1]")
      ->default_val(1.0);
  add_max_memory_option(r, a->max_memory);
  add_fit_option(r, a->fit);
  r->add_option("--threads", a->threads, "worker threads (0: all)")
      ->default_val(0)
      ->check(CLI::Range(0, 1024));
  r->add_option("--simd-lanes", a->simd_lanes,
                "SIMD lanes of the kernels that have them (0: the widest this CPU runs; 1, 2 or 4); "
                "the image is the same bits for every choice")
      ->default_val(0)
      ->check(CLI::IsMember({0, 1, 2, 4}));
  r->add_flag("--stats", a->stats, "print the frame stats as one JSON object on stdout");
  r->add_option("--brick-termination", a->brick_termination,
                "under mpirun (a brick-parallel render): independent: every rank renders its brick at once, "
                "stopping rays on its own opacity; across: ranks render in visibility order, each from the "
                "composite of those in front, so rays stop where one process stops them (exact, sequential)")
      ->default_val("independent")
      ->check(CLI::IsMember({"independent", "across"}));
  r->add_option("--radix", a->radix,
                "under mpirun, without --records: composite the image over the ranks by radix-k in rounds of "
                "at most K ranks (8: one round, direct send, up to 8 ranks; 2: binary swap)")
      ->default_val(8)
      ->check(CLI::Range(2, 1 << 20));
  r->add_option("--repeat", a->repeat,
                "render N frames in one process, reusing what the first built; keep the last "
                "(--stats adds each frame's render_ms as repeat_render_ms)")
      ->default_val(1)
      ->check(CLI::Range(1, 100000));
  r->callback([a, &chosen] {
    chosen.name = "render";
    chosen.distributable = true;  // brick-parallel under mpirun
    chosen.run = [a] { return run_render(*a); };
  });

  auto p = std::make_shared<RenderArgs>();
  CLI::App* plan = app.add_subcommand("plan", "print what rendering a spec will compute, and why");
  set_examples(plan, {
               "dvrdiff plan coherent-projection",
               "dvrdiff plan levoy --set color_lighting.lighting.model=phong --records"});
  plan->add_option("spec", p->source, "a preset name or a spec file")->required();
  plan->add_option("--set", p->sets, "override an item: path.to.key=value (repeatable)");
  plan->add_flag("--records", p->plan_records, "plan as if sample records were asked for");
  plan->callback([p, &chosen] {
    chosen.name = "plan";
    chosen.run = [p] {
      const Spec spec = load_spec(p->source, p->sets);
      RenderOptions options;
      options.records = p->plan_records;
      for (const auto& line : make_plan(spec, options).describe()) std::cout << line << "\n";
      return 0;
    };
  });
}

}  // namespace dvrdiff::cli
