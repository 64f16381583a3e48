// Running a comparison study (studies/*.json or a study file): every rendering's spec
// resolved, each comparison run as run_compare() runs it, the threshold maps of single
// renderings (the paper's Fig. 5), one folder per comparison or map set, tables.txt and an
// index.html; what `dvrdiff study run` does (docs/studies.md).
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include "workflow/distribute.hpp"
#include "workflow/study_file.hpp"

namespace dvrdiff::workflow {

struct StudyRunArgs {
  std::string study;       // a built-in study name or a study file
  std::string output;      // the folder, built whole and put into place at the end
  double scale = 1.0;      // every image size scaled by this, in (0, 4]
  int threads = 0;         // 0: all
  std::string max_memory;  // --max-memory as given (parse_record_limit)
  std::string fit;         // --fit-tf: range, percentiles or empty
  std::string report = "single";  // the form of each comparison's report (metrics::kReportForms)
  std::vector<std::string> only;  // comparisons and map sets to run; empty: all
  // The ranks of a distributed run (workflow/distribute.hpp): every rank calls run_study with
  // the same arguments; the items are spread over ranks 1 .. N-1 and rank 0 writes the
  // folder, byte for byte as one process would. Null or one rank: this process alone.
  Transport* transport = nullptr;
};

// Runs the study, writing its folder and printing each table to `out` as it is done; returns
// 0. Throws dvrdiff::Error: Usage for an unknown study, --only name or scale, Input for a
// missing volume file (before anything is rendered), Output for a folder that may not be
// replaced, and what rendering and comparing throw; the folder is then left as it was.
int run_study(const StudyRunArgs& args, std::ostream& out = std::cout);

// The study called `name_or_file`: a built-in one (embedded_studies()) or a study file.
// Throws a Usage error listing the built-in names when it is neither, a Spec error for a
// malformed study.
Study find_study(const std::string& name_or_file);
// The built-in study names, comma-separated, for messages.
std::string names_of_studies();

}  // namespace dvrdiff::workflow
