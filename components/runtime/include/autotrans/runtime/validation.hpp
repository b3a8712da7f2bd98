// Checks of a sample before it crosses a DDS boundary.
//
// finite_error(): the first non-finite floating-point field, by path
//   ("pieces[2].coeffs[5]"), for every contract type, generated from the IDL.
// range_error(): the sanity checks a reader applies before anything acts on a sample:
//   unit quaternions and cable directions, non-negative rotor speeds and thrust,
//   consistent sequence lengths, enum values the contract defines, sizes within the
//   bounds of kLimits (so one sample cannot make its reader do unbounded work), and the
//   OctoMap header of a map blob against the message (docs/contract.md, "Validation").
//   Publishers refuse non-finite samples; subscribers drop samples failing either
//   check, count them and say why.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>

#include "autotrans_reflect.hpp"

namespace autotrans::runtime {

namespace detail {

struct FiniteCheck {
  std::string path;
  std::optional<std::string> error;

  template <class T>
  void field(const char* name, const T& value) {
    if (error) return;
    if constexpr (reflect::IsStruct<T>::value) {
      const std::string saved = path;
      path = path.empty() ? std::string(name) : path + "." + name;
      reflect::visit_fields(value, *this);
      path = saved;
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) error = (path.empty() ? std::string() : path + ".") + name;
    }
  }
  template <class Container>
  void elements(const char* name, const Container& values) {
    size_t index = 0;
    for (const auto& value : values) {
      if (error) return;
      field((std::string(name) + "[" + std::to_string(index++) + "]").c_str(), value);
    }
  }
  template <class T, size_t N>
  void array(const char* name, const std::array<T, N>& values) { elements(name, values); }
  template <class T>
  void sequence(const char* name, const std::vector<T>& values) { elements(name, values); }
};

}  // namespace detail

template <class T>
std::optional<std::string> finite_error(const T& sample) {
  detail::FiniteCheck check;
  reflect::visit_fields(sample, check);
  return check.error;
}

// The largest values a reader accepts.
struct SampleLimits {
  double position_m = 1e4;                 // |coordinate| of a goal, m
  std::size_t trajectory_pieces = 1000;    // pieces of one trajectory
  unsigned trajectory_degree = 15;         // polynomial degree of a piece
  double map_resolution_min_m = 1e-3;      // OctoMap leaf size, m
  double map_resolution_max_m = 10.0;
  std::size_t map_bytes = 64u << 20;       // OctoMap blob, bytes
  std::size_t lockstep_samples = 4096;     // entries of one Clock, StepAck or LockstepAnnounce list
};
inline constexpr SampleLimits kLimits{};

// Range checks, per type. Types without physical constraints pass.
std::optional<std::string> range_error(const msg::Goal& sample);
std::optional<std::string> range_error(const msg::PlannerStatus& sample);
std::optional<std::string> range_error(const msg::Heartbeat& sample);
std::optional<std::string> range_error(const msg::VehicleState& sample);
std::optional<std::string> range_error(const msg::MotionCapture& sample);
std::optional<std::string> range_error(const msg::RotorSpeeds& sample);
std::optional<std::string> range_error(const msg::MotorCommand& sample);
std::optional<std::string> range_error(const msg::RateThrustCommand& sample);
std::optional<std::string> range_error(const msg::TrackingStatus& sample);
std::optional<std::string> range_error(const msg::PointCloud& sample);
std::optional<std::string> range_error(const msg::MapUpdate& sample);
std::optional<std::string> range_error(const msg::Trajectory& sample);
std::optional<std::string> range_error(const msg::Clock& sample);
std::optional<std::string> range_error(const msg::LockstepAnnounce& sample);
std::optional<std::string> range_error(const msg::StepAck& sample);
template <class T>
std::optional<std::string> range_error(const T&) {
  return std::nullopt;
}

// Non-finite first, then ranges: the reason a subscriber drops a sample.
template <class T>
std::optional<std::string> validation_error(const T& sample) {
  if (auto error = finite_error(sample)) return "non-finite " + *error;
  return range_error(sample);
}

}  // namespace autotrans::runtime
