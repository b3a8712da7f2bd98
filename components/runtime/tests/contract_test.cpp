#include "autotrans/runtime/contract.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

using namespace autotrans::runtime;

TEST(Contract, EveryTopicHasAMessageType) {
  std::set<std::string> suffixes;
  for (const auto& topic : contract_topics()) {
    EXPECT_TRUE(with_message_type(topic.type, [](auto) {})) << topic.suffix << ": " << topic.type;
    EXPECT_TRUE(suffixes.insert(topic.suffix).second) << "duplicate " << topic.suffix;
  }
  EXPECT_FALSE(with_message_type("NoSuchType", [](auto) {}));
}

TEST(Contract, FindTopicByFullNameOrSuffix) {
  std::string vehicle;
  ASSERT_NE(find_topic("uav3/motor_command", "uav0", &vehicle), nullptr);
  EXPECT_EQ(vehicle, "uav3");
  ASSERT_NE(find_topic("state", "uav0", &vehicle), nullptr);
  EXPECT_EQ(vehicle, "uav0");
  EXPECT_EQ(find_topic("health", "uav0", &vehicle)->type, "Heartbeat");
  EXPECT_EQ(find_topic("uav0/health", "uav0", &vehicle), nullptr);  // health is domain-wide
  EXPECT_EQ(find_topic("uav0/stat", "uav0", &vehicle), nullptr);
  EXPECT_EQ(find_topic("a/b/state", "uav0", &vehicle), nullptr);
}

TEST(Contract, DocsTableIsTheContract) {
  std::ifstream file(std::string(AUTOTRANS_SOURCE_DIR) + "/docs/contract.md");
  ASSERT_TRUE(file) << "docs/contract.md missing";
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find(contract_markdown()), std::string::npos)
      << "docs/contract.md does not contain the table that `autotrans topic list --contract --markdown` prints:\n"
      << contract_markdown();
}
