#include "autotrans/runtime/validation.hpp"

#include <algorithm>
#include <sstream>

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

// The header of an OctoMap binary stream (octomap::OcTree::writeBinary): a comment
// line, then "id OcTree", "size N" (nodes), "res R" (m), "data", then the node bits:
// 2 bytes per inner node, so N <= 4 * bytes + 1. Compared with the message's resolution.
std::optional<std::string> octomap_header_error(const std::vector<uint8_t>& blob, double resolution) {
  const std::size_t scanned = std::min<std::size_t>(blob.size(), 1024);
  const std::string head(blob.begin(), blob.begin() + static_cast<std::ptrdiff_t>(scanned));
  std::string id;
  double res = -1;
  unsigned long long size = 0;
  bool has_size = false, has_data = false;
  std::size_t begin = 0;
  while (begin < head.size() && !has_data) {
    const std::size_t end = head.find('\n', begin);
    if (end == std::string::npos) break;
    const std::string line = head.substr(begin, end - begin);
    begin = end + 1;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "id") {
      words >> id;
    } else if (key == "size") {
      has_size = static_cast<bool>(words >> size);
    } else if (key == "res") {
      words >> res;
    } else if (key == "data") {
      has_data = true;
    } else {
      return "octomap_binary: unexpected header line '" + line.substr(0, 40) + "'";
    }
  }
  if (!has_data) return std::string("octomap_binary: no OctoMap binary header (\"data\" line) in its first 1024 bytes");
  if (id != "OcTree") return "octomap_binary: id is '" + id + "', expected OcTree";
  if (!has_size) return std::string("octomap_binary: header has no node count");
  const std::size_t data_bytes = blob.size() - begin;
  if (size > 4ull * data_bytes + 1)
    return "octomap_binary: header says " + std::to_string(size) + " nodes, " + std::to_string(data_bytes) +
           " data bytes hold at most " + std::to_string(4ull * data_bytes + 1);
  if (!(std::abs(res - resolution) <= 1e-9 * resolution))
    return "octomap_binary: resolution " + std::to_string(res) + " m, the message says " + std::to_string(resolution) +
           " m";
  return std::nullopt;
}

