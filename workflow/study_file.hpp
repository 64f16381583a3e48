// The study files of `dvrdiff study`, parsed and checked without rendering anything: the
// comparison studies of studies/*.json (renderings, the comparisons between them, threshold
// maps) and the accuracy studies of studies/accuracy/*.json (a spec, the items varied and a
// reference), and the --vary arguments of `dvrdiff study accuracy`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/json_reader.hpp"
#include "specs/presets.hpp"
#include "specs/spec.hpp"

namespace dvrdiff::workflow {

struct StudyImage {
  std::string id;     // "A"
  std::string label;  // what it shows
  Json spec;          // patch over the study's base
};

struct StudyComparison {
  std::string name;                 // folder name, e.g. "F-I"
  std::string title;
  std::vector<std::string> inputs;  // image ids
  std::string reference;            // image id, or empty for a pair
  std::string alphas = "0.75,0.95";
  std::string pairing = "auto";
  std::string corr;  // the Corr reading, as `compare --corr` takes it; empty: the default
};

// NS maps of single renderings at several thresholds (the paper's Fig. 5).
struct StudyMaps {
  std::string name;                 // folder name, e.g. "NS"
  std::string title;
  std::vector<std::string> images;  // image ids
  std::vector<double> alphas;
};

// Which spec items make two of the study's renderings differ (`dvrdiff explain`): the
// Shapley values of each group of differing items for each metric.
struct StudyExplanation {
  std::string name;                 // folder name, e.g. "I-explained"
  std::string title;
  std::vector<std::string> inputs;  // two image ids: A, B (the values are differences from A)
  std::vector<std::string> metrics{"grey.mae", "nsd.0.5"};
  std::size_t budget = 256;         // renders at most
};

struct Study {
  std::string name, title, paper, notes, source;
  Json base = Json::object();
  std::vector<StudyImage> images;
  std::vector<StudyComparison> comparisons;
  std::vector<StudyMaps> maps;
  std::vector<StudyExplanation> explanations;
};

// Parses a comparison study; `source` names it in messages ("study fig9" or the file).
// Throws a Spec error naming the key path ("F.images[2].id: ...").
Study parse_study(const std::string& text, const std::string& source);

// One varied item: a spec key path and the values it takes (JSON).
struct Variation {
  std::string key;
  std::vector<Json> values;
};

// "KEY=V1,V2,..." -> a Variation. Values split at commas outside brackets, braces and quotes,
// each read as JSON when it parses (as --set reads values), else as a string. Throws a Usage
// error naming the argument when there is no "=", no key or no value.
Variation parse_variation(const std::string& argument);

// The base a combination starts from: a spec object, or a preset / spec file.
struct AccuracyBase {
  std::optional<Json> json;  // a spec object (from a study file)
  std::string source;        // a preset or spec file
  std::string origin;        // for messages
  Spec resolve(const std::vector<std::string>& assignments) const {
    return json ? spec_from_layers(*json, origin, assignments) : load_spec(source, assignments);
  }
};

struct AccuracyReference {
  std::optional<AccuracyBase> spec;  // a spec reference, or else an image file
  std::string file;
  std::string label;
};

struct AccuracyPlan {
  std::string title, notes;
  AccuracyBase base;
  std::vector<Variation> vary;
  AccuracyReference reference;
};

// True when `path` ends in .exr or .EXR (a reference that is an image, not a spec).
bool is_exr_file(const std::string& path);

// An accuracy study file: {"name", "title", "notes", "spec": {...} | "preset",
// "vary": [{"key", "values": [...]}], "reference": {spec patch over "spec"} | "preset/file"}.
// `origin` names it in messages; `name` is the title when it has none. Throws a Spec error.
AccuracyPlan parse_accuracy_study(const std::string& text, const std::string& origin,
                                  const std::string& name);

}  // namespace dvrdiff::workflow
