// Conformance helper: writes one Goal with a NaN x straight through Fast DDS (latched
// QoS), bypassing the runtime's publish-side refusal, as a faulty foreign participant
// would. The planner must drop it, count it and keep its trajectory.
//
// usage: planner_nan_goal [VEHICLE] [DOMAIN]
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>

#include "autotrans/runtime/qos.hpp"
#include "autotrans_reflect.hpp"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  const std::string vehicle = argc > 1 ? argv[1] : "uav0";
  const int domain = argc > 2 ? std::stoi(argv[2]) : 0;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  auto* participant = factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT);
  fdds::TypeSupport type(new autotrans::msg::GoalPubSubType());
  type.register_type(participant);
  auto* topic = participant->create_topic(vehicle + "/goal", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* writer = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)
                     ->create_datawriter(topic, autotrans::runtime::writer_qos(autotrans::runtime::QosProfile::Latched, false));
  fdds::PublicationMatchedStatus matched;
  for (int i = 0; i < 500 && (writer->get_publication_matched_status(matched), matched.current_count) < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (matched.current_count < 1) {
    std::fprintf(stderr, "planner_nan_goal: no reader on %s/goal\n", vehicle.c_str());
    return 1;
  }
  autotrans::msg::Goal goal;
  goal.header().seq(1);
  goal.header().stamp_ns(1);
  goal.header().frame_id("world");
  goal.payload_position().x(std::numeric_limits<double>::quiet_NaN());
  goal.payload_position().z(1.0);
  writer->write(&goal);
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2.0));
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}
