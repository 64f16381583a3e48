// Options several commands share: --max-memory (workflow/memory_limit.hpp) and --fit-tf
// (workflow/data_fit.hpp).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace dvrdiff::cli {

// Registers --max-memory on `command`, into `text` (read by workflow::parse_record_limit).
void add_max_memory_option(CLI::App* command, std::string& text);
// Adds --fit-tf MODE to `command` (range or percentiles).
void add_fit_option(CLI::App* command, std::string& mode);

}  // namespace dvrdiff::cli
