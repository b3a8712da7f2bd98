// Simulator outputs as contract messages (no physics here, only conversion).
#pragma once

#include "autotrans/runtime/message_helpers.hpp"
#include "autotrans/sim/simulator.hpp"
#include "autotrans_reflect.hpp"

namespace autotrans::bridge {

inline int64_t to_ns(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

inline msg::Vector3 to_msg(const Eigen::Vector3d& v) { return runtime::vector3(v.x(), v.y(), v.z()); }

inline msg::VehicleState to_msg(const sim::StateEstimate& e) {
  msg::VehicleState m;
  m.header().stamp_ns(to_ns(e.stamp));
  m.quad_position(to_msg(e.quad_position));
  m.quad_velocity(to_msg(e.quad_velocity));
  m.quad_attitude(runtime::quaternion(e.quad_attitude.w(), e.quad_attitude.x(), e.quad_attitude.y(), e.quad_attitude.z()));
  m.quad_body_rates(to_msg(e.body_rates));
  m.quad_acceleration(to_msg(e.quad_acceleration));
  m.payload_position(to_msg(e.payload_position));
  m.payload_velocity(to_msg(e.payload_velocity));
  m.payload_acceleration(to_msg(e.payload_acceleration));
  m.cable_direction(to_msg(e.cable_direction));
  m.cable_direction_rate(to_msg(e.cable_direction_rate));
  return m;
}

inline msg::MotionCapture to_msg(const sim::MocapReading& r) {
  msg::MotionCapture m;
  m.header().stamp_ns(to_ns(r.stamp));
  m.header().frame_id("world");
  m.quad_position(to_msg(r.quad_position));
  m.quad_attitude(runtime::quaternion(r.quad_attitude.w(), r.quad_attitude.x(), r.quad_attitude.y(), r.quad_attitude.z()));
  m.payload_position(to_msg(r.payload_position));
  return m;
}

inline msg::ImuSample to_msg(const sim::ImuReading& r, double stamp, const char* frame) {
  msg::ImuSample m;
  m.header().stamp_ns(to_ns(stamp));
  m.header().frame_id(frame);
  m.angular_velocity(to_msg(r.angular_velocity));
  m.linear_acceleration(to_msg(r.linear_acceleration));
  return m;
}

inline msg::RotorSpeeds to_msg(const Eigen::Vector4d& speeds, double stamp) {
  msg::RotorSpeeds m;
  m.header().stamp_ns(to_ns(stamp));
  m.header().frame_id("body");
  m.rotor_speeds({speeds(0), speeds(1), speeds(2), speeds(3)});
  return m;
}

}  // namespace autotrans::bridge
