// The runtime's threads at work together, for ThreadSanitizer (scripts/test-tsan; also
// a plain unit test): Fast DDS's receive threads running subscription callbacks while
// the main loop reads latest() and SampleQueue::take(), the heartbeat thread publishing
// state changes and the watchdog's verdict while the main loop sets them, stop() from
// another thread, close() while samples arrive, and a lockstep master stepping a member
// whose spin() runs on a thread of its own. Every participant is in this process, on a
// domain of its own. The assertions are the functional minimum; the point is that TSan
// sees every one of these interleavings.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "autotrans/runtime/lockstep.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/sample_queue.hpp"
#include "autotrans/runtime/shutdown.hpp"

namespace autotrans::runtime {
namespace {

using namespace std::chrono_literals;

int private_domain() { return 150 + static_cast<int>(getpid() % 50); }

NodeOptions options(const std::string& name, ClockSource clock = ClockSource::Wall, bool lockstep = false) {
  NodeOptions o;
  o.name = name;
  o.domain_id = private_domain();
  o.clock = clock;
  o.lockstep = lockstep;
  o.log_level = "off";
  return o;
}

msg::Goal goal_at(double x) {
  msg::Goal goal;
  goal.payload_position().x(x);
  goal.payload_position().z(1.0);
  return goal;
}

template <class Predicate>
bool eventually(Predicate predicate, std::chrono::nanoseconds timeout = 20s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (predicate()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return predicate();
}

// A writer on a thread of its own, a reader whose callback (receive thread) and main
// thread (latest, count, take) share the subscription's state, then close() while the
// writer goes on.
TEST(RuntimeThreads, CallbacksWriteWhileTheMainThreadReads) {
  Node reader_node(options("reader"));
  std::atomic<int> in_callback{0};
  double last_seen = 0.0;  // callback only
  auto goals = reader_node.subscribe<msg::Goal>("tsan/goal", QosProfile::Setpoint, [&](const msg::Goal& goal) {
    last_seen = goal.payload_position().x();
    in_callback++;
  });
  SampleQueue<msg::Goal> queued(reader_node, "tsan/goal", QosProfile::Setpoint, 64);

  Node writer_node(options("writer"));
  auto writer = writer_node.publisher<msg::Goal>("tsan/goal", QosProfile::Setpoint);
  ASSERT_TRUE(writer->wait_for_matched(2, 20s));
  std::atomic<bool> writing{true};
  std::thread producer([&] {
    for (int i = 1; writing.load(); ++i) {
      msg::Goal goal = goal_at(i % 1000 + 1);
      writer->publish(goal);
      std::this_thread::sleep_for(200us);
    }
  });

  size_t taken = 0;
  ASSERT_TRUE(eventually([&] {
    if (auto latest = goals->latest()) {
      EXPECT_GT(latest->payload_position().x(), 0.0);
    }
    taken += queued.take().size();
    return goals->count() >= 200 && taken >= 100;
  }));
  EXPECT_GT(in_callback.load(), 0);
  goals->close();
  const int after_close = in_callback.load();
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(in_callback.load(), after_close);
  EXPECT_GT(last_seen, 0.0);  // read after close(): no callback runs any more
  writing = false;
  producer.join();
}

// The heartbeat thread publishes what the main loop sets (state changes at once, the
// detail with the next heartbeat) and, while a task blocks, the watchdog's degraded
// state; another thread stops the loop. A second node reads the heartbeats.
TEST(RuntimeThreads, HeartbeatAndWatchdogBesideTheMainLoop) {
  Node observer(options("observer"));
  std::mutex mutex;
  std::vector<std::pair<msg::ParticipantState, std::string>> seen;
  auto health = observer.subscribe<msg::Heartbeat>("health", QosProfile::Status, [&](const msg::Heartbeat& heartbeat) {
    if (heartbeat.participant() != "looping") return;
    std::lock_guard<std::mutex> lock(mutex);
    seen.emplace_back(heartbeat.state(), heartbeat.detail());
  });

  NodeOptions looping_options = options("looping");
  looping_options.heartbeat_period_s = 0.05;
  looping_options.watchdog_s = 0.2;
  Node looping(looping_options);
  auto output = looping.publisher<msg::Goal>("tsan/looping", QosProfile::Setpoint);
  int ticks = 0;
  looping.every(5ms, [&] {
    ++ticks;
    looping.set_state(ticks % 20 < 10 ? msg::PARTICIPANT_RUNNING : msg::PARTICIPANT_DEGRADED,
                      "tick " + std::to_string(ticks));
    msg::Goal goal = goal_at(ticks);
    output->publish(goal);
    if (ticks == 40) std::this_thread::sleep_for(600ms);  // the watchdog's turn
  });
  std::thread stopper([&] {
    std::this_thread::sleep_for(2s);
    looping.stop();
  });
  looping.spin();
  stopper.join();
  EXPECT_GT(ticks, 40);
  EXPECT_GT(looping.counters().published.load(), 40u);

  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> lock(mutex);
    bool stalled = false, degraded = false, running = false;
    for (const auto& [state, detail] : seen) {
      stalled = stalled || detail.find("main loop stalled") != std::string::npos;
      degraded = degraded || state == msg::PARTICIPANT_DEGRADED;
      running = running || state == msg::PARTICIPANT_RUNNING;
    }
    return stalled && degraded && running;
  }));
}

