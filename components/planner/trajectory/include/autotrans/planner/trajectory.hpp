// The payload trajectory of format `autotrans-trajectory/1`
// (../shared/specs/trajectory-v1.md): piecewise polynomials of the payload position
// x_L(t), world frame (ENU, m), time from the trajectory's start (s).
//
// Piece i covers global time [t_i, t_i + duration_i), t_0 = 0; within it the local
// time is tau = t - t_i and axis k is sum_j coeffs(k, j) tau^j (ascending powers).
// Any degree >= 5 is allowed; every piece of one trajectory has the same degree.
#pragma once

#include <Eigen/Core>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace autotrans::planner {

struct PolynomialPiece {
  double duration = 0.0;                                  // s, > 0
  Eigen::Matrix<double, 3, Eigen::Dynamic> coefficients;  // 3 x (degree + 1), ascending powers
};

class PayloadTrajectory {
 public:
  PayloadTrajectory() = default;
  // Throws std::invalid_argument when a duration is not positive and finite, a
  // coefficient is not finite, degrees differ between pieces or are below 5.
  explicit PayloadTrajectory(std::vector<PolynomialPiece> pieces);

  const std::vector<PolynomialPiece>& pieces() const { return pieces_; }
  bool empty() const { return pieces_.empty(); }
  int degree() const;                 // -1 when empty
  double duration() const { return total_duration_; }

  // d^order x_L / dt^order at global time t, clamped to [0, duration()]. Order 0 is
  // the position (m), 1 velocity, ... Beyond the polynomial degree the result is 0.
  // Allocation-free.
  Eigen::Vector3d derivative(double t, int order) const;
  Eigen::Vector3d position(double t) const { return derivative(t, 0); }
  // Same without clamping: before 0 the first piece's polynomial and after
  // duration() the last piece's are continued (for finite differences at the ends).
  Eigen::Vector3d derivative_extended(double t, int order) const;

  // Index of the piece containing t (clamped), and the local time in it.
  std::size_t locate(double t, double& local_time) const;

 private:
  static Eigen::Vector3d evaluate(const PolynomialPiece& piece, double local_time, int order);

  std::vector<PolynomialPiece> pieces_;
  std::vector<double> start_times_;
  double total_duration_ = 0.0;
};

// The yaw of the quadrotor along the trajectory; format 1 knows only a constant.
struct YawProfile {
  std::string mode = "constant";
  double value = 0.0;  // rad
};

// Everything a trajectory file holds.
struct TrajectoryFile {
  std::string status = "ok";    // "ok" or "failed"
  std::string reason;           // on "failed": what went wrong, in words a user can act on
  std::string scenario;         // the scenario's name
  std::string backend;          // "lbfgs", "ipopt", ...
  PayloadTrajectory trajectory; // may be empty when failed
  YawProfile yaw;
  // stats: numbers by dotted key ("time_ms.total", "iterations", "cost"); readers
  // keep keys they do not know.
  std::map<std::string, double> stats;
  // The vehicle the trajectory was planned for (an extension of the format, top-level
  // object "vehicle", docs/formats.md): its planning quantities by the vehicle file's key
  // names (vehicle::planning_record). Empty: not recorded (files written before it was).
  std::map<std::string, double> vehicle;
};

// A file that is not a valid autotrans-trajectory/1: names the file and the field
// ("pieces[3].coeffs[1][7]").
class TrajectoryError : public std::runtime_error {
 public:
  TrajectoryError(const std::string& file, const std::string& field, const std::string& message);
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

TrajectoryFile read_trajectory_file(const std::string& path);
// Writes to a temporary file beside `path` and renames it into place, so a reader
// never sees half a file and a failed write leaves an older file untouched. Numbers
// are written in shortest round-trip form (read back bit-identical).
void write_trajectory_file(const std::string& path, const TrajectoryFile& file);

// Same, for strings (tests, DDS bridges).
TrajectoryFile parse_trajectory(const std::string& text, const std::string& origin);
std::string format_trajectory(const TrajectoryFile& file);

}  // namespace autotrans::planner