template <class Enum>
std::optional<std::string> enum_error(const char* name, Enum value, Enum last) {
  const auto raw = static_cast<long long>(value);
  if (raw < 0 || raw > static_cast<long long>(last))
    return std::string(name) + " is " + std::to_string(raw) + ", not a value of the contract (0 .. " +
           std::to_string(static_cast<long long>(last)) + ")";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> range_error(const msg::Goal& sample) {
  const msg::Vector3& p = sample.payload_position();
  for (const double c : {p.x(), p.y(), p.z()})
    if (std::abs(c) > kLimits.position_m)
      return "payload_position has a coordinate beyond " + std::to_string(kLimits.position_m) + " m";
  return std::nullopt;
}

std::optional<std::string> range_error(const msg::PlannerStatus& sample) {
  return enum_error("state", sample.state(), msg::PLANNER_GOAL_REJECTED);
}

std::optional<std::string> range_error(const msg::Heartbeat& sample) {
  return enum_error("state", sample.state(), msg::PARTICIPANT_STOPPING);
}

std::optional<std::string> range_error(const msg::VehicleState& sample) {
  if (auto e = not_unit("quad_attitude", norm(sample.quad_attitude()))) return e;
  return not_unit("cable_direction", norm(sample.cable_direction()));
}

std::optional<std::string> range_error(const msg::MotionCapture& sample) {
  return not_unit("quad_attitude", norm(sample.quad_attitude()));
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

std::optional<std::string> range_error(const msg::TrackingStatus& sample) {
  if (sample.payload_error() < 0) return std::string("payload_error is negative");
  if (sample.quad_error() < 0) return std::string("quad_error is negative");
  if (!(sample.bound() > 0)) return std::string("bound is not positive");
  return std::nullopt;
}

std::optional<std::string> range_error(const msg::PointCloud& sample) {
  if (sample.points_xyz().size() % 3 != 0)
    return "points_xyz has " + std::to_string(sample.points_xyz().size()) + " values, not a multiple of 3";
  if (sample.max_range() <= 0) return std::string("max_range must be positive");
  return not_unit("sensor_attitude", norm(sample.sensor_attitude()));
}

std::optional<std::string> range_error(const msg::MapUpdate& sample) {
  const double resolution = sample.resolution();
  if (!(resolution >= kLimits.map_resolution_min_m && resolution <= kLimits.map_resolution_max_m))
    return "resolution " + std::to_string(resolution) + " m is outside [" + std::to_string(kLimits.map_resolution_min_m) +
           ", " + std::to_string(kLimits.map_resolution_max_m) + "] m";
  if (!sample.full() && sample.base_version() >= sample.version())
    return std::string("incremental update must have base_version < version");
  if (sample.octomap_binary().empty()) return std::string("octomap_binary is empty");
  if (sample.octomap_binary().size() > kLimits.map_bytes)
    return "octomap_binary has " + std::to_string(sample.octomap_binary().size()) + " bytes, more than " +
           std::to_string(kLimits.map_bytes);
  return octomap_header_error(sample.octomap_binary(), resolution);
}

std::optional<std::string> range_error(const msg::Trajectory& sample) {
  if (auto e = enum_error("status", sample.status(), msg::PLAN_FAILED)) return e;
  const auto& pieces = sample.pieces();
  if (pieces.size() > kLimits.trajectory_pieces)
    return "pieces has " + std::to_string(pieces.size()) + " pieces, more than " + std::to_string(kLimits.trajectory_pieces);
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto& piece = pieces[i];
    const std::string name = "pieces[" + std::to_string(i) + "]";
    if (!(piece.duration() > 0)) return name + ".duration must be positive";
    if (piece.degree() < 5) return name + ".degree must be at least 5";
    if (piece.degree() > kLimits.trajectory_degree)
      return name + ".degree " + std::to_string(piece.degree()) + " is above " + std::to_string(kLimits.trajectory_degree);
    if (i > 0 && piece.degree() != pieces[0].degree()) return name + ".degree differs from pieces[0].degree";
    if (piece.coeffs().size() != 3u * (piece.degree() + 1u))
      return name + ".coeffs has " + std::to_string(piece.coeffs().size()) + " values, expected 3 * (degree + 1) = " +
             std::to_string(3u * (piece.degree() + 1u));
  }
  if (sample.status() == msg::PLAN_OK && pieces.empty()) return std::string("status ok with no pieces");
  return std::nullopt;
}

namespace {

std::optional<std::string> sample_list_error(const char* field, const std::vector<msg::PublishedSample>& samples) {
  if (samples.size() > kLimits.lockstep_samples)
    return std::string(field) + " has " + std::to_string(samples.size()) + " entries, above " +
           std::to_string(kLimits.lockstep_samples);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> range_error(const msg::Clock& sample) {
  if (sample.step_period_ns() <= 0) return std::string("step_period_ns must be positive");
  if (sample.time_ns() < 0) return std::string("time_ns is negative");
  return sample_list_error("deliveries", sample.deliveries());
}

std::optional<std::string> range_error(const msg::LockstepAnnounce& sample) {
  if (sample.period_ns() <= 0) return std::string("period_ns must be positive");
  if (sample.offset_ns() < 0 || sample.offset_ns() >= sample.period_ns())
    return std::string("offset_ns must be in [0, period_ns)");
  return sample_list_error("writers", sample.writers());
}

std::optional<std::string> range_error(const msg::StepAck& sample) {
  if (auto error = sample_list_error("published", sample.published())) return error;
  return sample_list_error("unannounced", sample.unannounced());
}

}  // namespace autotrans::runtime
