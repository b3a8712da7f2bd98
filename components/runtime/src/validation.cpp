#include "autotrans/runtime/validation.hpp"

namespace autotrans::runtime {

namespace {

// Unit vectors and quaternions are normalised in double precision by every
// producer; 1e-3 accepts float round trips and filter output, and rejects garbage.
constexpr double kUnitTolerance = 1e-3;

double norm(const msg::Vector3& v) { return std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z()); }
double norm(const msg::Quaternion& q) {
  return std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
}

std::optional<std::string> not_unit(const char* name, double length) {
  if (std::abs(length - 1.0) > kUnitTolerance)
    return std::string(name) + " is not a unit vector (norm " + std::to_string(length) + ")";
  return std::nullopt;
}

template <size_t N>
std::optional<std::string> negative_speed(const char* name, const std::array<double, N>& speeds) {
  for (size_t i = 0; i < N; ++i)
    if (speeds[i] < 0) return std::string(name) + "[" + std::to_string(i) + "] is negative";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> range_error(const msg::VehicleState& sample) {
  if (auto e = not_unit("quad_attitude", norm(sample.quad_attitude()))) return e;
  return not_unit("cable_direction", norm(sample.cable_direction()));
}

std::optional<std::string> range_error(const msg::RotorSpeeds& sample) {
  return negative_speed("rotor_speeds", sample.rotor_speeds());
}

std::optional<std::string> range_error(const msg::MotorCommand& sample) {
  return negative_speed("rotor_speeds", sample.rotor_speeds());
}

std::optional<std::string> range_error(const msg::RateThrustCommand& sample) {
  if (sample.collective_thrust() < 0) return std::string("collective_thrust is negative");
  return std::nullopt;
}

std::optional<std::string> range_error(const msg::PointCloud& sample) {
  if (sample.points_xyz().size() % 3 != 0)
    return "points_xyz has " + std::to_string(sample.points_xyz().size()) + " values, not a multiple of 3";
  if (sample.max_range() <= 0) return std::string("max_range must be positive");
  return not_unit("sensor_attitude", norm(sample.sensor_attitude()));
}

std::optional<std::string> range_error(const msg::MapUpdate& sample) {
  if (sample.resolution() <= 0) return std::string("resolution must be positive");
  if (!sample.full() && sample.base_version() >= sample.version())
    return std::string("incremental update must have base_version < version");
  return std::nullopt;
}

std::optional<std::string> range_error(const msg::Trajectory& sample) {
  const auto& pieces = sample.pieces();
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto& piece = pieces[i];
    const std::string name = "pieces[" + std::to_string(i) + "]";
    if (!(piece.duration() > 0)) return name + ".duration must be positive";
    if (piece.degree() < 5) return name + ".degree must be at least 5";
    if (piece.coeffs().size() != 3u * (piece.degree() + 1u))
      return name + ".coeffs has " + std::to_string(piece.coeffs().size()) + " values, expected 3 * (degree + 1) = " +
             std::to_string(3u * (piece.degree() + 1u));
  }
  if (sample.status() == msg::PLAN_OK && pieces.empty()) return std::string("status ok with no pieces");
  return std::nullopt;
}

std::optional<std::string> range_error(const msg::Clock& sample) {
  if (sample.step_period_ns() <= 0) return std::string("step_period_ns must be positive");
  if (sample.time_ns() < 0) return std::string("time_ns is negative");
  return std::nullopt;
}

std::optional<std::string> range_error(const msg::LockstepAnnounce& sample) {
  if (sample.period_ns() <= 0) return std::string("period_ns must be positive");
  if (sample.offset_ns() < 0 || sample.offset_ns() >= sample.period_ns())
    return std::string("offset_ns must be in [0, period_ns)");
  return std::nullopt;
}

}  // namespace autotrans::runtime
