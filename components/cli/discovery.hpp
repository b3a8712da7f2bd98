// What the tools learn from DDS discovery: every writer and reader on the domain, with
// its topic, type, participant and the QoS that decides whether a writer can reach a
// reader (reliability, durability).
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace autotrans::cli {

struct Endpoint {
  std::string guid;         // "prefix|entity", as Fast DDS prints it
  std::string participant;  // its participant's name ("uav0/nmpc"), or its GUID prefix until known
  bool reliable = false;
  int durability = 0;       // 0 volatile, 1 transient local, 2 transient, 3 persistent (DDS order)
};

struct TopicEndpoints {
  std::string type;
  std::map<std::string, Endpoint> writers, readers;  // by GUID
};

// A writer and a reader of one topic whose QoS cannot match: nothing flows between them.
struct QosConflict {
  std::string topic;
  Endpoint writer, reader;
  std::string policy;  // "reliability" or "durability"
};

class DiscoveryListener : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  // Topic -> its endpoints now, with participant names filled in where known.
  std::map<std::string, TopicEndpoints> snapshot();

 private:
  std::mutex mutex_;
  std::map<std::string, TopicEndpoints> topics_;
  std::map<std::string, std::string> participant_names_;  // GUID prefix -> name
};

// Every writer/reader pair of a topic whose reliability or durability cannot match
// (a best-effort writer and a reliable reader; a writer less durable than its reader).
// Endpoints of the participant named `ignore` are left out.
std::vector<QosConflict> qos_conflicts(const std::map<std::string, TopicEndpoints>& topics,
                                       const std::string& ignore = "");
std::string describe(const Endpoint& endpoint);  // "uav0/nmpc (reliable, transient local)"

}  // namespace autotrans::cli
