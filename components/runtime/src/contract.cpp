#include "autotrans/runtime/contract.hpp"

#include <sstream>

namespace autotrans::runtime {

const std::vector<TopicInfo>& contract_topics() {
  static const std::vector<TopicInfo> topics = {
      {"state", "VehicleState", QosProfile::Sensor, true, "100-500 Hz", "state estimator",
       "planner, nmpc, estimator"},
      {"mocap", "MotionCapture", QosProfile::Sensor, true, "100-300 Hz", "motion capture; simulator bridge",
       "state estimator"},
      {"ground_truth", "VehicleState", QosProfile::Sensor, true, "sim step rate",
       "simulator bridge only", "logging, benchmarks (never the control stack)"},
      {"imu", "ImuSample", QosProfile::Sensor, true, ">= 400 Hz", "flight controller; simulator bridge",
       "indi, state estimator, estimator"},
      {"cable_imu", "ImuSample", QosProfile::Sensor, true, ">= 200 Hz", "cable IMU; simulator bridge",
       "state estimator"},
      {"rotor_speeds", "RotorSpeeds", QosProfile::Sensor, true, ">= 400 Hz", "ESC telemetry; simulator bridge",
       "indi, estimator"},
      {"depth_points", "PointCloud", QosProfile::Sensor, true, "15-30 Hz", "depth camera; simulator bridge",
       "mapper"},
      {"map", "MapUpdate", QosProfile::Latched, true, "1-10 Hz", "mapper", "planner"},
      {"goal", "Goal", QosProfile::Latched, true, "on demand", "operator, mission", "planner"},
      {"trajectory", "Trajectory", QosProfile::Latched, true, "on replan", "planner", "nmpc"},
      {"planner_status", "PlannerStatus", QosProfile::Latched, true, "on change", "planner", "operator"},
      {"external_forces", "ExternalForces", QosProfile::Sensor, true, "100 Hz", "estimator", "nmpc"},
      {"rate_thrust_command", "RateThrustCommand", QosProfile::Setpoint, true, "50-100 Hz", "nmpc", "indi"},
      {"tracking_status", "TrackingStatus", QosProfile::Sensor, true, "10 Hz", "nmpc", "planner"},
      {"motor_command", "MotorCommand", QosProfile::Setpoint, true, ">= 400 Hz", "indi",
       "simulator bridge or hardware bridge"},
      {"clock", "Clock", QosProfile::Clock, false, "every sim step", "simulator bridge",
       "every participant in simulated time"},
      {"lockstep/announce", "LockstepAnnounce", QosProfile::Latched, false, "on join/leave",
       "every lockstep participant", "simulator bridge"},
      {"lockstep/ack", "StepAck", QosProfile::Lockstep, false, "each step it is due",
       "every lockstep participant", "simulator bridge"},
      {"health", "Heartbeat", QosProfile::Status, false, "1 Hz", "every participant", "launch, operator tools"},
  };
  return topics;
}

std::string topic_name(const TopicInfo& topic, const std::string& vehicle) {
  return topic.namespaced ? vehicle + "/" + topic.suffix : topic.suffix;
}

const TopicInfo* find_topic(const std::string& name, const std::string& default_vehicle,
                            std::string* vehicle_out) {
  for (const auto& topic : contract_topics()) {
    if (!topic.namespaced) {
      if (name == topic.suffix) {
        if (vehicle_out) *vehicle_out = default_vehicle;
        return &topic;
      }
      continue;
    }
    if (name == topic.suffix) {
      if (vehicle_out) *vehicle_out = default_vehicle;
      return &topic;
    }
    const std::string tail = "/" + topic.suffix;
    if (name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0) {
      const std::string vehicle = name.substr(0, name.size() - tail.size());
      if (vehicle.find('/') == std::string::npos) {
        if (vehicle_out) *vehicle_out = vehicle;
        return &topic;
      }
    }
  }
  return nullptr;
}

std::string contract_markdown() {
  std::ostringstream out;
  out << "| topic | type | QoS | rate | published by | read by |\n";
  out << "| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& topic : contract_topics()) {
    out << "| `" << (topic.namespaced ? "<vehicle>/" : "") << topic.suffix << "` | `" << topic.type << "` | "
        << to_string(topic.qos) << " | " << topic.rate << " | " << topic.publishers << " | " << topic.readers
        << " |\n";
  }
  return out.str();
}

}  // namespace autotrans::runtime
