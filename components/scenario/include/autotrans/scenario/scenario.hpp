// Scenario files, format `autotrans-scenario/1` (/work/shared/specs/scenario-v1.md).
//
// One YAML file describes one planning or flight problem: the flight volume
// (`bounds`, outside counts as solid), where the payload starts and must arrive,
// optional limits, and obstacles. World frame: x forward, y left, z up; metres,
// seconds, radians, except a turned box's `yaw`, which is in degrees as in the file.
//
// load_scenario() is strict: an unknown key, a missing required key, a value of the
// wrong type, a non-finite number, a non-positive size or radius, min above max, an
// obstacle item with other than exactly one key, or a start or goal outside the
// bounds is a ScenarioError naming file, line and key. save_scenario() writes a file
// load_scenario() reads back to an equal Scenario.
//
// ScenarioError, not runtime::ConfigError: this library stays free of DDS, and the
// runtime library links DDS. Both carry the same file(), line(), key() and format
// what() as "FILE:LINE: 'key': message"; tools treat both as bad input (exit code 2).
// Keys are paths into the file: "bounds.min", "obstacles[3].sphere.radius"
// (obstacle indices count from 0, in file order).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace autotrans::scenario {

inline constexpr const char* kFormat = "autotrans-scenario/1";

class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based, 0 when not tied to a line
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

// `box: {min, max}`: axis-aligned, world frame, m.
struct AxisAlignedBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool operator==(const AxisAlignedBox&) const = default;
};

// `box: {center, size, yaw}`: edge lengths `size` (m) along the box's own axes,
// turned by `yaw_deg` degrees about +z through `center`.
struct TurnedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  bool operator==(const TurnedBox&) const = default;
};

// `cylinder: {center: [x, y], radius, z: [lo, hi]}`: vertical, closed by flat caps.
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double z_min = 0.0;
  double z_max = 0.0;
  bool operator==(const Cylinder&) const = default;
};

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  bool operator==(const Sphere&) const = default;
};

// `octomap: {file, offset}`: every occupied leaf of an OcTree (.bt or .ot) is an
// axis-aligned cube of the leaf's size, shifted by `offset` (m). In the file, `file`
// is relative to the scenario file; here it is absolute (load_scenario resolves it,
// save_scenario writes it relative to the new file again).
struct OctomapFile {
  std::string file;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  bool operator==(const OctomapFile&) const = default;
};

// One obstacle item: a std::variant (std::visit, std::get_if, index() work as usual).
// A class rather than an alias only so that its copy and move are compiled out of
// line: GCC 12 reports false -Wmaybe-uninitialized when a caller's push_back moves
// an inlined five-way variant.
struct Obstacle : std::variant<AxisAlignedBox, TurnedBox, Cylinder, Sphere, OctomapFile> {
  using variant::variant;
  Obstacle(const Obstacle& other);
  Obstacle(Obstacle&& other) noexcept;
  Obstacle& operator=(const Obstacle& other);
  Obstacle& operator=(Obstacle&& other) noexcept;
  ~Obstacle();
};

// "box", "cylinder", "sphere" or "octomap": the obstacle's key in the file.
const char* kind_name(const Obstacle& obstacle);

struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool operator==(const Bounds&) const = default;
};

// System at rest, cable hanging straight down.
struct RestState {
  Eigen::Vector3d payload = Eigen::Vector3d::Zero();  // payload centre, world frame, m
  double yaw = 0.0;         // quadrotor yaw, rad
  bool operator==(const RestState&) const = default;
};

// Overrides of the vehicle's limits for this problem; unset means the vehicle's own
// (vehicle::Vehicle::v_max, a_max).
struct Limits {
  std::optional<double> v_max;  // payload speed, m/s
  std::optional<double> a_max;  // payload acceleration, m/s^2
  double v_max_or(double vehicle_v_max) const { return v_max.value_or(vehicle_v_max); }
  double a_max_or(double vehicle_a_max) const { return a_max.value_or(vehicle_a_max); }
  bool operator==(const Limits&) const = default;
};

struct Scenario {
  std::string format = kFormat;
  std::string name;
  std::optional<std::uint64_t> seed;  // informational
  Bounds bounds;
  RestState start;
  RestState goal;
  Limits limits;
  // `vehicle: FILE` (an extension of the format, docs/formats.md): the vehicle file this
  // problem is for, relative to the scenario file there and absolute here (as octomap
  // files); unset: the tool's vehicle (config/vehicle.yaml unless told otherwise).
  std::optional<std::string> vehicle;
  std::vector<Obstacle> obstacles;
  bool operator==(const Scenario&) const = default;
};

// Reads and validates a scenario file; throws ScenarioError (file, line, key).
Scenario load_scenario(const std::string& path);

// Checks a Scenario built in code against the same rules load_scenario applies
// (file and line of the error are empty and 0); throws ScenarioError.
void validate_scenario(const Scenario& scenario);

// Writes a scenario file (numbers in shortest round-trip form) after
// validate_scenario(); load_scenario(path) then returns an equal Scenario. Relative
// octomap paths are taken relative to the current directory. Throws ScenarioError.
void save_scenario(const Scenario& scenario, const std::string& path);

}  // namespace autotrans::scenario
