#include "discovery.hpp"

#include <sstream>

namespace autotrans::cli {

namespace {

template <class T>
std::string text(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

const char* durability_name(int kind) {
  switch (kind) {
    case 0: return "volatile";
    case 1: return "transient local";
    case 2: return "transient";
    default: return "persistent";
  }
}

}  // namespace

void DiscoveryListener::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                 eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  participant_names_[text(info.info.m_guid.guidPrefix)] = info.info.m_participantName.to_string();
}

namespace {

// Writers and readers alike: the endpoint of `proxy` (WriterProxyData, ReaderProxyData)
// is added to or removed from `endpoints`.
template <class Proxy>
void record(TopicEndpoints& topic, std::map<std::string, Endpoint>& endpoints, const Proxy& proxy, bool present) {
  topic.type = proxy.typeName().to_string();
  const std::string guid = text(proxy.guid());
  if (!present) {
    endpoints.erase(guid);
    return;
  }
  Endpoint& endpoint = endpoints[guid];
  endpoint.guid = guid;
  endpoint.participant = text(proxy.guid().guidPrefix);
  endpoint.reliable = proxy.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  endpoint.durability = static_cast<int>(proxy.m_qos.m_durability.kind);
}

}  // namespace

void DiscoveryListener::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                               eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Info = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
  std::lock_guard<std::mutex> lock(mutex_);
  TopicEndpoints& topic = topics_[info.info.topicName().to_string()];
  record(topic, topic.writers, info.info, info.status == Info::DISCOVERED_WRITER || info.status == Info::CHANGED_QOS_WRITER);
}

void DiscoveryListener::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) {
  using Info = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
  std::lock_guard<std::mutex> lock(mutex_);
  TopicEndpoints& topic = topics_[info.info.topicName().to_string()];
  record(topic, topic.readers, info.info, info.status == Info::DISCOVERED_READER || info.status == Info::CHANGED_QOS_READER);
}

std::map<std::string, TopicEndpoints> DiscoveryListener::snapshot() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, TopicEndpoints> topics = topics_;
  for (auto& [name, topic] : topics)
    for (auto* endpoints : {&topic.writers, &topic.readers})
      for (auto& [guid, endpoint] : *endpoints)
        if (auto it = participant_names_.find(endpoint.participant); it != participant_names_.end())
          endpoint.participant = it->second;
  return topics;
}

std::vector<QosConflict> qos_conflicts(const std::map<std::string, TopicEndpoints>& topics, const std::string& ignore) {
  std::vector<QosConflict> conflicts;
  for (const auto& [name, topic] : topics)
    for (const auto& [writer_guid, writer] : topic.writers)
      for (const auto& [reader_guid, reader] : topic.readers) {
        if (!ignore.empty() && (writer.participant == ignore || reader.participant == ignore)) continue;
        // DDS request/offered: a reader asking for more than the writer offers gets nothing.
        if (reader.reliable && !writer.reliable) conflicts.push_back({name, writer, reader, "reliability"});
        else if (reader.durability > writer.durability) conflicts.push_back({name, writer, reader, "durability"});
      }
  return conflicts;
}

std::string describe(const Endpoint& endpoint) {
  return endpoint.participant + " (" + (endpoint.reliable ? "reliable" : "best effort") + ", " +
         durability_name(endpoint.durability) + ")";
}

}  // namespace autotrans::cli
