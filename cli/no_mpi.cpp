// Built without DVRDIFF_WITH_MPI: no transport; a parallel launch is refused in main().
#include <cstdlib>

#include "cli/commands.hpp"

namespace dvrdiff::cli {

bool mpi_built() { return false; }
workflow::Transport* start_mpi(int&, char**&) { return nullptr; }
void stop_mpi() {}
[[noreturn]] void abort_mpi(int code) { std::_Exit(code); }

}  // namespace dvrdiff::cli
