// The report's ray viewer data: each pixel's sample records as the viewer shows them (a
// pixel with many records as depth-ordered groups of consecutive records), written inline
// (the single-file report) or as one side file per band of image rows (the folder report).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "model/sample_records.hpp"
#include "metrics/report.hpp"

namespace dvrdiff::metrics {

// One entry of the viewer: a record, or a group of consecutive records of one pixel.
struct RayEntry {
  float t0 = 0, t1 = 0;       // the smallest t0 and the largest t1 of its records
  float r = 0, g = 0, b = 0;  // its records composited front to back among themselves
  float alpha = 0;            // ("over"), associated as the records are
  float accumulated_alpha = 0;  // the pixel's accumulated opacity after its last record, as
                                // that record says (exact, not recomputed)
  std::uint32_t count = 0;      // records in it
};

// The entries of one pixel's records (front to back). With n records and m = min(n,
// max_groups) entries, entry g holds records [floor(g n / m), floor((g + 1) n / m)): every
// record alone when n <= max_groups, else max_groups groups whose sizes differ by at most one.
// max_groups = 0 keeps every record alone. The viewer derives the group sizes from n and m
// the same way, so the side files do not store them.
std::vector<RayEntry> ray_entries(std::span<const SampleRecord> records, std::size_t max_groups);

// Appends the entries ray_entries(records, max_groups) gives to `out` as records (t0, t1, r,
// g, b, alpha and accumulated_alpha of each; the other fields default), and returns how many:
// what ReportInput::entries holds for records that are not kept.
std::size_t append_entry_records(std::span<const SampleRecord> records, std::size_t max_groups,
                                 std::vector<SampleRecord>& out);

// The bytes of a base64 text (RFC 4648, padding optional); throws an Input error on a
// character outside the alphabet.
std::string base64_decode(std::string_view text);

namespace detail {

// The viewer's data for the report at `report_path`: returns the JSON that goes inline into
// the page. For ReportForm::Single it holds the records of the centre pixel of every cell
// of the smallest grid within options.ray_record_budget; for ReportForm::Folder it holds
// only what every pixel shares (size, alphas, pairs), and every pixel's entries and metrics
// are written to rays/band-NNNN.js beside the report (bands of options.ray_band_rows rows).
// json is "null" when no input has records; cell is the single form's cell size (1: every
// pixel).
struct RayViewerData {
  std::string json;
  int cell = 1;
};
RayViewerData ray_viewer_data(const std::filesystem::path& report_path, const std::vector<ReportInput>& inputs,
                            const std::vector<PairResult>& pairs, const ReportOptions& options);

// The side file name of band b: "band-0007.js".
std::string ray_band_name(int band);

}  // namespace detail
}  // namespace dvrdiff::metrics
