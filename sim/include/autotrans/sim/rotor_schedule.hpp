// Rotor speed commands for headless runs: `hover`, one constant speed in rpm, or a
// CSV file of piecewise-constant commands:
//     time_s,rotor0_rpm,rotor1_rpm,rotor2_rpm,rotor3_rpm
//     0.0,19800,19800,19800,19800
//     0.5,20500,19100,20500,19100
// (a header line, then rows with strictly increasing times; each row holds from its
// time until the next). A malformed row is a ConfigError naming file and line.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace autotrans::sim {

class RotorSchedule {
 public:
  // spec: "hover", a number (rpm) or a CSV path.
  static RotorSchedule parse(const std::string& spec);
  // Command at time t in rad/s; hover_speeds is used for "hover".
  Eigen::Vector4d command(double t, const Eigen::Vector4d& hover_speeds) const;
  bool is_hover() const { return hover_; }

 private:
  bool hover_ = false;
  std::vector<double> times_;
  std::vector<Eigen::Vector4d> speeds_;  // rad/s
};

}  // namespace autotrans::sim
