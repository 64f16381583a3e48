// Ranks that are threads of one process, joined by an in-memory workflow::Transport: the
// distributed code paths without MPI (any number of ranks, under the sanitizers too).
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "workflow/distribute.hpp"

namespace dvrdiff::workflow {

// One mailbox per rank; a message keeps its sender and tag.
struct Mailboxes {
  struct Message {
    int from, tag;
    std::string bytes;
  };
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<std::deque<Message>> boxes;
  // What rank 0 did after an error message (one naming "cannot be read") reached it: the
  // items it handed out then (an item's message is its index; a stop's is empty).
  bool failure_reached_rank0 = false;
  int items_after_failure = 0;
  explicit Mailboxes(int n) : boxes(std::size_t(n)) {}
};

class ThreadTransport final : public Transport {
 public:
  ThreadTransport(Mailboxes& m, int rank) : m_(m), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return int(m_.boxes.size()); }
  void send(int to, int tag, std::string_view bytes) override {
    std::lock_guard<std::mutex> lock(m_.mutex);
    if (rank_ == 0 && m_.failure_reached_rank0 && !bytes.empty()) ++m_.items_after_failure;
    m_.boxes[std::size_t(to)].push_back({rank_, tag, std::string(bytes)});
    m_.arrived.notify_all();
  }
  std::string receive(int& from, int& tag) override {
    std::unique_lock<std::mutex> lock(m_.mutex);
    auto& box = m_.boxes[std::size_t(rank_)];
    m_.arrived.wait(lock, [&] { return !box.empty(); });
    const Mailboxes::Message message = box.front();
    box.pop_front();
    if (rank_ == 0 && message.bytes.find("cannot be read") != std::string::npos) m_.failure_reached_rank0 = true;
    from = message.from;
    tag = message.tag;
    return message.bytes;
  }

 private:
  Mailboxes& m_;
  int rank_;
};

}  // namespace dvrdiff::workflow
