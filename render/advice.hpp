// Advice on a spec that is valid but probably not what was meant, and on how well its
// classification fits a volume; and the mapping of a transfer function onto a volume's
// values (docs/render.md#real-data-warnings-and---fit-tf).
#pragma once

#include <string>
#include <vector>

#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff {

// The finite samples' range and percentiles (the nearest-rank sample at q (n - 1)).
struct ValueSummary {
  double min = 0, max = 0, p1 = 0, p50 = 0, p99 = 0;
  std::size_t finite = 0;  // the samples they are taken over
  // "range 0 .. 202, p1 0, p50 3, p99 97"
  std::string describe() const;
};
ValueSummary summarize_values(const Volume& volume);

// One warning: the spec key it is about and one line saying what and how to fix it.
struct Advice {
  std::string key;
  std::string text;
};

// The spec alone: an associated (AS) colour above its opacity under the emission-absorption
// model (allowed, the medium then emits more than it absorbs, but it is what an unweighted
// colour map taken as AS looks like: pixel colours beyond 1).
std::vector<Advice> advise(const Spec& spec);

// The classification on the volume's values: zero opacity at every sample, or at fewer than
// 0.1 % of them, the data's summary in the line (by value alone, Classifier::transparent_on;
// an iso-value surface counts the samples next to a crossing of its contour values).
std::vector<Advice> advise(const Spec& spec, const Volume& volume);

// --fit-tf: the classification's data values (transfer function points, surface ranges,
// contours and boundaries) mapped linearly from their own extent [a, b] onto the volume's
// [min, max] ("range") or [p1, p99] ("percentiles"); the gradient-scaling magnitudes scale
// by the same factor. Returns what was done, in one line. Throws a Spec error when the
// classification has a single value (no extent to map) or the target is one value.
enum class FitMode { Range, Percentiles };
std::string fit_transfer_function(Spec& spec, const ValueSummary& values, FitMode mode);
// "range" or "percentiles"; throws a Usage error naming `option` otherwise.
FitMode parse_fit_mode(const std::string& text, const std::string& option);

}  // namespace dvrdiff
