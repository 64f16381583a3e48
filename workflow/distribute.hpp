// Work spread over the processes of a distributed run (MPI under `mpirun`, or any other
// message layer): the items of a study handed out one at a time, the most expensive first,
// their results sent back to rank 0, which alone writes the outputs. The library has no MPI
// dependency: the command supplies a Transport (cli/mpi_transport.cpp), a test can supply
// threads.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace dvrdiff::workflow {

// Point-to-point messages of bytes between the ranks of one job.
class Transport {
 public:
  virtual ~Transport() = default;
  virtual int rank() const = 0;  // 0 .. size() - 1
  virtual int size() const = 0;
  // How many ranks of the job share this rank's node (machine), this one included.
  virtual int ranks_on_node() const { return 1; }
  virtual void send(int to, int tag, std::string_view bytes) = 0;
  // The next message for this rank from any rank, in the order each sender sent them.
  virtual std::string receive(int& from, int& tag) = 0;
};

// Runs work(i) for every i of `order` (a permutation of the items, the first handed out
// first) and gives each result to done(i, result) on rank 0, in the order they come back.
// With no transport or one rank, rank 0 runs every item itself, in `order`. Otherwise rank 0
// only schedules (dynamically: a rank that returns a result gets the next item) while ranks
// 1 .. N-1 work, and every rank returns once all items are done. An Error thrown by work() on
// a rank, or by done(), stops the other ranks after their current item (they return) and is
// thrown on rank 0 with its kind and message.
void run_items(Transport* transport, const std::vector<std::size_t>& order,
               const std::function<std::string(std::size_t)>& work,
               const std::function<void(std::size_t, std::string)>& done);

// A folder tree as one string (relative paths, contents; sorted, so equal trees give equal
// bytes) and back. unpack_tree writes below `root`, creating folders; it throws an Output
// error naming the file it cannot write.
std::string pack_tree(const std::filesystem::path& root);
void unpack_tree(std::string_view packed, const std::filesystem::path& root);

// Length-prefixed fields in one string, for results made of several parts.
std::string pack_fields(const std::vector<std::string>& fields);
std::vector<std::string> unpack_fields(std::string_view packed);

}  // namespace dvrdiff::workflow
