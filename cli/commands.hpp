// The dvrdiff subcommands. Each registers itself on the CLI11 app and sets `run`, which
// main() calls after parsing; results go to stdout, diagnostics to stderr.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "workflow/distribute.hpp"

namespace dvrdiff::cli {

struct Command {
  std::string name;          // for the "dvrdiff NAME: " prefix of messages
  std::function<int()> run;  // returns the exit code
  bool distributable = false;  // runs over the ranks of an MPI job (render, study run, study accuracy)
};

void add_data_command(CLI::App& app, Command& chosen);
void add_info_command(CLI::App& app, Command& chosen);
void add_presets_command(CLI::App& app, Command& chosen);
void add_spec_command(CLI::App& app, Command& chosen);
void add_render_command(CLI::App& app, Command& chosen);
void add_compare_command(CLI::App& app, Command& chosen);
void add_explain_command(CLI::App& app, Command& chosen);
void add_study_command(CLI::App& app, Command& chosen);
// `dvrdiff study accuracy`, registered by add_study_command on the study command.
void add_study_accuracy_command(CLI::App& study, Command& chosen);

// Text of the exit-code table, shown in --help.
std::string exit_code_help();

// Set when this process was started by a parallel launcher as one of several processes
// (mpirun, mpiexec or srun -n N): the variable that says so and the number of processes.
struct ParallelLaunch {
  std::string variable;
  long size = 1;
};
std::optional<ParallelLaunch> parallel_launch();

// MPI (cli/mpi_transport.cpp with DVRDIFF_WITH_MPI, else cli/no_mpi.cpp): whether this build
// has it; MPI_Init and the transport of MPI_COMM_WORLD (null without MPI); MPI_Finalize; and
// the end of the whole job with `code` (MPI_Abort), from any rank.
bool mpi_built();
workflow::Transport* start_mpi(int& argc, char**& argv);
void stop_mpi();
[[noreturn]] void abort_mpi(int code);
// The transport of this run when it is distributed (set by main() before the command runs).
workflow::Transport*& distributed_transport();

// Ends `command`'s --help with real examples (one command line each) above the exit codes.
void set_examples(CLI::App* command, std::initializer_list<std::string> examples);

}  // namespace dvrdiff::cli
