// ParallelFor: every index runs exactly once, the helpers really take indices, they wake
// up after sleeping, and bad arguments are refused.
#include "autotrans/optim/parallel_for.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace autotrans::optim {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnceForEveryCount) {
  ParallelFor team(2);
  ASSERT_EQ(team.threads(), 2);
  std::array<std::atomic<int>, 64> calls{};
  for (int round = 0; round < 2000; ++round) {
    const int count = round % 64;
    for (auto& c : calls) c.store(0);
    auto body = [&](int i) { calls[static_cast<std::size_t>(i)].fetch_add(1); };
    team.run(count, body);
    for (int i = 0; i < 64; ++i) {
      ASSERT_EQ(calls[static_cast<std::size_t>(i)].load(), i < count ? 1 : 0) << "round " << round << " index " << i;
    }
  }
}

// Whoever takes index 0 waits until index 1 has started, so the run can only finish if a
// second thread takes index 1. With one thread this would wait out the timeout and fail.
TEST(ParallelFor, TheHelperTakesIndicesWhileTheCallerIsBusy) {
  ParallelFor team(2);
  for (int round = 0; round < 20; ++round) {
    std::atomic<bool> second_started{false};
    std::atomic<bool> timed_out{false};
    std::array<std::thread::id, 2> runner{};
    auto body = [&](int i) {
      runner[static_cast<std::size_t>(i)] = std::this_thread::get_id();
      if (i == 1) {
        second_started.store(true);
        return;
      }
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (!second_started.load()) {
        if (std::chrono::steady_clock::now() > deadline) {
          timed_out.store(true);
          return;
        }
        std::this_thread::yield();
      }
    };
    team.run(2, body);
    ASSERT_FALSE(timed_out.load()) << "round " << round;
    EXPECT_NE(runner[0], runner[1]) << "round " << round;
  }
}

TEST(ParallelFor, HelpersThatWentToSleepWakeUpForTheNextRun) {
  ParallelFor team(3, /*spin_microseconds=*/0.0);
  EXPECT_EQ(team.threads(), 3);
  for (int round = 0; round < 20; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the helpers are asleep now
    std::vector<int> out(40, -1);
    auto body = [&](int i) { out[static_cast<std::size_t>(i)] = i * i; };
    team.run(40, body);
    for (int i = 0; i < 40; ++i) ASSERT_EQ(out[static_cast<std::size_t>(i)], i * i);
  }
}

TEST(ParallelFor, OneThreadRunsInOrderOnTheCaller) {
  ParallelFor team(1);
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  bool elsewhere = false;
  auto body = [&](int i) {
    order.push_back(i);
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
  };
  team.run(5, body);
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_FALSE(elsewhere);
}

TEST(ParallelFor, RefusesBadArguments) {
  EXPECT_THROW(ParallelFor(0), std::invalid_argument);
  EXPECT_THROW(ParallelFor(2, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::optim
