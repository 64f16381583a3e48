// The MPI transport of a distributed run (workflow/distribute.hpp), built with
// DVRDIFF_WITH_MPI: messages of any size as a size and then chunks of at most 1 GiB (MPI
// counts are ints), all on MPI_COMM_WORLD.
#include "cli/commands.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <thread>
#include <cstdlib>
#include <string>

#include "base/error.hpp"

namespace dvrdiff::cli {
namespace {

constexpr std::size_t kChunk = std::size_t(1) << 30;

class MpiTransport final : public workflow::Transport {
 public:
  MpiTransport() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;  // the ranks that share this one's memory: its node
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &on_node_);
    MPI_Comm_free(&node);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int ranks_on_node() const override { return on_node_; }
  void send(int to, int tag, std::string_view bytes) override {
    std::uint64_t n = bytes.size();
    MPI_Send(&n, 1, MPI_UINT64_T, to, tag, MPI_COMM_WORLD);
    for (std::size_t at = 0; at < bytes.size(); at += kChunk) {
      const std::size_t part = std::min(kChunk, bytes.size() - at);
      MPI_Send(bytes.data() + at, int(part), MPI_BYTE, to, tag, MPI_COMM_WORLD);
    }
  }
  std::string receive(int& from, int& tag) override {
    // Waiting, MPI_Recv spins on a core (Open MPI polls): rank 0 waits as long as an item
    // renders, beside the rank rendering it. Probe, then sleep 1 ms, instead.
    MPI_Status status;
    for (int arrived = 0;;) {
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
      if (arrived) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::uint64_t n = 0;
    MPI_Recv(&n, 1, MPI_UINT64_T, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, &status);
    from = status.MPI_SOURCE;
    tag = status.MPI_TAG;
    std::string bytes(n, '\0');
    // A sender's messages on one tag arrive in the order it sent them.
    for (std::size_t at = 0; at < bytes.size(); at += kChunk) {
      const std::size_t part = std::min<std::size_t>(kChunk, bytes.size() - at);
      MPI_Recv(bytes.data() + at, int(part), MPI_BYTE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    return bytes;
  }

 private:
  int rank_ = 0, size_ = 1, on_node_ = 1;
};

}  // namespace

bool mpi_built() { return true; }

workflow::Transport* start_mpi(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  static MpiTransport transport;
  return &transport;
}

void stop_mpi() { MPI_Finalize(); }

[[noreturn]] void abort_mpi(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

}  // namespace dvrdiff::cli
