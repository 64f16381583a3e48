// compare-two-specs: render two specs and compare them at the image level and at the data
// level (Kim, Wittenbrink & Pang, Sec. 6) through the library API.
//
// Each spec is a preset name or a spec file (JSON), as for `dvrdiff render`; both are
// rendered with dvrdiff::render() keeping their sample records, then compared with
// dvrdiff::metrics: MAE, RMSE, PSNR and SSIM per channel, and at each opacity threshold
// alpha the NSD (difference in the number of samples needed to reach alpha) and MeanCorr
// (the mean correlation of the samples' colours up to alpha).
//
// It uses only the installed library: find_package(dvrdiff) and dvrdiff::dvrdiff.
//   compare-two-specs A B [--set k=v]... [--size N] [--alphas 0.75,0.95] [--format text|json]
// --set applies to both specs; --size N renders both at N x N pixels.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "specs/presets.hpp"
#include "base/version.hpp"
#include "metrics/metrics.hpp"
#include "render/render.hpp"

namespace m = dvrdiff::metrics;

namespace {

struct Options {
  std::string a, b;
  std::vector<std::string> sets;
  int size = 0;  // 0: the specs' own image size
  std::vector<double> alphas{0.75, 0.95};
  bool json = false;
};

[[noreturn]] void usage(const std::string& problem) {
  std::cerr << "compare-two-specs: " << problem
            << "\nusage: compare-two-specs A B [--set k=v]... [--size N] [--alphas a,b,...] "
               "[--format text|json]\n  A, B: a preset name (see `dvrdiff presets`) or a spec "
               "file\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << "compare-two-specs: render two specs and compare them (dvrdiff "
                << dvrdiff::kVersion << ")\n";
      std::exit(0);
    }
    if (arg.rfind("--", 0) != 0) {
      positional.push_back(arg);
      continue;
    }
    if (i + 1 >= argc) usage(arg + " needs a value");
    const std::string value = argv[++i];
    if (arg == "--set") {
      o.sets.push_back(value);
    } else if (arg == "--size") {
      char* end = nullptr;
      const long n = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || n < 1 || n > 16384)
        usage("--size: \"" + value + "\" (expected an integer in [1, 16384])");
      o.size = static_cast<int>(n);
    } else if (arg == "--alphas") {
      o.alphas.clear();
      std::stringstream in(value);
      for (std::string item; std::getline(in, item, ',');) {
        char* end = nullptr;
        const double a = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(a > 0 && a <= 1))
          usage("--alphas: \"" + item + "\" (expected opacities in (0, 1])");
        o.alphas.push_back(a);
      }
    } else if (arg == "--format" && (value == "text" || value == "json")) {
      o.json = value == "json";
    } else {
      usage("unknown option or value: " + arg + " " + value);
    }
  }
  if (positional.size() != 2) usage("expected two specs, A and B");
  o.a = positional[0];
  o.b = positional[1];
  return o;
}

struct Rendering {
  dvrdiff::Spec spec;
  dvrdiff::Frame frame;
};

Rendering render(const std::string& source, const Options& o) {
  Rendering r;
  r.spec = dvrdiff::load_spec(source, o.sets);  // throws dvrdiff::Error naming the source
  if (o.size > 0) {
    r.spec.image.width = r.spec.image.height = o.size;
    r.spec.image.supersampling = 1;  // a sample record belongs to one ray
    dvrdiff::validate(r.spec);
  }
  dvrdiff::RenderOptions options;
  options.records = true;  // the data-level metrics read the sample records
  r.frame = dvrdiff::render(r.spec, options);
  return r;
}

// The opacity at which a rendering's records stop: early termination cuts rays there.
double cut_alpha(const dvrdiff::Spec& spec) {
  return std::fmin(1.0, spec.reconstruction.termination);
}

dvrdiff::Json optional_json(const std::optional<double>& v) {
  return v ? dvrdiff::Json(*v) : dvrdiff::Json(nullptr);
}

dvrdiff::Json summary_json(const m::Summary& s) {
  if (!s.defined()) return nullptr;
  return {{"count", s.count}, {"min", s.min}, {"max", s.max}, {"mean", s.mean}};
}

