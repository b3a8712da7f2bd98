// Writes VehicleState samples straight through Fast DDS, bypassing the runtime's
// publish-side check: how a faulty foreign participant would send NaN. Used to
// prove that readers built on the runtime drop and count such samples.
//
// usage: raw_publisher TOPIC BAD_COUNT GOOD_COUNT [DOMAIN [PERIOD_MS]]
// PERIOD_MS (default 20) is the time between samples.
// The type follows the topic: `.../motor_command` carries MotorCommand (NaN rotor
// speed when bad), anything else VehicleState (NaN payload velocity when bad).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

#include <chrono>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>

#include "autotrans/runtime/qos.hpp"
#include "autotrans_reflect.hpp"

using namespace eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: raw_publisher TOPIC BAD_COUNT GOOD_COUNT [DOMAIN [PERIOD_MS]]\n");
    return 2;
  }
  const int bad = std::stoi(argv[2]), good = std::stoi(argv[3]);
  const int domain = argc > 4 ? std::stoi(argv[4]) : 0;
  const int period_ms = argc > 5 ? std::stoi(argv[5]) : 20;
  auto* participant = DomainParticipantFactory::get_instance()->create_participant(domain, PARTICIPANT_QOS_DEFAULT);
  const std::string topic_name = argv[1];
  const bool motor = topic_name.size() >= 13 && topic_name.compare(topic_name.size() - 13, 13, "motor_command") == 0;
  TypeSupport type(motor ? static_cast<eprosima::fastdds::dds::TopicDataType*>(new autotrans::msg::MotorCommandPubSubType())
                         : new autotrans::msg::VehicleStatePubSubType());
  type.register_type(participant);
  auto* topic = participant->create_topic(topic_name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  auto* publisher = participant->create_publisher(PUBLISHER_QOS_DEFAULT);
  // The Command profile, but without data sharing and keeping every sample until
  // it is acknowledged, so that every sample written reaches every reader matched
  // when it was written. The writer may see a reader before that reader has seen
  // the writer; a volatile data-sharing reader then starts at the pool's end and
  // a keep-last history may replace a sample nobody acknowledged yet. Either loses
  // the first samples, which the tests count exactly. Over RTPS the reader asks
  // for them again (they are relevant to it) once it has matched the writer.
  DataWriterQos qos = autotrans::runtime::writer_qos(autotrans::runtime::QosProfile::Command, false,
                                                     /*shared_memory=*/false);
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  auto* writer = publisher->create_datawriter(topic, qos);
  PublicationMatchedStatus status;
  for (int i = 0; i < 500 && (writer->get_publication_matched_status(status), status.current_count) < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (status.current_count < 1) {
    std::fprintf(stderr, "raw_publisher: no reader on %s\n", argv[1]);
    return 1;
  }
  uint64_t seq = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < bad + good; ++i) {
    if (motor) {
      autotrans::msg::MotorCommand command;
      command.header().seq(++seq);
      command.rotor_speeds({2000.0, i < bad ? nan : 2000.0, 2000.0, 2000.0});
      writer->write(&command);
    } else {
      autotrans::msg::VehicleState state;
      state.header().seq(++seq);
      state.quad_attitude().w(1.0);
      state.cable_direction().z(-1.0);
      state.quad_position().x(static_cast<double>(i));
      if (i < bad) state.payload_velocity().z(nan);
      writer->write(&state);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
  }
  const bool acknowledged =
      writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10.0)) == ReturnCode_t::RETCODE_OK;
  participant->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant);
  if (!acknowledged) {
    std::fprintf(stderr, "raw_publisher: not every reader on %s acknowledged the %d samples within 10 s\n", argv[1],
                 bad + good);
    return 1;
  }
  return 0;
}