// Lockstep in one process: the master steps on this thread while the member's spin()
// runs on another (clock samples queued by the member's receive thread, acknowledgements
// and announcements handled on the master's), and each reads the other's samples.
TEST(RuntimeThreads, LockstepMasterAndMemberOnTheirOwnThreads) {
  Node master_node(options("master", ClockSource::Master, true));
  LockstepMaster master(master_node, 1ms, true, {"uav0/member"}, 10s);
  auto commands = master_node.subscribe<msg::Goal>("tsan/command", QosProfile::Setpoint);
  auto states = master_node.publisher<msg::Goal>("tsan/state", QosProfile::Setpoint);

  Node member(options("member", ClockSource::Sim, true));
  auto state_in = member.subscribe<msg::Goal>("tsan/state", QosProfile::Setpoint);
  auto command_out = member.publisher<msg::Goal>("tsan/command", QosProfile::Setpoint);
  int answered = 0;
  member.every(2ms, [&] {
    // Answers the newest state it may see with its double.
    const auto state = state_in->latest();
    msg::Goal command = goal_at(state ? 2.0 * state->payload_position().x() : 0.0);
    command_out->publish(command);
    ++answered;
  });
  std::thread member_thread([&] { member.spin(); });

  ASSERT_TRUE(master.wait_for_participants(20s));
  int complete = 0;
  for (uint64_t k = 1; k <= 400; ++k) {
    msg::Goal state = goal_at(static_cast<double>(k));
    states->publish(state);
    if (master.step(k).complete) ++complete;
  }
  // The member's answer at the last step (400, one it is due at) doubles that step's
  // state, which the clock named; the master sees the answer once step() returned.
  const auto last = commands->latest();
  member.stop();
  member_thread.join();
  EXPECT_EQ(complete, 400);
  EXPECT_EQ(answered, 200);
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->payload_position().x(), 2.0 * 400.0);
  EXPECT_EQ(master.reproducibility(), "reproducible");
}

// A node destroyed while a peer keeps writing to it: its listeners must be quiet before
// its members go (~Node deletes the readers first).
TEST(RuntimeThreads, NodeGoesWhileSamplesArrive) {
  Node writer_node(options("steady_writer"));
  auto writer = writer_node.publisher<msg::Goal>("tsan/steady", QosProfile::Setpoint);
  std::atomic<bool> writing{true};
  std::thread producer([&] {
    for (int i = 1; writing.load(); ++i) {
      msg::Goal goal = goal_at(i % 1000 + 1);
      writer->publish(goal);
      std::this_thread::sleep_for(200us);
    }
  });
  for (int round = 0; round < 3; ++round) {
    Node reader_node(options("short_lived_" + std::to_string(round)));
    SampleQueue<msg::Goal> queued(reader_node, "tsan/steady", QosProfile::Setpoint, 16);
    auto latest = reader_node.subscribe<msg::Goal>("tsan/steady", QosProfile::Setpoint);
    ASSERT_TRUE(eventually([&] { return latest->count() > 20; }));
    EXPECT_FALSE(queued.take().empty());
  }
  writing = false;
  producer.join();
}

// Several nodes in one process (autotrans doctor's pair, these tests): each node made
// its logger spdlog's default and dropped it when destroyed, so the first node to go
// that was made last left the process without a default logger, and the next message
// from any other node (here a dropped sample's warning, from a receive thread) crashed
// on it; making a node replaced the default, and freed the previous one, under the
// threads of the nodes still logging through it (TSan: a use after free). Now the
// process has one default logger while any node lives (tests/tsan/README.md).
TEST(RuntimeThreads, ANodeStillLogsAfterAnotherNodeOfTheProcessWentAway) {
  Node writer_node(options("early_writer"));
  auto writer = writer_node.publisher<msg::Goal>("tsan/logged", QosProfile::Command);
  Node reader_node(options("logging_reader"));
  auto goals = reader_node.subscribe<msg::Goal>("tsan/logged", QosProfile::Command);
  { Node passing(options("passing")); }
  ASSERT_TRUE(writer->wait_for_matched(1, 20s));
  ASSERT_TRUE(writer->publish_as_is(goal_at(5e4)));  // beyond 10 km: dropped, and said
  EXPECT_TRUE(eventually([&] { return goals->rejected() == 1; }));
  // A node of a name used before in the process (its logger's name is free again).
  { Node again(options("passing")); }
}

// SIGTERM to a process with a spinning node (its heartbeat thread, Fast DDS's threads):
// the handler may run on any thread; the loop sees the request and ends. In a child
// (the request is for the whole process), started afresh: "threadsafe" death tests
// exec the binary again instead of forking a process that has threads.
TEST(RuntimeThreadsDeathTest, ASignalOnAnyThreadEndsTheLoop) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        int ticks = 0;
        {
          Node node(options("signalled"));
          node.every(5ms, [&] { ++ticks; });
          std::thread signaller([] {
            std::this_thread::sleep_for(300ms);
            kill(getpid(), SIGTERM);
          });
          node.spin();
          signaller.join();
        }
        // Only with the node gone: exit() destroys Fast DDS's factory and spdlog's
        // registry, which a live node's heartbeat thread still uses (TSan's first report
        // here was that use after free, in this test as first written).
        std::exit(shutdown_requested() && shutdown_signals() == 1 && ticks > 0 ? 0 : 1);
      },
      testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace autotrans::runtime
