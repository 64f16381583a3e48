// footprint-study: how accurate and how fast are Gaussian footprint tables?
//
// Westover's splatting looks each splat's footprint up in a table instead of evaluating
// the kernel's line integral per pixel. For a truncated Gaussian (sigma, radius R) this
// program builds radial tables (indexed by r^2, linear) and 2-D tables (bilinear) of
// several sizes, measures their error against the exact footprint
//   F(r) = sqrt(2 pi) sigma exp(-r^2 / (2 sigma^2)) erf(sqrt(R^2 - r^2) / (sqrt2 sigma))
// (max and RMS, relative to the peak F(0)), and times a lookup against an exact
// evaluation (median of repeated runs over the same random offsets).
//
// It uses only the installed library: find_package(dvrdiff) and dvrdiff::footprints.
//   footprint-study [--sigma S] [--radii 1.5,2,3] [--sizes 16,64,256,1024,4096]
//                   [--sizes-2d 16,64,256] [--samples N] [--lookups N] [--repeats N]
//                   [--format text|csv]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "base/version.hpp"
#include "footprints/gaussian.hpp"
#include "footprints/table.hpp"

namespace fp = dvrdiff::footprints;

namespace {

struct Options {
  double sigma = 0.7;
  std::vector<double> radii{1.5, 2.0, 3.0};
  std::vector<int> sizes{16, 64, 256, 1024, 4096};
  std::vector<int> sizes_2d{16, 64, 256};
  // Error samples: radial tables at least `samples` and 16 per table interval (so the
  // sharp rim is resolved); 2-D tables at least samples/16 and 4 per interval per axis.
  int samples = 4096;
  int lookups = 200000;  // offsets per timing run
  int repeats = 7;
  bool csv = false;
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "footprint-study: %s\nusage: footprint-study [--sigma S] [--radii R,R,...] "
               "[--sizes N,N,...] [--sizes-2d N,N,...] [--samples N] [--lookups N] "
               "[--repeats N] [--format text|csv]\n",
               problem.c_str());
  std::exit(2);
}

double to_number(const std::string& text, const std::string& option) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v <= 0)
    usage(option + ": \"" + text + "\" (expected a number > 0)");
  return v;
}

int to_count(const std::string& text, const std::string& option, int min) {
  const double v = to_number(text, option);
  if (v != std::floor(v) || v < min || v > 1e8)
    usage(option + ": \"" + text + "\" (expected an integer >= " + std::to_string(min) + ")");
  return static_cast<int>(v);
}

template <class T, class F>
std::vector<T> to_list(const std::string& text, F convert) {
  std::vector<T> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(convert(item));
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::printf("footprint-study: error and speed of Gaussian footprint tables "
                  "(dvrdiff %s)\n", dvrdiff::kVersion);
      std::exit(0);
    }
    if (i + 1 >= argc) usage(arg + " needs a value");
    const std::string value = argv[++i];
    if (arg == "--sigma") o.sigma = to_number(value, arg);
    else if (arg == "--radii")
      o.radii = to_list<double>(value, [&](const std::string& t) { return to_number(t, arg); });
    else if (arg == "--sizes")
      o.sizes = to_list<int>(value, [&](const std::string& t) { return to_count(t, arg, 2); });
    else if (arg == "--sizes-2d")
      o.sizes_2d = to_list<int>(value, [&](const std::string& t) { return to_count(t, arg, 2); });
    else if (arg == "--samples") o.samples = to_count(value, arg, 16);
    else if (arg == "--lookups") o.lookups = to_count(value, arg, 1);
    else if (arg == "--repeats") o.repeats = to_count(value, arg, 1);
    else if (arg == "--format" && (value == "text" || value == "csv")) o.csv = value == "csv";
    else usage("unknown option or value: " + arg + " " + value);
  }
  return o;
}

