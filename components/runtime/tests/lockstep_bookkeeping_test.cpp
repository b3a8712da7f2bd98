// The lockstep bookkeeping of a Node (docs/lockstep.md), with real DDS between two or
// three participants in this process: samples are counted per writer by the writer's
// RTPS sequence number, never by the sample's header; only what a clock named is
// visible; a new writer (a restarted process) starts from nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "autotrans/runtime/lockstep.hpp"
#include "autotrans/runtime/node.hpp"

namespace autotrans::runtime {
namespace {

// A domain of its own, so that tests running beside this one cannot interfere.
int private_domain() { return 100 + static_cast<int>(getpid() % 100); }

NodeOptions options(const std::string& name, bool lockstep) {
  NodeOptions o;
  o.name = name;
  o.domain_id = private_domain();
  o.clock = lockstep ? ClockSource::Sim : ClockSource::Wall;
  o.lockstep = lockstep;
  o.log_level = "off";
  return o;
}

msg::Goal goal_at(double x, uint64_t header_seq) {
  msg::Goal goal;
  goal.payload_position().x(x);
  goal.header().seq(header_seq);
  goal.header().stamp_ns(1);
  goal.header().frame_id("world");
  return goal;
}

template <class Predicate>
bool eventually(Predicate predicate) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < end) {
    if (predicate()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return predicate();
}

TEST(LockstepBookkeeping, CountsByWriterSequenceNotHeaderAndShowsOnlyWhatWasNamed) {
  Node reader_node(options("reader", true));
  auto goals = reader_node.subscribe<msg::Goal>("test/goal", QosProfile::Latched);
  Node writer_node(options("writer", true));
  auto writer = writer_node.publisher<msg::Goal>("test/goal", QosProfile::Latched);
  ASSERT_TRUE(writer->wait_for_matched(1, std::chrono::seconds(10)));
  const WriterKey key{"test/goal", writer->guid()};

  // A rejected sample (a coordinate beyond 10 km) whose header claims sequence 10^12:
  // it counts as delivered, as the writer's first sample, not as the 10^12th.
  ASSERT_TRUE(writer->publish_as_is(goal_at(5e4, 1000000000000ULL)));
  ASSERT_TRUE(eventually([&] { return goals->rejected() == 1; }));
  EXPECT_EQ(reader_node.unannounced().at(key), 1u);

  // A valid second sample: sequence 2, received, and invisible until a clock names it.
  msg::Goal second = goal_at(3.0, 0);
  ASSERT_TRUE(writer->publish(second));
  ASSERT_TRUE(eventually([&] { return goals->count() == 1; }));
  EXPECT_EQ(reader_node.unannounced().at(key), 2u);
  EXPECT_FALSE(goals->latest().has_value());
  // Named up to 1 only (the rejected one): still nothing to see.
  reader_node.note_announced({{key, 1}});
  reader_node.set_visible_announced(1);
  EXPECT_FALSE(goals->latest().has_value());
  reader_node.note_announced({{key, 2}});
  EXPECT_TRUE(reader_node.wait_announced(std::chrono::seconds(1)));
  reader_node.set_visible_announced(2);
  ASSERT_TRUE(goals->latest().has_value());
  EXPECT_EQ(goals->latest()->payload_position().x(), 3.0);
  EXPECT_TRUE(reader_node.unannounced().empty());

  // A restarted writer (another participant: a new GUID) starts again at 1. Before, its
  // sample 1 lay under the topic's cut of 2 and was visible at once; now it is another
  // writer's, and stays invisible until named.
  Node restarted_node(options("writer_again", true));
  auto restarted = restarted_node.publisher<msg::Goal>("test/goal", QosProfile::Latched);
  ASSERT_NE(restarted->guid(), writer->guid());
  ASSERT_TRUE(restarted->wait_for_matched(1, std::chrono::seconds(10)));
  msg::Goal third = goal_at(7.0, 0);
  ASSERT_TRUE(restarted->publish(third));
  EXPECT_EQ(third.header().seq(), 1u);
  ASSERT_TRUE(eventually([&] { return goals->count() == 2; }));
  EXPECT_EQ(goals->latest()->payload_position().x(), 3.0);
  const WriterKey restarted_key{"test/goal", restarted->guid()};
  EXPECT_EQ(reader_node.unannounced().at(restarted_key), 1u);
  // Named at a later step: the restarted writer's sample is the one named last.
  reader_node.note_announced({{restarted_key, 1}});
  reader_node.set_visible_announced(3);
  EXPECT_EQ(goals->latest()->payload_position().x(), 7.0);
}

TEST(LockstepBookkeeping, WaitGivesUpWhatNeverComes) {
  Node reader_node(options("reader", true));
  auto goals = reader_node.subscribe<msg::Goal>("test/goal2", QosProfile::Latched);
  WriterKey phantom{"test/goal2", {}};
  phantom.writer[0] = 42;
  reader_node.note_announced({{phantom, 5}});
  EXPECT_FALSE(reader_node.wait_announced(std::chrono::milliseconds(100)));
  // Given up: the next step does not wait for it again.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(reader_node.wait_announced(std::chrono::seconds(5)));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(LockstepBookkeeping, PublisherReportsTheRtpsSequenceOfEachWrite) {
  Node node(options("writer", true));
  auto writer = node.publisher<msg::Goal>("test/goal3", QosProfile::Latched);
  const WriterKey key{"test/goal3", writer->guid()};
  EXPECT_EQ(node.writers().at(key), 0u);
  for (int i = 0; i < 3; ++i) {
    msg::Goal goal = goal_at(1.0, 0);
    ASSERT_TRUE(writer->publish(goal));
  }
  // publish_as_is keeps the header's seq; the RTPS sequence still counts writes.
  ASSERT_TRUE(writer->publish_as_is(goal_at(1.0, 99)));
  EXPECT_EQ(writer->last_seq(), 99u);
  const SampleCounts published = node.take_published();
  EXPECT_EQ(published.at(key), 4u);
  EXPECT_EQ(node.writers().at(key), 4u);
  EXPECT_TRUE(node.take_published().empty());
}

// The master's start-up check: every member's own clock reader must be matched. Before,
// it compared the number of matched clock readers with the number of members, so a
// reader that was not a member's (an `autotrans topic echo clock`) let the first step go
// out to a member that could not hear it yet.
TEST(LockstepBookkeeping, StartsOnlyWhenEveryMembersOwnClockReaderMatched) {
  NodeOptions master_options = options("master", true);
  master_options.clock = ClockSource::Master;
  Node master_node(master_options);
  LockstepMaster master(master_node, std::chrono::milliseconds(1), true, {"uav0/member"}, std::chrono::seconds(1));

  // A member that announced itself but has no clock reader yet, and a bystander that
  // reads the clock without being a member.
  NodeOptions member_options = options("member", true);
  member_options.clock = ClockSource::Wall;  // lockstep QoS, no clock reader of its own
  Node member_node(member_options);
  auto announce = member_node.publisher<msg::LockstepAnnounce>("lockstep/announce", QosProfile::Latched);
  msg::LockstepAnnounce hello;
  hello.participant("uav0/member");
  hello.period_ns(1000000);
  ASSERT_TRUE(announce->wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(announce->publish(hello));
  NodeOptions bystander_options = options("bystander", false);
  bystander_options.clock = ClockSource::Sim;
  Node bystander(bystander_options);
  ASSERT_TRUE(eventually([&] { return master.participants().size() == 1; }));
  EXPECT_FALSE(master.wait_for_participants(std::chrono::milliseconds(1500)));

  // Its own clock reader: now the first step may go.
  SubscriptionOptions volatile_clock;
  volatile_clock.history = false;
  volatile_clock.tracked = false;
  auto clock = member_node.subscribe<msg::Clock>("clock", QosProfile::Clock, {}, volatile_clock);
  EXPECT_TRUE(master.wait_for_participants(std::chrono::seconds(10)));
}

}  // namespace
}  // namespace autotrans::runtime
