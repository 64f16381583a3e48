// Reports of a comparison: the paper-style tables as text and JSON, and an HTML page (no
// network) with the tables, the images and metric maps, the specs side by side with their
// differences highlighted, and a ray viewer: click a pixel to see both renderings' sample
// records along its ray plotted against depth. The page comes in two forms (ReportForm).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/enum_table.hpp"
#include "model/image.hpp"
#include "base/json_reader.hpp"
#include "model/sample_records.hpp"
#include "metrics/metrics.hpp"

namespace dvrdiff::metrics {

// One rendering taking part in a comparison.
struct ReportInput {
  std::string label;      // short name used in tables: "A", "B", "R", ...
  std::string source;     // what the user named: a preset, a spec file, an EXR file
  std::string spec_json;  // its resolved spec (empty when the file carries none)
  const Image* image = nullptr;            // required
  const SampleRecords* records = nullptr;  // null when there are none
  std::array<float, 3> background{0, 0, 0};  // to show the image over (the spec's background)
  // In place of `records`, for records never held whole (dvrdiff compare renders an
  // object-order input band by band): each pixel's ray viewer entries as records, the
  // entries ray_entries(its records, ReportOptions::ray_groups) gives (t0, t1, r, g, b, alpha
  // and accumulated_alpha of each; report_rays.hpp), and each pixel's number of records.
  const SampleRecords* entries = nullptr;
  std::span<const std::uint32_t> entry_counts;  // width * height, with `entries`