// Median over `repeats` runs of the time per call of f over every offset, in ns.
template <class F>
double median_ns(const std::vector<fp::Vec2>& offsets, int repeats, F&& f) {
  std::vector<double> runs;
  volatile double sink = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    double sum = 0;
    for (const fp::Vec2& q : offsets) sum += f(q);
    const auto stop = std::chrono::steady_clock::now();
    sink = sink + sum;
    runs.push_back(std::chrono::duration<double, std::nano>(stop - start).count() /
                   static_cast<double>(offsets.size()));
  }
  std::nth_element(runs.begin(), runs.begin() + repeats / 2, runs.end());
  return runs[static_cast<std::size_t>(repeats / 2)];
}

struct Row {
  double radius;
  const char* kind;
  int size;
  fp::TableError error;  // relative to the peak
  double kib;            // table memory
  double table_ns, exact_ns;
};

void print(const Options& o, const std::vector<Row>& rows) {
  if (o.csv) {
    std::printf("radius,kind,size,max_error,max_at,rms_error,kib,table_ns,exact_ns\n");
    for (const Row& r : rows)
      std::printf("%g,%s,%d,%.6e,%.6g,%.6e,%.3f,%.4g,%.4g\n", r.radius, r.kind, r.size,
                  r.error.max, r.error.max_at, r.error.rms, r.kib, r.table_ns, r.exact_ns);
    return;
  }
  std::printf("Gaussian footprint tables against the exact truncated footprint\n"
              "sigma %g (index units); errors relative to the peak F(0); time: median of %d "
              "runs of %d lookups\n\n",
              o.sigma, o.repeats, o.lookups);
  std::printf("%6s  %-6s  %6s  %10s  %7s  %10s  %9s  %9s  %9s  %7s\n", "radius", "table", "size",
              "max error", "at |q|", "RMS error", "KiB", "ns/table", "ns/exact", "speedup");
  for (const Row& r : rows)
    std::printf("%6.2f  %-6s  %6d  %10.3e  %7.3f  %10.3e  %9.1f  %9.2f  %9.2f  %6.1fx\n",
                r.radius, r.kind, r.size, r.error.max, r.error.max_at, r.error.rms, r.kib,
                r.table_ns, r.exact_ns, r.exact_ns / r.table_ns);
  std::printf("\nWhere the truncation shows (R below about 4 sigma) the largest error sits at the\n"
              "rim |q| -> R, where the footprint goes like sqrt(R^2 - r^2): it only halves when\n"
              "a table grows 4x. Where it does not (R = 3 at sigma 0.7) errors fall like h^2.\n");
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::vector<Row> rows;
  std::mt19937_64 rng(20010101);
  for (const double radius : o.radii) {
    const fp::Gaussian g{o.sigma, radius};
    const double peak = g.footprint(0);
    const auto exact_r = [&](double r) { return g.footprint(r); };
    const auto exact_q = [&](const fp::Vec2& q) { return g.footprint_r2(q[0] * q[0] + q[1] * q[1]); };
    // Offsets uniform over the table's square [-R, R]^2, the same for every table.
    std::uniform_real_distribution<double> u(-radius, radius);
    std::vector<fp::Vec2> offsets(static_cast<std::size_t>(o.lookups));
    for (auto& q : offsets) q = {u(rng), u(rng)};
    const double exact_ns = median_ns(offsets, o.repeats, exact_q);
    auto relative = [&](fp::TableError e) {
      e.max /= peak;
      e.rms /= peak;
      return e;
    };
    for (const int size : o.sizes) {
      const fp::RadialTable table(exact_r, radius, size);
      const int samples = std::max(o.samples, 16 * size);
      rows.push_back({radius, "radial", size, relative(fp::table_error(table, exact_r, samples)),
                      (size + 1) * sizeof(double) / 1024.0,
                      median_ns(offsets, o.repeats, [&](const fp::Vec2& q) { return table(q); }),
                      exact_ns});
    }
    for (const int size : o.sizes_2d) {
      const fp::Table2D table(exact_q, radius, size);
      const int samples = std::max(o.samples / 16, 4 * size);
      rows.push_back({radius, "2-D", size, relative(fp::table_error(table, exact_q, samples)),
                      double(size) * size * sizeof(double) / 1024.0,
                      median_ns(offsets, o.repeats, [&](const fp::Vec2& q) { return table(q); }),
                      exact_ns});
    }
  }
  print(o, rows);
  return 0;
}
