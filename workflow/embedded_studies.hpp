// The study files of studies/, carried by the library (generated from studies/*.json).
#pragma once

#include <string_view>
#include <vector>

namespace dvrdiff::workflow {

struct EmbeddedStudy {
  std::string_view name;  // the file name without .json
  std::string_view text;  // its JSON
};

const std::vector<EmbeddedStudy>& embedded_studies();
// The accuracy studies of studies/accuracy/ (dvrdiff study accuracy NAME).
const std::vector<EmbeddedStudy>& embedded_accuracy_studies();

}  // namespace dvrdiff::workflow
