// Named QoS profiles: every topic of the contract uses one of these, so that any
// writer and reader of a topic match (docs/contract.md).
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <optional>
#include <string>

namespace autotrans::runtime {

enum class QosProfile {
  Sensor,    // best effort, keep last 1, volatile: the newest measurement is all that matters
  Setpoint,  // best effort, keep last 1, volatile: high-rate setpoints (rate and motor commands); the
             // next one supersedes a lost one, where a reliable repair would hold newer ones back
  Command,   // reliable, keep last 4, volatile: low-rate requests that must arrive
  Latched,   // reliable, transient local, keep last 1: plans and maps; a late joiner gets the latest
  Status,    // reliable, keep last 32, volatile: heartbeats and statuses of many writers
  Lockstep,  // reliable, keep last 256, volatile: step acknowledgements
  Clock,     // the simulated time: in lockstep as Lockstep; in real time best effort, keep last 1
             // (the next tick, 1 ms later, supersedes a lost one)
};

const char* to_string(QosProfile profile);
std::optional<QosProfile> qos_from_string(const std::string& name);

// In lockstep mode every profile is made reliable and transient local: a lost
// sample would stall a step.
//
// Data sharing (Fast DDS's delivery through a writer's shared-memory pool to readers
// of the same host, automatic for fixed-size types when both sides allow it) is on
// unless shared_memory is false (transport udp) or in lockstep, where a keep-last pool
// slot can be reused before a reader took its sample, which a reproducible run must
// never see (conformance_lockstep compares two runs bit for bit).
eprosima::fastdds::dds::DataWriterQos writer_qos(QosProfile profile, bool lockstep, bool shared_memory = true);
eprosima::fastdds::dds::DataReaderQos reader_qos(QosProfile profile, bool lockstep, bool shared_memory = true);

}  // namespace autotrans::runtime
