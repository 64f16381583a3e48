#include <cstdlib>
#include <string>

#include "cli/commands.hpp"

namespace dvrdiff::cli {

std::optional<ParallelLaunch> parallel_launch() {
  // The process counts the launchers put in each process's environment: Open MPI, MPICH and
  // Intel MPI (and Slurm's PMI), MVAPICH, and a Slurm job step (srun). A batch script that
  // runs dvrdiff once inside a larger allocation has none of these above 1.
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MV2_COMM_WORLD_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    const char* value = std::getenv(variable);
    if (!value || !*value) continue;
    char* end = nullptr;
    const long size = std::strtol(value, &end, 10);
    if (end && *end == '\0' && size > 1) return ParallelLaunch{variable, size};
  }
  return std::nullopt;
}

workflow::Transport*& distributed_transport() {
  static workflow::Transport* transport = nullptr;
  return transport;
}

}  // namespace dvrdiff::cli
