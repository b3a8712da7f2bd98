// The planner's goal memory: what is written is read back exactly, only while young
// enough, and a damaged or absent file gives no goal with the reason.
#include "autotrans/planner/goal_memory.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace autotrans::planner {
namespace {

TEST(GoalMemory, RoundTripIsExactAndAgeLimited) {
  const std::string path = ::testing::TempDir() + "/goal_memory_roundtrip";
  RememberedGoal goal;
  goal.stamp_ns = 1234567890123;
  goal.seq = 7;
  goal.payload = Eigen::Vector3d(1.0 / 3.0, -2.5, 1.2);
  goal.yaw = 0.1;
  goal.accepted_unix_ns = 1'000'000'000'000;
  remember_goal(path, goal);
  std::string why;
  const auto back = recall_goal(path, 60.0, goal.accepted_unix_ns + 59'000'000'000, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->payload, goal.payload);
  EXPECT_EQ(back->yaw, goal.yaw);
  EXPECT_EQ(back->stamp_ns, goal.stamp_ns);
  EXPECT_EQ(back->seq, goal.seq);
  EXPECT_FALSE(recall_goal(path, 60.0, goal.accepted_unix_ns + 61'000'000'000, &why));
  EXPECT_NE(why.find("61.0 s old"), std::string::npos) << why;
  forget_goal(path);
  EXPECT_FALSE(recall_goal(path, 60.0, goal.accepted_unix_ns, &why));
  EXPECT_EQ(why, "none");
}

TEST(GoalMemory, DamagedFileIsNoGoal) {
  const std::string path = ::testing::TempDir() + "/goal_memory_damaged";
  std::ofstream(path) << "autotrans-goal/1 1 2 nan 0 1 0 5\n";
  std::string why;
  EXPECT_FALSE(recall_goal(path, 60.0, 5, &why));
  EXPECT_NE(why.find("not a goal file"), std::string::npos);
  std::ofstream(path) << "something else entirely\n";
  EXPECT_FALSE(recall_goal(path, 60.0, 5, &why));
  forget_goal(path);
}

}  // namespace
}  // namespace autotrans::planner
