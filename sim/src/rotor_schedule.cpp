#include "autotrans/sim/rotor_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "autotrans/runtime/params.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::sim {

using runtime::ConfigError;

namespace {

bool parse_number(const std::string& text, double* value) {
  size_t used = 0;
  try {
    *value = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size() && std::isfinite(*value);
}

}  // namespace

RotorSchedule RotorSchedule::parse(const std::string& spec) {
  RotorSchedule schedule;
  if (spec == "hover") {
    schedule.hover_ = true;
    return schedule;
  }
  double rpm = 0;
  if (parse_number(spec, &rpm)) {
    if (rpm < 0) throw ConfigError("", 0, "--rotors", "rotor speed must not be negative");
    schedule.times_.push_back(0.0);
    schedule.speeds_.push_back(Eigen::Vector4d::Constant(rpm * vehicle::kRpmToRadPerSecond));
    return schedule;
  }
  std::ifstream file(spec);
  if (!file) throw ConfigError(spec, 0, "--rotors", "expected hover, a speed in rpm, or a readable CSV file");
  std::string line;
  int number = 0;
  while (std::getline(file, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (number == 1 && line.rfind("time", 0) == 0) continue;  // header
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    double values[5];
    if (cells.size() != 5)
      throw ConfigError(spec, number, "row", "expected 5 values (time_s and 4 rotor speeds in rpm), got " +
                                                 std::to_string(cells.size()));
    for (int i = 0; i < 5; ++i)
      if (!parse_number(cells[static_cast<size_t>(i)], &values[i]))
        throw ConfigError(spec, number, i == 0 ? "time_s" : "rotor" + std::to_string(i - 1) + "_rpm",
                          "not a finite number: '" + cells[static_cast<size_t>(i)] + "'");
    if (!schedule.times_.empty() && values[0] <= schedule.times_.back())
      throw ConfigError(spec, number, "time_s", "times must increase strictly");
    for (int i = 1; i < 5; ++i)
      if (values[i] < 0) throw ConfigError(spec, number, "rotor" + std::to_string(i - 1) + "_rpm", "negative speed");
    schedule.times_.push_back(values[0]);
    schedule.speeds_.push_back(Eigen::Vector4d(values[1], values[2], values[3], values[4]) * vehicle::kRpmToRadPerSecond);
  }
  if (schedule.times_.empty()) throw ConfigError(spec, number, "row", "no rows");
  return schedule;
}

Eigen::Vector4d RotorSchedule::command(double t, const Eigen::Vector4d& hover_speeds) const {
  if (hover_) return hover_speeds;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  if (it == times_.begin()) return speeds_.front();
  return speeds_[static_cast<size_t>(it - times_.begin() - 1)];
}

}  // namespace autotrans::sim
