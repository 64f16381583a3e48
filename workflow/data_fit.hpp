// What render and compare do between loading a spec's volume and rendering it: --fit-tf
// (the classification mapped onto the volume's values) and the warnings of
// render/advice.hpp, each one line on stderr.
#pragma once

#include <string>

#include "specs/spec.hpp"
#include "model/volume.hpp"

namespace dvrdiff::workflow {

// Applies --fit-tf (when `mode` is not empty) and prints the advice for spec and volume;
// `who` prefixes the lines ("dvrdiff render", "dvrdiff compare: A (levoy)").
void fit_and_advise(Spec& spec, const Volume& volume, const std::string& mode, const std::string& who);

}  // namespace dvrdiff::workflow
