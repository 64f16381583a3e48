// dvrdiff info: what a file holds. Volumes: format, dims, spacing, type, range and a
// histogram summary. EXR/PNG images: size, channels, embedded spec; deep EXR sample records:
// sample-count statistics.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <span>
#include <sstream>

#include "cli/commands.hpp"
#include "model/sample_records.hpp"
#include "data/volume_file.hpp"
#include "io/inspect.hpp"

namespace dvrdiff::cli {
namespace {

struct InfoOptions {
  std::string path;
  std::string type;
  std::vector<std::int64_t> dims;
  std::string endian = "little";
  std::int64_t header_bytes = 0;
  bool allow_nonfinite = false;
};

// Mean, standard deviation, percentiles and a 16-bin histogram of the samples, sorted in their
// stored type (an 8-bit volume takes one more byte per sample here, not eight).
template <class T>
void print_statistics_of(const Volume& v, std::span<const T> values) {
  double sum = 0, sum2 = 0;
  std::size_t nonfinite = 0;
  std::vector<T> sorted;
  sorted.reserve(values.size());
  for (const T s : values) {
    const float x = static_cast<float>(s);
    if (!std::isfinite(x)) {
      ++nonfinite;
      continue;
    }
    sum += x;
    sum2 += double(x) * x;
    sorted.push_back(s);
  }
  const std::size_t n = values.size() - nonfinite;
  const double mean = n ? sum / double(n) : 0.0;
  const double var = n ? std::max(0.0, sum2 / double(n) - mean * mean) : 0.0;
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) {
    return sorted.empty() ? 0.0f : static_cast<float>(sorted[static_cast<std::size_t>(q * double(sorted.size() - 1))]);
  };
  std::cout << "range: " << v.range().min << " .. " << v.range().max << "\n"
            << "mean: " << mean << ", std: " << std::sqrt(var) << "\n"
            << "percentiles: p1 " << quantile(0.01) << ", p50 " << quantile(0.5) << ", p99 "
            << quantile(0.99) << "\n";
  if (nonfinite) std::cout << "non-finite samples: " << nonfinite << "\n";
  std::map<float, std::size_t> distinct;
  for (const T x : sorted) {
    if (distinct.size() > 16) break;
    ++distinct[static_cast<float>(x)];
  }
  if (distinct.size() <= 16) {
    std::cout << "distinct values: " << distinct.size() << " (";
    bool first = true;
    for (const auto& [value, count] : distinct) {
      std::cout << (first ? "" : ", ") << value << " x" << count;
      first = false;
    }
    std::cout << ")\n";
    return;
  }
  constexpr int kBins = 16;
  std::size_t bins[kBins] = {};
  const double lo = v.range().min, hi = v.range().max;
  for (const T s : sorted) {
    const float x = static_cast<float>(s);
    const int b = hi > lo ? std::min(kBins - 1, int((x - lo) / (hi - lo) * kBins)) : 0;
    ++bins[b];
  }
  const std::size_t peak = *std::max_element(bins, bins + kBins);
  std::cout << "histogram (" << kBins << " bins):\n";
  for (int b = 0; b < kBins; ++b) {
    const double from = lo + (hi - lo) * b / kBins;
    const int bar = peak ? int(40.0 * double(bins[b]) / double(peak) + 0.5) : 0;
    std::cout << "  " << std::setw(12) << from << " " << std::setw(10) << bins[b] << " "
              << std::string(static_cast<std::size_t>(bar), '#') << "\n";
  }
}

void print_statistics(const Volume& v) {
  v.visit([&](auto values) { print_statistics_of(v, values); });
}

int run_info(const InfoOptions& o) {
  if (io::image_magic(o.path) != io::Magic::Unknown) {
    std::cout << io::format_file_info(io::inspect_image_file(o.path));
    return 0;
  }
  FileParams params;
  params.path = o.path;
  params.allow_nonfinite = o.allow_nonfinite;
  if (!o.type.empty() || !o.dims.empty()) {
    if (o.type.empty())
      throw Error(ErrorKind::Usage, "--dims: raw data also needs --type (uint8, uint16, int16 or float32)");
    params.format = VolumeFormat::Raw;
    params.type = parse_enum<ScalarType>(kScalarTypes, o.type, "--type");
    if (o.dims.size() != 3) throw Error(ErrorKind::Usage, "--dims: expected three integers");
    params.dims = {o.dims[0], o.dims[1], o.dims[2]};
    params.endian = parse_enum<Endian>(kEndians, o.endian, "--endian");
    params.header_bytes = o.header_bytes;
  }
  if (params.format == VolumeFormat::Auto && resolve_volume_format(params) == VolumeFormat::Raw) {
    const std::string unknown = unknown_volume_format_message(params, "--type and --dims");
    if (!unknown.empty()) throw Error(ErrorKind::Input, unknown);
    std::error_code ec;
    if (std::filesystem::is_directory(o.path, ec))
      throw Error(ErrorKind::Input, o.path + ": cannot open: is a directory");
    if (!std::filesystem::exists(o.path, ec))
      throw Error(ErrorKind::Input, o.path + ": cannot open: no such file");
    throw Error(ErrorKind::Usage, o.path + ": a raw file needs its sample type and dims: pass --type and --dims " +
                                      "(--endian and --header-bytes are optional), or give a file with a header " +
                                      "(NRRD, NIfTI, MetaImage, VTK image data)");
  }
  const auto info = data::inspect_volume_file(params);
  const Volume v = data::read_volume(params);
  std::cout << o.path << "\n"
            << "format: " << data::describe_format(info) << "\n";
  for (const std::string& note : info.notes) std::cout << "note: " << note << "\n";
  std::cout << "grid: " << enum_name<GridKind>(kGridKinds, v.grid()) << ", dims " << v.dims()[0]
            << "x" << v.dims()[1] << "x" << v.dims()[2] << " (" << v.sample_count()
            << " samples)\n"
            << "spacing: " << v.spacing()[0] << " " << v.spacing()[1] << " " << v.spacing()[2]
            << ", origin: " << v.origin()[0] << " " << v.origin()[1] << " " << v.origin()[2]
            << "\n"
            << "type: " << enum_name<ScalarType>(kScalarTypes, v.source_type()) << " (in memory as "
            << enum_name<ScalarType>(kScalarTypes, v.storage_type()) << ", " << format_bytes(v.sample_bytes())
            << ")\n";
  print_statistics(v);
  return 0;
}

}  // namespace

void add_info_command(CLI::App& app, Command& chosen) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* info = app.add_subcommand(
      "info", "describe a volume (NRRD, NIfTI, MetaImage, VTK image data, .den, raw) or an image "
              "(EXR, deep EXR, PNG)");
  set_examples(info, {
               "dvrdiff info /usr/share/doc/libvolpack1-dev/examples/brainsmall.den",
               "dvrdiff info records.exr"});
  info->add_option("file", o->path, "the file")->required();
  info->add_option("--type", o->type, "raw files: sample type (uint8, uint16, int16, float32)");
  info->add_option("--dims", o->dims, "raw files: three dimensions")->expected(3);
  info->add_option("--endian", o->endian, "raw files: little or big")->default_str("little");
  info->add_option("--header-bytes", o->header_bytes, "raw files: bytes to skip")->default_val(0);
  info->add_flag("--allow-nonfinite", o->allow_nonfinite, "accept NaN/Inf samples");
  info->callback([o, &chosen] {
    chosen.name = "info";
    chosen.run = [o] { return run_info(*o); };
  });
}

}  // namespace dvrdiff::cli
