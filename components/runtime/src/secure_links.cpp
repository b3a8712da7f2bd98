#include "autotrans/runtime/secure_links.hpp"

#include <algorithm>
#include <optional>
#include <sstream>

namespace autotrans::runtime {

bool restarts_for_link(RelinkRole role, const std::string& prefix, RelinkRole peer_role,
                       const std::string& peer_prefix) {
  if (role == RelinkRole::Fixed) return false;
  if (role != peer_role) return static_cast<int>(role) > static_cast<int>(peer_role);
  return prefix > peer_prefix;
}

std::vector<PeerLinks::Peer> PeerLinks::unlinked(Clock::time_point now, std::chrono::nanoseconds timeout) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Peer> result;
  for (const auto& [prefix, peer] : peers_)
    if (!peer.authorized && !peer.refused && now - peer.discovered_at >= timeout) result.push_back(peer);
  return result;
}

std::pair<size_t, std::chrono::nanoseconds> PeerLinks::authorized() const {
  std::lock_guard<std::mutex> lock(mutex_);
  size_t count = 0;
  std::chrono::nanoseconds slowest{0};
  for (const auto& [prefix, peer] : peers_)
    if (peer.authorized) {
      ++count;
      slowest = std::max(slowest, std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      peer.authorized_at - peer.discovered_at));
    }
  return {count, slowest};
}

void PeerLinks::discovered(const std::string& prefix, const std::string& name, const std::string& identity,
                           RelinkRole role, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, inserted] = peers_.try_emplace(prefix);
  Peer& peer = it->second;
  if (inserted) {
    peer.prefix = prefix;
    peer.discovered_at = now;
    if (auto early = early_.find(prefix); early != early_.end()) {
      (early->second ? peer.authorized : peer.refused) = true;
      peer.authorized_at = now;
      early_.erase(early);
    }
  }
  peer.name = name;
  peer.identity = identity;
  peer.role = role;
}

void PeerLinks::removed(const std::string& prefix) {
  std::lock_guard<std::mutex> lock(mutex_);
  peers_.erase(prefix);
  early_.erase(prefix);
}

void PeerLinks::authenticated(const std::string& prefix, bool authorized) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = peers_.find(prefix);
  if (it == peers_.end()) {
    early_[prefix] = authorized;
    return;
  }
  (authorized ? it->second.authorized : it->second.refused) = true;
  if (authorized) it->second.authorized_at = Clock::now();
}

namespace {

std::string prefix_text(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

}  // namespace

void PeerLinks::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                         eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  const std::string prefix = prefix_text(info.info.m_guid.guidPrefix);
  if (info.status == Info::DISCOVERED_PARTICIPANT || info.status == Info::CHANGED_QOS_PARTICIPANT) {
    // Only a participant that announces a relink role is one of ours; any other one
    // (a stranger, a tool of another stack) is never a reason to restart.
    std::optional<RelinkRole> role;
    std::string identity;
    for (auto property : info.info.m_properties) {
      if (property.first() == kIdentityProperty) identity = property.second();
      if (property.first() == kRelinkProperty) {
        const std::string value = property.second();
        if (value == "0") role = RelinkRole::Fixed;
        else if (value == "1") role = RelinkRole::Bridge;
        else if (value == "2") role = RelinkRole::Restartable;
      }
    }
    if (role) discovered(prefix, info.info.m_participantName.to_string(), identity, *role, Clock::now());
  } else {
    removed(prefix);
  }
  if (inner_) inner_->on_participant_discovery(participant, std::move(info));
}

void PeerLinks::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                            eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  authenticated(prefix_text(info.guid.guidPrefix),
                info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT);
  if (inner_) inner_->onParticipantAuthentication(participant, std::move(info));
}

void PeerLinks::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                        eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) {
  if (inner_) inner_->on_subscriber_discovery(participant, std::move(info));
}

void PeerLinks::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                       eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  if (inner_) inner_->on_publisher_discovery(participant, std::move(info));
}

}  // namespace autotrans::runtime