dvrdiff::Json to_json(const Options& o, const Rendering& a, const Rendering& b,
                      const m::ImageComparison& image, const m::DataComparison& data) {
  dvrdiff::Json channels = dvrdiff::Json::object();
  for (const m::Channel c : m::kChannels) {
    const m::ChannelMetrics& x = image[c];
    channels[m::channel_name(c)] = {{"mae", x.mae},
                                    {"rmse", x.rmse},
                                    {"max_abs", x.max_abs},
                                    {"psnr_db", optional_json(x.psnr_db)},
                                    {"ssim", optional_json(x.ssim)}};
  }
  dvrdiff::Json alphas = dvrdiff::Json::array();
  for (const m::AlphaComparison& x : data.alphas) {
    dvrdiff::Json corr = dvrdiff::Json::object();
    for (const m::Channel c : m::kChannels) corr[m::channel_name(c)] = summary_json(x[c].summary);
    alphas.push_back({{"alpha", x.alpha},
                      {"reached_a", x.reached_a},
                      {"reached_b", x.reached_b},
                      {"reached_both", x.reached_both},
                      {"nsd", summary_json(x.nsd_summary)},
                      {"mean_corr", corr}});
  }
  return {{"a", o.a},
          {"b", o.b},
          {"width", image.width},
          {"height", image.height},
          {"records_a", a.frame.records->total()},
          {"records_b", b.frame.records->total()},
          {"nonblack_percent", image.nonblack_percent()},
          {"differing_percent", image.differing_percent()},
          {"channels", channels},
          {"pairing", m::pairing_name(data.pairing)},
          {"pairing_reason", data.pairing_reason},
          {"alphas", alphas}};
}

std::string number(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, *v);
  return buffer;
}

void print_text(const Options& o, const Rendering& a, const Rendering& b,
                const m::ImageComparison& image, const m::DataComparison& data) {
  auto engine = [](const Rendering& r) {
    return std::string(dvrdiff::enum_name<dvrdiff::Engine>(dvrdiff::kEngines, r.spec.algorithm.engine));
  };
  std::printf("A: %s (engine %s, %zu sample records)\n", o.a.c_str(), engine(a).c_str(),
              a.frame.records->total());
  std::printf("B: %s (engine %s, %zu sample records)\n", o.b.c_str(), engine(b).c_str(),
              b.frame.records->total());
  std::printf("\nImage level, %d x %d pixels: non-black %.1f %% (A or B), differing %.1f %%\n",
              image.width, image.height, image.nonblack_percent(), image.differing_percent());
  std::printf("%-5s  %9s  %9s  %9s  %9s  %7s\n", "", "MAE 255", "RMSE 255", "max 255", "PSNR dB",
              "SSIM");
  for (const m::Channel c : m::kChannels) {
    const m::ChannelMetrics& x = image[c];
    std::printf("%-5s  %9.3f  %9.3f  %9.3f  %9s  %7s\n", m::channel_name(c), x.mae255(),
                x.rmse255(), x.max_abs * 255.0, number(x.psnr_db, "%.2f").c_str(),
                number(x.ssim, "%.4f").c_str());
  }
  std::printf("\nData level (pairing %s: %s)\n", m::pairing_name(data.pairing),
              data.pairing_reason.c_str());
  std::printf("%6s  %9s  %9s  %9s  %20s  %8s  %8s  %8s  %8s  %8s\n", "alpha", "reached A",
              "reached B", "both", "NSD min/max/mean", "Corr R", "Corr G", "Corr B", "Corr A",
              "Corr grey");
  for (const m::AlphaComparison& x : data.alphas) {
    char nsd[64] = "-";
    if (x.nsd_summary.defined())
      std::snprintf(nsd, sizeof nsd, "%.0f/%.0f/%.3f", x.nsd_summary.min, x.nsd_summary.max,
                    x.nsd_summary.mean);
    std::printf("%6.2f  %9zu  %9zu  %9zu  %20s", x.alpha, x.reached_a, x.reached_b,
                x.reached_both, nsd);
    for (const m::Channel c : m::kChannels) {
      const m::Summary& s = x[c].summary;
      std::printf("  %8s", number(s.defined() ? std::optional<double>(s.mean) : std::nullopt,
                                  "%.4f").c_str());
    }
    std::printf("\n");
  }
  std::printf("\nMeanCorr is the mean over the pixels where Corr is defined (both reach alpha "
              "and neither vector is constant).\n");
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    const Rendering a = render(o.a, o);
    const Rendering b = render(o.b, o);
    const m::ImageComparison image = m::compare_images(a.frame.image, b.frame.image);
    m::DataMetricsOptions options;
    options.alphas = o.alphas;
    options.cut_alpha_a = cut_alpha(a.spec);
    options.cut_alpha_b = cut_alpha(b.spec);
    const m::DataComparison data = m::compare_records(*a.frame.records, *b.frame.records, options);
    if (o.json)
      std::cout << to_json(o, a, b, image, data).dump(2) << "\n";
    else
      print_text(o, a, b, image, data);
  } catch (const dvrdiff::Error& e) {
    std::cerr << "compare-two-specs: " << e.what() << "\n";
    return dvrdiff::exit_code(e.kind());
  }
  return 0;
}
