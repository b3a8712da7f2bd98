#include "autotrans/runtime/secure_links.hpp"

#include <gtest/gtest.h>

namespace autotrans::runtime {
namespace {

using namespace std::chrono_literals;

TEST(SecureLinks, OfABrokenPairExactlyOneRestartsAndNeverAFixedOne) {
  const RelinkRole roles[] = {RelinkRole::Fixed, RelinkRole::Bridge, RelinkRole::Restartable};
  const std::string a = "01.0f.7f.01.13.00.42.42.00.00.00.01", b = "01.0f.7f.01.13.00.91.b9.00.00.00.01";
  for (RelinkRole mine : roles)
    for (RelinkRole theirs : roles) {
      const bool me = restarts_for_link(mine, a, theirs, b);
      const bool them = restarts_for_link(theirs, b, mine, a);
      if (mine == RelinkRole::Fixed && theirs == RelinkRole::Fixed) {
        EXPECT_FALSE(me || them) << "two tools: neither can restart";
      } else {
        EXPECT_NE(me, them) << static_cast<int>(mine) << " vs " << static_cast<int>(theirs);
      }
      if (mine == RelinkRole::Fixed) {
        EXPECT_FALSE(me);
      }
    }
  // The bridge keeps running against a restartable peer; restarts for a tool.
  EXPECT_FALSE(restarts_for_link(RelinkRole::Bridge, b, RelinkRole::Restartable, a));
  EXPECT_TRUE(restarts_for_link(RelinkRole::Bridge, a, RelinkRole::Fixed, b));
  // Between equals the larger GUID prefix restarts.
  EXPECT_TRUE(restarts_for_link(RelinkRole::Restartable, b, RelinkRole::Restartable, a));
  EXPECT_FALSE(restarts_for_link(RelinkRole::Restartable, a, RelinkRole::Restartable, b));
}

TEST(SecureLinks, APeerIsUnlinkedOnlyWhenNeitherAuthorizedNorRefusedAfterTheTimeout) {
  PeerLinks links(nullptr);
  const auto t0 = PeerLinks::Clock::now();
  links.discovered("p1", "uav0/planner", "planner", RelinkRole::Restartable, t0);
  links.discovered("p2", "uav0/sim", "sim", RelinkRole::Bridge, t0);
  links.discovered("p3", "stranger", "", RelinkRole::Restartable, t0);
  links.discovered("p4", "uav0/nmpc", "nmpc", RelinkRole::Restartable, t0 + 3s);
  links.authenticated("p1", true);
  links.authenticated("p3", false);  // refused: another CA, say
  EXPECT_TRUE(links.unlinked(t0 + 3999ms, 4s).empty());
  const auto broken = links.unlinked(t0 + 4s, 4s);
  ASSERT_EQ(broken.size(), 1u);
  EXPECT_EQ(broken[0].name, "uav0/sim");
  EXPECT_EQ(broken[0].role, RelinkRole::Bridge);
  EXPECT_EQ(broken[0].identity, "sim");
  EXPECT_EQ(links.unlinked(t0 + 7s, 4s).size(), 2u);  // and p4, discovered later
  links.removed("p2");
  EXPECT_EQ(links.unlinked(t0 + 7s, 4s).size(), 1u);
}

TEST(SecureLinks, AnAuthorizationBeforeTheDiscoveryCallbackCounts) {
  PeerLinks links(nullptr);
  const auto t0 = PeerLinks::Clock::now();
  links.authenticated("p1", true);
  links.discovered("p1", "uav0/indi", "indi", RelinkRole::Restartable, t0);
  links.discovered("p1", "uav0/indi", "indi", RelinkRole::Restartable, t0 + 1s);  // a QoS change: still the first discovery
  EXPECT_TRUE(links.unlinked(t0 + 60s, 4s).empty());
}

}  // namespace
}  // namespace autotrans::runtime
