// run_items() over ranks that are threads of this process, joined by an in-memory transport:
// the scheduling, the results and the failures, without MPI.
#include "workflow/distribute.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "base/error.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/thread_transport.hpp"

namespace dvrdiff::workflow {
namespace {

struct Outcome {
  std::map<std::size_t, std::string> results;  // rank 0's done() calls
  std::vector<std::vector<std::size_t>> worked;  // the items each rank ran, in order
  std::string error;                              // what rank 0 threw
  ErrorKind kind = ErrorKind::Internal;
  bool failure_reached_rank0 = false;             // Mailboxes' account
  int items_after_failure = 0;
};

Outcome run_on(int ranks, const std::vector<std::size_t>& order, std::size_t failing = std::size_t(-1)) {
  Mailboxes boxes(ranks);
  Outcome run;
  run.worked.resize(std::size_t(ranks));
  std::mutex results_mutex;
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      ThreadTransport t(boxes, r);
      try {
        run_items(
            &t, order,
            [&](std::size_t i) {
              run.worked[std::size_t(r)].push_back(i);
              if (i == failing) throw Error(ErrorKind::Input, "item " + std::to_string(i) + " cannot be read");
              return "result of " + std::to_string(i) + " on " + std::to_string(r);
            },
            [&](std::size_t i, std::string result) {
              std::lock_guard<std::mutex> lock(results_mutex);
              EXPECT_TRUE(run.results.emplace(i, std::move(result)).second) << "item " << i << " done twice";
            });
      } catch (const Error& e) {
        EXPECT_EQ(r, 0) << "only rank 0 throws";
        run.error = e.what();
        run.kind = e.kind();
      }
    });
  for (auto& t : threads) t.join();
  run.failure_reached_rank0 = boxes.failure_reached_rank0;
  run.items_after_failure = boxes.items_after_failure;
  return run;
}

TEST(Distribute, EveryItemRunsOnceOnAWorkerAndComesBackToRankZero) {
  const std::vector<std::size_t> order = {4, 0, 7, 1, 2, 3, 5, 6, 9, 8};
  for (int ranks : {2, 3, 5, 12}) {
    SCOPED_TRACE(ranks);
    const Outcome run = run_on(ranks, order);
    EXPECT_TRUE(run.error.empty()) << run.error;
    EXPECT_TRUE(run.worked[0].empty()) << "rank 0 schedules only";
    ASSERT_EQ(run.results.size(), order.size());
    std::multiset<std::size_t> ran;
    for (int r = 1; r < ranks; ++r)
      for (std::size_t i : run.worked[std::size_t(r)]) {
        ran.insert(i);
        EXPECT_EQ(run.results.at(i), "result of " + std::to_string(i) + " on " + std::to_string(r));
      }
    EXPECT_EQ(ran, std::multiset<std::size_t>(order.begin(), order.end()));
    // The first items handed out are the first of `order`, one to each worker.
    std::set<std::size_t> first, expected;
    for (int r = 1; r < ranks && std::size_t(r) <= order.size(); ++r) {
      first.insert(run.worked[std::size_t(r)].front());
      expected.insert(order[std::size_t(r - 1)]);
    }
    EXPECT_EQ(first, expected);
  }
}

TEST(Distribute, OneRankOrNoTransportRunsEveryItemInOrder) {
  std::vector<std::size_t> seen;
  run_items(nullptr, {2, 0, 1}, [](std::size_t i) { return std::to_string(i); },
            [&](std::size_t i, std::string r) {
              EXPECT_EQ(r, std::to_string(i));
              seen.push_back(i);
            });
  EXPECT_EQ(seen, (std::vector<std::size_t>{2, 0, 1}));
  const Outcome run = run_on(1, {1, 0});
  EXPECT_EQ(run.worked[0], (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(run.results.size(), 2u);
}

TEST(Distribute, AFailureOnAWorkerStopsTheOthersAndIsThrownOnRankZero) {
  std::vector<std::size_t> order(40);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const Outcome run = run_on(4, order, 5);
  EXPECT_EQ(run.error, "item 5 cannot be read");
  EXPECT_EQ(run.kind, ErrorKind::Input);
  EXPECT_FALSE(run.results.count(5));
  // Once the failure reached rank 0 it handed out nothing more (how many items the other
  // workers ran before that depends on the threads' timing: all of them, if the failing
  // worker is held up before it sends its error).
  EXPECT_TRUE(run.failure_reached_rank0);
  EXPECT_EQ(run.items_after_failure, 0) << "work went on after the failure";
  std::multiset<std::size_t> ran;
  for (const auto& w : run.worked) ran.insert(w.begin(), w.end());
  for (std::size_t i : order) EXPECT_LE(ran.count(i), 1u) << "item " << i << " ran twice";
}

TEST(Distribute, TreesPackAndUnpackByteForByte) {
  test::TempDir from, to;
  std::filesystem::create_directories(from / "a" / "b");
  std::ofstream(from / "top.txt") << "top";
  std::ofstream(from / "a" / "b" / "deep.bin") << std::string("\0\1\2 binary", 10);
  std::ofstream(from / "a" / "empty");
  const std::string packed = pack_tree(from.path());
  EXPECT_EQ(pack_tree(from.path()), packed) << "the same tree, the same bytes";
  unpack_tree(packed, to.path());
  EXPECT_EQ(pack_tree(to.path()), packed);
  std::ifstream deep(to / "a/b/deep.bin", std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(deep), {}), std::string("\0\1\2 binary", 10));
  // A result may not write outside its folder.
  EXPECT_THROW(unpack_tree(pack_fields({"../escape", "x"}), to.path()), Error);
  EXPECT_THROW(unpack_tree(pack_fields({"/etc/escape", "x"}), to.path()), Error);
  EXPECT_THROW(unpack_fields(std::string_view(packed).substr(0, packed.size() - 1)), Error);
}

}  // namespace
}  // namespace dvrdiff::workflow
