#include "cli/data_fit.hpp"

#include <iostream>

#include "render/advice.hpp"

namespace dvrdiff::cli {

void add_fit_option(CLI::App* command, std::string& mode) {
  command
      ->add_option("--fit-tf", mode,
                   "map the classification's values (transfer function, surface) onto the volume's values: "
                   "range (min .. max) or percentiles (p1 .. p99)")
      ->check(CLI::IsMember({"range", "percentiles"}));
}

void fit_and_advise(Spec& spec, const Volume& volume, const std::string& mode, const std::string& who) {
  if (!mode.empty())
    std::cerr << who << ": "
              << fit_transfer_function(spec, summarize_values(volume), parse_fit_mode(mode, "--fit-tf")) << "\n";
  for (const Advice& a : advise(spec, volume)) std::cerr << who << ": warning: " << a.key << ": " << a.text << "\n";
}

}  // namespace dvrdiff::cli
