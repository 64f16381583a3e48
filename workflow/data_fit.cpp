#include "workflow/data_fit.hpp"

#include <iostream>

#include "render/advice.hpp"

namespace dvrdiff::workflow {

void fit_and_advise(Spec& spec, const Volume& volume, const std::string& mode, const std::string& who) {
  if (!mode.empty())
    std::cerr << who << ": "
              << fit_transfer_function(spec, summarize_values(volume), parse_fit_mode(mode, "--fit-tf")) << "\n";
  for (const Advice& a : advise(spec, volume)) std::cerr << who << ": warning: " << a.key << ": " << a.text << "\n";
}

}  // namespace dvrdiff::workflow
