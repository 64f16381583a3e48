// dvrdiff study accuracy: what accuracy costs in time. Renders every combination of the
// varied spec items, times each (median of in-process repeats, render alone and end to end),
// measures its error against a reference (a converged render or an image) and writes the
// table, accuracy.csv and accuracy.svg (error against time with the Pareto front).
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include <algorithm>
#include <cmath>

#include "workflow/distribute.hpp"
#include "workflow/study_file.hpp"
#include "base/json_reader.hpp"

namespace dvrdiff::workflow {

// A point (time, error) for the Pareto front.
struct CostPoint {
  double time = 0;
  double error = 0;
};

// The indices of the points not dominated in (time, error): no other point is at most as
// slow and at most as wrong, and strictly better in one (equal points are all kept). Sorted
// by time, then error. A sweep in time order: a point is on the front when its error is
// below that of every faster point.
inline std::vector<std::size_t> pareto_front(const std::vector<CostPoint>& points) {
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].time != points[b].time ? points[a].time < points[b].time
                                            : points[a].error < points[b].error;
  });
  std::vector<std::size_t> front;
  double best = INFINITY, best_time = -INFINITY;
  for (const std::size_t i : order) {
    const CostPoint& p = points[i];
    if (p.error < best || (p.error == best && p.time == best_time)) {
      front.push_back(i);
      best = p.error;
      best_time = p.time;
    }
  }
  return front;
}

struct AccuracyArgs {
  std::string spec;                    // preset, spec file, or an accuracy study name / file
  std::vector<Variation> vary;         // from --vary (appended to a study's)
  std::string reference;               // preset, spec file or flat EXR; a study gives its own
  std::vector<std::string> sets;       // --set, applied to the spec and a spec reference
  std::string output;                  // folder; empty: no files
  int repeats = 3;
  int threads = 0;
  std::string max_memory;              // --max-memory as given (parse_record_limit)
  std::string format = "text";         // text | json
  std::vector<double> alphas{0.75, 0.95};
  // The ranks of a distributed run (workflow/distribute.hpp): every rank calls run_accuracy
  // with the same arguments; ranks 1 .. N-1 render and time the combinations, one at a time,
  // and rank 0 writes the outputs. Null or one rank: this process alone.
  Transport* transport = nullptr;
};

// Runs the study, printing the table (or JSON) to `out`; returns 0. Throws dvrdiff::Error:
// Spec for an unknown key or a bad value (naming both), Input for a reference of another
// size (naming both sizes) or an unreadable file, Output for an unwritable folder.
int run_accuracy(const AccuracyArgs& args, std::ostream& out = std::cout);

// The built-in accuracy studies (studies/accuracy/*.json) by name.
std::vector<std::string> accuracy_study_names();

}  // namespace dvrdiff::workflow
