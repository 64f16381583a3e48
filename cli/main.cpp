// dvrdiff: render volumes with many direct volume rendering variants and compare them at
// the image level and at the data level. One subcommand table; only main() catches errors,
// maps them to the documented exit codes and prints one line.
#include <iostream>

#include "cli/commands.hpp"
#include "base/atomic_file.hpp"
#include "base/error.hpp"
#include "base/version.hpp"

int main(int argc, char** argv) {
  using namespace dvrdiff;
  install_interrupt_cleanup();
  CLI::App app{"dvrdiff " + std::string(kVersion) +
               ": direct volume rendering variants, compared at the image and the data level"};
  app.set_version_flag("--version", "dvrdiff " + std::string(kVersion));
  app.require_subcommand(1);
  app.footer(cli::exit_code_help());
  cli::Command chosen;
  cli::add_data_command(app, chosen);
  cli::add_info_command(app, chosen);
  cli::add_presets_command(app, chosen);
  cli::add_spec_command(app, chosen);
  cli::add_render_command(app, chosen);
  cli::add_compare_command(app, chosen);
  cli::add_explain_command(app, chosen);
  cli::add_study_command(app, chosen);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "dvrdiff: " << e.what() << " (see dvrdiff --help)\n";
    return static_cast<int>(ExitCode::UsageOrSpec);
  }
  std::string prefix = "dvrdiff " + chosen.name + ": ";
  // Started by mpirun or srun as one of several processes: without MPI support every one of
  // them would run the whole command and write the same outputs. Refuse before doing anything.
  workflow::Transport* transport = nullptr;
  if (const auto many = cli::parallel_launch()) {
    const std::string started = "started as one of " + std::to_string(many->size) + " processes (" + many->variable +
                                "=" + std::to_string(many->size) + "), but ";
    const std::string alone = ": each process would run the whole command and write the same outputs (expected one "
                              "process: run it without mpirun or srun, or with -n 1)";
    if (!chosen.distributable) {  // refused before MPI is started, by every process
      std::cerr << prefix << started << chosen.name << " does not run distributed (render, study run and study accuracy do, "
                << "in a build with MPI)" << alone << "\n";
      return static_cast<int>(ExitCode::UsageOrSpec);
    }
    if (!cli::mpi_built()) {
      std::cerr << prefix << started << "this build has no MPI support" << alone << "\n";
      return static_cast<int>(ExitCode::UsageOrSpec);
    }
    transport = cli::start_mpi(argc, argv);
    cli::distributed_transport() = transport;
    if (transport->rank() != 0) prefix += "rank " + std::to_string(transport->rank()) + ": ";
  }
  // Distributed, an error on any rank ends the whole job (the others may be waiting for it);
  // rank 0 alone writes outputs, and it writes none after an error.
  auto fail = [&](int code) {
    if (transport) cli::abort_mpi(code);
    return code;
  };
  int code = 0;
  try {
    code = chosen.run ? chosen.run() : static_cast<int>(ExitCode::UsageOrSpec);
  } catch (const Error& e) {
    std::cerr << prefix << e.what() << "\n";
    return fail(exit_code(e.kind()));
  } catch (const std::bad_alloc&) {
    std::cerr << prefix << "out of memory\n";
    return fail(static_cast<int>(ExitCode::InputOrData));
  } catch (const std::exception& e) {
    std::cerr << prefix << "internal error: " << e.what() << "\n";
    return fail(static_cast<int>(ExitCode::Internal));
  }
  if (transport) cli::stop_mpi();
  return code;
}
