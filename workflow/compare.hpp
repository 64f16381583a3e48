// dvrdiff compare as a library call, for the command, the studies and the Python module.
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include "base/atomic_file.hpp"
#include "metrics/report.hpp"

namespace dvrdiff::workflow {

struct CompareArgs {
  std::vector<std::string> inputs;  // presets, spec files, EXR / deep EXR files
  std::vector<std::string> labels;  // per input; default A, B, C, ...
  std::string reference;            // compare every input against this one
  std::string reference_label;      // when the reference is not an input; default R
  std::string alphas = "0.75,0.95";
  std::string output;               // folder for images, maps, metrics.json, report.html
  std::string format = "text";      // text | json, to `out`
  std::vector<std::string> fail_above;
  std::vector<std::string> sets, sets_a, sets_b;
  std::string pairing = "auto";
  std::string corr;                 // --corr: the Corr reading (metrics::parse_corr_reading); empty: default
  int threads = 0;
  std::string max_memory;           // --max-memory as given (parse_record_limit); empty: default
  std::string fit;                  // --fit-tf: range, percentiles or empty
  bool no_maps = false;
  std::string report = "folder";    // --report: folder | single (metrics::kReportForms)
  std::string command_line;
  // What the progress lines on a terminal start with (cli/progress.hpp); empty: "dvrdiff
  // compare:". A study names its comparison there.
  std::string progress;
  // Set by a study, whose comparisons write inside the folder it is building: `output` is
  // then written in place (the study puts its whole folder into place at the end), and the
  // paths in that folder (spec inputs, the report) are shown as they will be once it is.
  const AtomicFolder* within = nullptr;
  // When set, receives every picture the run wrote into its output folder (inputs, difference
  // images and maps of every pair), each with the folder it was written in: the study's index
  // shows them.
  std::vector<metrics::ReportFigure>* figures = nullptr;
};

// Runs the comparison, printing the tables (or JSON) to `out`; returns the exit code (0, or
// 1 when a --fail-above bound is exceeded). Throws dvrdiff::Error for bad input. The output
// folder is built through an AtomicFolder (unless `within` is set): one that may not be
// replaced is refused before anything is rendered, and it appears whole or not at all.
int run_compare(const CompareArgs& args, std::ostream& out = std::cout);

}  // namespace dvrdiff::workflow
