#include "cli/options.hpp"

namespace dvrdiff::cli {

void add_max_memory_option(CLI::App* command, std::string& text) {
  command->add_option("--max-memory", text,
                      "memory the sample records of one frame may take: bytes with an optional K, M, G or T "
                      "suffix, or none (default: half of the physical memory)");
}

void add_fit_option(CLI::App* command, std::string& mode) {
  command
      ->add_option("--fit-tf", mode,
                   "map the classification's values (transfer function, surface) onto the volume's values: "
                   "range (min .. max) or percentiles (p1 .. p99)")
      ->check(CLI::IsMember({"range", "percentiles"}));
}

}  // namespace dvrdiff::cli
