// The DDS-Security policy: config/security.yaml grants least privilege (the writers the
// issue names and no others), every pattern names a contract topic, the generated XML
// says what it should, and a bad policy file is refused with its line.
#include "security_policy.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "autotrans/runtime/contract.hpp"
#include "autotrans/runtime/params.hpp"

namespace autotrans::cli {
namespace {

const std::string kPolicy = AUTOTRANS_SOURCE_DIR "/config/security.yaml";

std::set<std::string> writers_of(const SecurityPolicy& policy, const std::string& topic) {
  std::set<std::string> writers;
  for (const auto& grant : policy.grants)
    for (const auto& pattern : grant.publish)
      if (topic_matches(pattern, topic)) writers.insert(grant.identity);
  return writers;
}

TEST(SecurityPolicy, OnlyTheNamedIdentityWritesEachCommand) {
  const SecurityPolicy policy = load_security_policy(kPolicy);
  using Set = std::set<std::string>;
  EXPECT_EQ(writers_of(policy, "uav0/motor_command"), Set{"indi"});
  EXPECT_EQ(writers_of(policy, "uav3/motor_command"), Set{"indi"});
  EXPECT_EQ(writers_of(policy, "uav0/rate_thrust_command"), Set{"nmpc"});
  EXPECT_EQ(writers_of(policy, "uav0/trajectory"), Set{"planner"});
  EXPECT_EQ(writers_of(policy, "uav0/goal"), Set{"operator"});
  EXPECT_EQ(writers_of(policy, "clock"), Set{"sim"});
  const SecurityGrant* observer = policy.find("observer");
  ASSERT_NE(observer, nullptr);
  EXPECT_TRUE(observer->publish.empty());
  // Every identity of the stack gets the runtime's topics, the observer none of them.
  EXPECT_EQ(writers_of(policy, "health").count("observer"), 0u);
  EXPECT_EQ(writers_of(policy, "health").size(), policy.grants.size() - 1);
}

TEST(SecurityPolicy, EveryPatternNamesAContractTopic) {
  const SecurityPolicy policy = load_security_policy(kPolicy);
  for (const auto& grant : policy.grants)
    for (const auto* list : {&grant.publish, &grant.subscribe})
      for (const auto& pattern : *list) {
        int matches = 0;
        for (const auto& topic : runtime::contract_topics())
          matches += topic_matches(pattern, runtime::topic_name(topic, "uav0"));
        EXPECT_GT(matches, 0) << grant.identity << ": '" << pattern << "' matches no contract topic";
      }
}

TEST(SecurityPolicy, PatternsMatchLikeFastDds) {
  EXPECT_TRUE(topic_matches("*/state", "uav0/state"));
  EXPECT_TRUE(topic_matches("*", "lockstep/ack"));  // '*' crosses '/'
  EXPECT_FALSE(topic_matches("*/state", "uav0/ground_truth"));
  EXPECT_FALSE(topic_matches("health", "uav0/health"));
}

TEST(SecurityPolicy, PermissionsNameTheSubjectTheTopicsAndDenyTheRest) {
  const SecurityPolicy policy = load_security_policy(kPolicy);
  const std::string xml = permissions_xml(policy, "indi", "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(xml.find("<subject_name>CN=indi,O=autotrans</subject_name>"), std::string::npos);
  EXPECT_NE(xml.find("<not_after>2027-01-01T00:00:00</not_after>"), std::string::npos);
  const auto publish = xml.find("<publish>"), subscribe = xml.find("<subscribe>");
  ASSERT_NE(publish, std::string::npos);
  ASSERT_NE(subscribe, std::string::npos);
  const auto motor = xml.find("<topic>*/motor_command</topic>");
  EXPECT_TRUE(motor > publish && motor < subscribe);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  // The observer's document has no publish block at all.
  const std::string observer = permissions_xml(policy, "observer", "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_EQ(observer.find("<publish>"), std::string::npos);
  EXPECT_NE(observer.find("<subscribe>"), std::string::npos);
  EXPECT_THROW(permissions_xml(policy, "nobody", "2026-01-01T00:00:00", "2027-01-01T00:00:00"), std::invalid_argument);
  const std::string governance = governance_xml(policy);
  EXPECT_NE(governance.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(governance.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(governance.find("<enable_write_access_control>true"), std::string::npos);
  EXPECT_NE(governance.find("<rtps_protection_kind>SIGN"), std::string::npos);
}

class BadPolicy : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    path_ = std::filesystem::temp_directory_path() / ("security_policy_test_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }
  // The line and field a refused policy is reported at.
  std::pair<int, std::string> refusal(const std::string& text) {
    try {
      load_security_policy(write(text));
    } catch (const runtime::ConfigError& error) {
      return {error.line(), error.key()};
    }
    return {-1, ""};
  }
  std::filesystem::path path_;
};

TEST_F(BadPolicy, IsRefusedWithLineAndField) {
  using Refusal = std::pair<int, std::string>;
  EXPECT_EQ(refusal("identities:\n  indi:\n    publish: [\"*/motor_command\"]\n    writes: [x]\n"),
            (Refusal{4, "identities.indi.writes"}));
  EXPECT_EQ(refusal("identities:\n  Bad Name:\n    publish: []\n"), (Refusal{2, "identities.Bad Name"}));
  EXPECT_EQ(refusal("identities:\n  indi:\n    publish: [\"a<b\"]\n"), (Refusal{3, "identities.indi.publish"}));
  EXPECT_EQ(refusal("domains: {min: 5, max: 2}\nidentities:\n  a: {publish: []}\n"), (Refusal{1, "domains"}));
  EXPECT_EQ(refusal("domain: {min: 0}\n"), (Refusal{1, "domain"}));
  EXPECT_EQ(refusal("identities: {}\n").second, "identities");
  EXPECT_EQ(refusal("identities:\n  a:\n    stack_runtime: maybe\n"), (Refusal{3, "identities.a.stack_runtime"}));
  EXPECT_EQ(refusal("protection: {data: SECRET}\nidentities:\n  a: {publish: []}\n"), (Refusal{1, "protection.data"}));
}

}  // namespace
}  // namespace autotrans::cli
