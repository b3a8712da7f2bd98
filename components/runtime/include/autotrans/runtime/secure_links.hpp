// DDS-Security links between participants, and what to do about one that never comes
// up (docs/security.md, "Links that never authenticate").
//
// Fast DDS 2.9.1 leaves some PKI-DH handshakes of a busy start unfinished, with no
// retry: both participants have discovered each other, neither ever authorizes the
// other, and nothing flows between them for the rest of their lives (measured: 1 to 3
// such pairs among the 9 participants of a secured mission in about 1 start in 4). The
// public API cannot restart a handshake, but a participant that starts again (a new
// GUID) handshakes afresh. So each participant watches its links (PeerLinks), and of a
// pair whose link has not come up after a timeout, one side ends with kRelinkExitCode
// and its launcher starts it again at once. Both sides decide alike which one
// (restarts_for_link), without talking: the link between them is what is broken.
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace autotrans::runtime {

// The exit code of a participant that ends so that it can start again with a new link
// (EX_TEMPFAIL): its launcher restarts it at once, whatever its respawn policy.
constexpr int kRelinkExitCode = 75;

// How readily a participant restarts to heal a link, announced to the others as the
// participant property kRelinkProperty. Of a broken pair, the one more ready to
// restart does; between equals, the one with the larger GUID prefix.
enum class RelinkRole : int {
  Fixed = 0,        // nobody would start it again (a tool, a launcher, a mission runner)
  Bridge = 1,       // the simulator or hardware bridge: restarts only for a Fixed peer
  Restartable = 2,  // any other participant its launcher supervises
};
inline constexpr const char* kRelinkProperty = "autotrans.relink_role";
// The identity a participant runs as, announced beside its role: which permissions say
// what flows between it and us (docs/security.md).
inline constexpr const char* kIdentityProperty = "autotrans.identity";

// Whether the participant (role, GUID prefix as text) restarts for a broken link to
// `peer`. Never a Fixed one; otherwise the larger role, then the larger prefix.
bool restarts_for_link(RelinkRole role, const std::string& prefix, RelinkRole peer_role,
                       const std::string& peer_prefix);

// The participant listener of a secured node: which remote participants it discovered
// and which of them it authorized, by GUID prefix. Every other callback goes on to
// `inner` (a tool's own listener, may be null).
class PeerLinks : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using Clock = std::chrono::steady_clock;
  struct Peer {
    std::string prefix;  // GUID prefix, "01.0f.…"
    std::string name;    // participant name ("uav0/planner")
    std::string identity;  // as announced ("planner"); empty if not
    RelinkRole role = RelinkRole::Fixed;  // what it announced; Fixed if nothing (not ours)
    Clock::time_point discovered_at{};
    Clock::time_point authorized_at{};
    bool authorized = false;
    bool refused = false;  // authentication failed: a stranger, not a broken link
  };

  explicit PeerLinks(eprosima::fastdds::dds::DomainParticipantListener* inner) : inner_(inner) {}

  // Ours (announcing a role) and discovered at least `timeout` before `now`, yet
  // neither authorized nor refused.
  std::vector<Peer> unlinked(Clock::time_point now, std::chrono::nanoseconds timeout) const;
  // Authorized peers so far, and the longest any took from discovery to authorization.
  std::pair<size_t, std::chrono::nanoseconds> authorized() const;

  // Bookkeeping (the callbacks call these; public for tests).
  void discovered(const std::string& prefix, const std::string& name, const std::string& identity, RelinkRole role,
                  Clock::time_point now);
  void removed(const std::string& prefix);
  void authenticated(const std::string& prefix, bool authorized);

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  eprosima::fastdds::dds::DomainParticipantListener* inner_;
  mutable std::mutex mutex_;
  std::map<std::string, Peer> peers_;
  // Authorizations that came before the discovery callback of the same participant.
  std::map<std::string, bool> early_;
};

}  // namespace autotrans::runtime