  bool has_records() const noexcept { return records || entries; }
  // Pixel p's number of records (0 without records).
  std::size_t record_count(std::size_t p) const noexcept {
    return records ? records->count(p) : entries ? std::size_t(entry_counts[p]) : 0;
  }
  std::uint64_t record_total() const noexcept;  // of every pixel
  float largest_accumulated_alpha() const noexcept;  // over every record; 0 without
};

// A picture written beside the report, shown in it.
struct ReportFigure {
  std::string group;   // section heading, e.g. "difference images", "alpha = 0.75"
  std::string title;   // caption, e.g. "NSD (B - A)"
  std::filesystem::path rainbow;  // PNG path (the only one for pictures that are not maps)
  std::filesystem::path viridis;  // PNG path of the same map in viridis; empty if none
};

// One comparison: `test` against `reference` (the paper's "A - B" row has test A and
// reference B).
struct PairResult {
  const ReportInput* test = nullptr;
  const ReportInput* reference = nullptr;
  ImageComparison image;
  bool has_data = false;  // both have records
  DataComparison data;
  std::vector<ReportFigure> figures;
  std::string label() const;  // "A - B"
};

// The metrics a --fail-above bound may name, and their value in a pair (empty when the
// metric is undefined for that pair: no records, or no pixel where it is defined):
//   mae, rmse                     grey channel, 0-255 scale
//   mae_nonblack, rmse_nonblack   grey, over the non-black pixels, 0-255
//   mae_<c>, rmse_<c>             c in r, g, b, a, grey; 0-255
//   differing                     % of the pixels where |A - B| is non-black
//   ssim_deficit                  1 - SSIM of grey
//   nsd_abs_<alpha>               max |NSD| at that alpha (alpha as alpha_text writes it)
//   nsd_mean_abs_<alpha>          |mean NSD|
//   corr_deficit_<alpha>          1 - MeanCorr of grey
//   corr_deficit_a_<alpha>        1 - MeanCorr of A (opacity)
// bound_metric_names lists them for the given alphas, in this order.
std::vector<std::string> bound_metric_names(const std::vector<double>& alphas);
std::optional<double> bound_metric_value(const PairResult& pair, const std::string& name);
// Text for HTML element content and attribute values: & < > " escaped.
std::string html_escape(std::string_view s);

// A threshold as the metric names write it: 0.95 -> "0.95", 0.5 -> "0.5".
std::string alpha_text(double alpha);

// A spec item whose difference between a pair's inputs changes what the numbers mean (the
// images, NS or Corr measure different quantities, not different approximations of one);
// the table of such items, each with its reason, is kMeaningItems in report.cpp.
struct MeaningDifference {
  std::string key;              // JSON path in the spec: "classification.color_domain"
  std::string test, reference;  // the item's value in each spec: compact JSON, a string
                                // without its quotes ("NAS", {"convention":"power","unit":1.0})
  std::string why;              // one line: why the numbers change meaning
};
// The items that differ between two resolved specs (JSON text), in the table's order. An
// item missing from either spec, or one that a spec's colour integration does not use, is
// not compared; an empty or unparsable spec gives none. Never throws on bad text.
std::vector<MeaningDifference> meaning_differences(const std::string& test_spec,
                                                   const std::string& reference_spec);
// The same for a pair's inputs.
std::vector<MeaningDifference> meaning_differences(const PairResult& pair);

// Why no pixel is reached by both inputs at `ac.alpha` (for an alpha with reached_both == 0),
// one sentence: "no pixel is reached by both: A reaches opacity 0.95 at 0 of 65536 pixels
// (its largest accumulated opacity is 0.31), B at 65536". The largest opacity of a side that
// reaches alpha nowhere is taken from its ReportInput::records, and left out without them.
std::string none_reached_reason(const PairResult& pair, const AlphaComparison& ac);

// The tables as plain text, like the paper's Tables 8 and 9 (and Fig. 8 when there are
// several pairs): image metrics per channel on both scales, then NSD (min, max, mean) and
// MeanCorr (grey, A) at every alpha, and the pairing rule used. First, one line per spec item
// that changes what the numbers mean and differs within a pair; an alpha no pixel reaches in
// both gets one line with none_reached_reason in place of its counts.
std::string format_text(const std::vector<PairResult>& pairs, const std::vector<double>& alphas);

// Everything in the tables as JSON (schema: docs/compare.md).
Json to_json(const std::vector<PairResult>& pairs, const std::vector<double>& alphas);

// The two forms of the HTML report.
enum class ReportForm { Folder, Single };
inline constexpr EnumEntry<ReportForm> kReportForms[] = {
    {ReportForm::Folder, "folder",
     "report.html refers to the PNGs beside it; every pixel's rays in rays/, loaded on a click"},
    {ReportForm::Single, "single",
     "one self-contained file (PNGs inline, the centre pixel of each cell of a coarse grid)"},
};

struct ReportOptions {
  std::string title = "dvrdiff compare";
  std::string command_line;         // shown at the top
  std::vector<double> alphas;       // the thresholds of the comparison
  std::vector<std::string> failed;  // --fail-above bounds that were exceeded, as text
  ReportForm form = ReportForm::Folder;
  // Single form: at most this many records (all inputs together) go into the ray viewer's
  // inline data; above it the viewer offers the centre pixel of every cell of a coarse grid,
  // the smallest grid (cells of s x s pixels) that fits.
  std::size_t ray_record_budget = 150000;
  // A pixel with more records than this is shown (and, in the folder form, stored) as this
  // many depth-ordered groups of consecutive records (ray_entries in report_rays.hpp); 0:
  // every record alone. The pixel's metrics in the viewer are exact either way.
  std::size_t ray_groups = 32;
  // Folder form: image rows per side file rays/band-NNNN.js.
  int ray_band_rows = 16;
};

// Writes the HTML report atomically. Folder form: the page refers to the figures by their
// path relative to its folder (they must be inside it) and the ray viewer's side files go
// to rays/ beside it. Single form: the figures' PNG files are read and embedded. Throws an
// Output error naming `path`, or an Input error naming a figure that cannot be read (or, in
// the folder form, is missing or outside the report's folder); nothing is written then.
void write_report(const std::filesystem::path& path, const std::vector<ReportInput>& inputs,
                  const std::vector<PairResult>& pairs, const ReportOptions& options);

// The spec items of several specs, flattened to "path.to.key" = value text, in the order
// they first appear; a missing item is empty. Used for the side-by-side table.
struct SpecRow {
  std::string key;
  std::vector<std::string> values;  // one per spec
  bool differs = false;
};
std::vector<SpecRow> spec_rows(const std::vector<std::string>& spec_jsons);

// Base64 (RFC 4648, with padding).
std::string base64(std::string_view bytes);

}  // namespace dvrdiff::metrics
