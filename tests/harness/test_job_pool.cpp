// tools::study::JobPool, the job pool of gpeio table1 and gpeio montecarlo: N jobs at a time,
// results handed over one at a time in order of completion, cancellation by SIGINT.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "gpeio/harness/study_exec.h"
#include "test_support.h"

namespace gpeio::tools::study {
namespace {

// Jobs that wait until the test releases them: the test decides the order of completion and
// sees how many run at once, without any timing.
TEST(JobPool, RunsNJobsAtATimeAndHandsOverResultsInOrderOfCompletion) {
  constexpr int kJobs = 3;
  constexpr std::size_t kN = 9;
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::size_t> waiting, started, completed;
  std::vector<bool> released(kN, false);
  std::size_t max_waiting = 0;
  bool in_done = false, overlapping_done = false;
  JobPool pool(kJobs, false);
  JobPool::Hooks h;
  h.start = [&](std::size_t k) {
    started.push_back(k);  // under the pool's lock
    return true;
  };
  h.work = [&](std::size_t k) {
    std::unique_lock<std::mutex> lk(m);
    waiting.push_back(k);
    max_waiting = std::max(max_waiting, waiting.size());
    cv.notify_all();
    cv.wait(lk, [&] { return released[k]; });
    waiting.erase(std::find(waiting.begin(), waiting.end(), k));
  };
  h.done = [&](std::size_t k) {
    overlapping_done = overlapping_done || in_done;
    in_done = true;
    {
      std::lock_guard<std::mutex> lk(m);
      completed.push_back(k);
    }
    cv.notify_all();
    in_done = false;
  };
  bool cancelled = true;
  std::thread runner([&] { cancelled = pool.run(kN, h); });
  std::vector<std::size_t> release_order;
  for (std::size_t step = 0; step < kN; ++step) {
    std::unique_lock<std::mutex> lk(m);
    const std::size_t expect = std::min<std::size_t>(kJobs, kN - step);
    cv.wait(lk, [&] { return waiting.size() == expect && completed.size() == step; });
    // The newest waiting job finishes first: completion order differs from start order.
    const std::size_t k = *std::max_element(waiting.begin(), waiting.end());
    released[k] = true;
    release_order.push_back(k);
    cv.notify_all();
    cv.wait(lk, [&] { return completed.size() == step + 1; });
  }
  runner.join();
  EXPECT_FALSE(cancelled);
  EXPECT_EQ(max_waiting, static_cast<std::size_t>(kJobs));
  EXPECT_EQ(completed, release_order);  // done() in order of completion
  EXPECT_NE(completed, started);
  std::vector<std::size_t> in_order(kN);
  for (std::size_t k = 0; k < kN; ++k) in_order[k] = k;
  EXPECT_EQ(started, in_order);  // started in order of k
  EXPECT_FALSE(overlapping_done);
  EXPECT_EQ(pool.finished(), kN);
  EXPECT_EQ(pool.running(), 0u);
}

// SIGINT while the pool runs: no job starts after it, the running child process is stopped
// (runChild with the pool's flag), run() says cancelled and the old SIGINT handler is back.
TEST(JobPool, StopsOnSigintAndStopsTheRunningChildren) {
  struct sigaction before {};
  sigaction(SIGINT, nullptr, &before);
  const std::string log = test::makeTempDir("job_pool") + "/child.log";
  constexpr std::size_t kN = 10;
  std::atomic<bool> raised{false}, started_after_signal{false};
  ChildResult child;
  JobPool pool(2);
  JobPool::Hooks h;
  h.start = [&](std::size_t) {
    started_after_signal = started_after_signal || raised;
    return true;
  };
  h.work = [&](std::size_t k) {
    if (k == 2) child = runChild({"/bin/sleep", "600"}, log, 600, pool.cancelFlag());
    if (k == 3) {
      ::raise(SIGINT);  // runs the handler in this thread before it returns
      raised = true;
    }
  };
  const bool cancelled = pool.run(kN, h);
  EXPECT_TRUE(cancelled);
  EXPECT_TRUE(pool.cancelled());
  EXPECT_FALSE(started_after_signal);
  EXPECT_LT(pool.started(), kN);
  EXPECT_TRUE(child.cancelled);
  EXPECT_FALSE(child.timed_out);
  struct sigaction after {};
  sigaction(SIGINT, nullptr, &after);
  EXPECT_EQ(after.sa_handler, before.sa_handler);
}

// Jobs after the failing one wait for the cancel, so at most one of them starts.
TEST(JobPool, AJobThatThrowsStopsThePoolAndRunRethrowsIt) {
  JobPool pool(2, false);
  JobPool::Hooks h;
  h.work = [&](std::size_t k) {
    if (k == 1) throw std::runtime_error("job 1 failed");
    while (k > 1 && !pool.cancelled()) std::this_thread::yield();
  };
  std::string what;
  try {
    pool.run(6, h);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_EQ(what, "job 1 failed");
  EXPECT_TRUE(pool.cancelled());
  EXPECT_LE(pool.started(), 3u);
}

}  // namespace
}  // namespace gpeio::tools::study
