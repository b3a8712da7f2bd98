#include "autotrans/runtime/qos.hpp"

namespace autotrans::runtime {

using namespace eprosima::fastdds::dds;

const char* to_string(QosProfile profile) {
  switch (profile) {
    case QosProfile::Sensor: return "sensor";
    case QosProfile::Setpoint: return "setpoint";
    case QosProfile::Command: return "command";
    case QosProfile::Latched: return "latched";
    case QosProfile::Status: return "status";
    case QosProfile::Lockstep: return "lockstep";
    case QosProfile::Clock: return "clock";
  }
  return "?";
}

std::optional<QosProfile> qos_from_string(const std::string& name) {
  for (auto profile : {QosProfile::Sensor, QosProfile::Setpoint, QosProfile::Command, QosProfile::Latched, QosProfile::Status,
                       QosProfile::Lockstep, QosProfile::Clock})
    if (name == to_string(profile)) return profile;
  return std::nullopt;
}

namespace {

struct Policy {
  bool reliable;
  bool transient_local;
  int writer_depth;
  int reader_depth;
};

Policy policy_of(QosProfile profile, bool lockstep) {
  Policy policy{};
  switch (profile) {
    case QosProfile::Sensor: policy = {false, false, 1, 1}; break;
    // Best effort for setpoints: a reliable reader delivers in order, so one lost
    // sample holds every newer one back until the writer's next heartbeat (100 ms)
    // brings its repair. With 5 % of data messages dropped that made INDI's commands
    // 52 ms old and tripped its 50 ms failsafe; with 20 % the vehicle crashed
    // (conformance_message_loss, 2026-12-21).
    case QosProfile::Setpoint: policy = {false, false, 1, 1}; break;
    case QosProfile::Command: policy = {true, false, 4, 4}; break;
    // Reader depth above 1: a late joiner receives the latest of every writer.
    case QosProfile::Latched: policy = {true, true, 1, 16}; break;
    case QosProfile::Status: policy = {true, false, 32, 32}; break;
    case QosProfile::Lockstep: policy = {true, false, 256, 256}; break;
    // Reliable, a lost tick would stop every participant's time until its repair (up
    // to a heartbeat period, 100 ms) and then release a burst of old ticks. Only a
    // lockstep run needs every tick, and gets them.
    case QosProfile::Clock:
      policy = lockstep ? Policy{true, false, 256, 256} : Policy{false, false, 1, 8};
      break;
  }
  // Lockstep: nothing may be lost, not even what was written before a reader
  // matched (the first steps run while discovery may still be completing).
  if (lockstep) policy.reliable = policy.transient_local = true;
  return policy;
}

bool data_sharing(QosProfile profile, bool lockstep, bool shared_memory) {
  return shared_memory && !lockstep && profile != QosProfile::Lockstep && profile != QosProfile::Clock;
}

}  // namespace

DataWriterQos writer_qos(QosProfile profile, bool lockstep, bool shared_memory) {
  const Policy policy = policy_of(profile, lockstep);
  DataWriterQos qos = DATAWRITER_QOS_DEFAULT;
  if (!data_sharing(profile, lockstep, shared_memory)) qos.data_sharing().off();
  qos.reliability().kind = policy.reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = policy.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = policy.writer_depth;
  // Samples of unbounded types (point clouds, maps) are sized per sample.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (policy.reliable) {
    // Heartbeats every 100 ms instead of 3 s: readers of other DDS implementations
    // acknowledge on heartbeats, and flush() waits for those acknowledgements.
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
    // Ignore negative acknowledgements for 1 ms after a send: the immediate ACKNACK
    // of a reader that already has the sample otherwise wakes the writer's event
    // thread on every write and roughly doubles the round trip (docs/benchmarks.md).
    // A genuine loss is still repaired, at most 1 ms later.
    qos.reliable_writer_qos().times.nackSupressionDuration = eprosima::fastrtps::Duration_t(0, 1000000);
  }
  return qos;
}

DataReaderQos reader_qos(QosProfile profile, bool lockstep, bool shared_memory) {
  const Policy policy = policy_of(profile, lockstep);
  DataReaderQos qos = DATAREADER_QOS_DEFAULT;
  if (!data_sharing(profile, lockstep, shared_memory)) qos.data_sharing().off();
  qos.reliability().kind = policy.reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = policy.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = policy.reader_depth;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}

}  // namespace autotrans::runtime
