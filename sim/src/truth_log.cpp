#include "autotrans/sim/truth_log.hpp"

#include <sstream>
#include <stdexcept>

namespace autotrans::sim {

TruthLog::TruthLog(const std::string& path, const std::string& parameters) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write the log file '" + path + "'");
  std::stringstream lines(parameters);
  for (std::string line; std::getline(lines, line);) std::fprintf(file_, "# %s\n", line.c_str());
  std::fprintf(file_,
               "t,quad_x,quad_y,quad_z,quad_vx,quad_vy,quad_vz,quad_qw,quad_qx,quad_qy,quad_qz,quad_wx,quad_wy,quad_wz,"
               "payload_x,payload_y,payload_z,payload_vx,payload_vy,payload_vz,tension,taut,rotor0,rotor1,rotor2,"
               "rotor3\n");
}

TruthLog::~TruthLog() { close(); }

void TruthLog::write(double time, const PhysicsState& s, double tension) {
  const auto& p = s.quad_position;
  const auto& v = s.quad_velocity;
  const auto& q = s.quad_attitude;
  const auto& w = s.body_rates;
  const auto& pl = s.payload_position;
  const auto& vl = s.payload_velocity;
  const auto& n = s.rotor_speeds;
  const int written = std::fprintf(
      file_,
      "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
      "%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g\n",
      time, p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), q.w(), q.x(), q.y(), q.z(), w.x(), w.y(), w.z(), pl.x(), pl.y(),
      pl.z(), vl.x(), vl.y(), vl.z(), tension, s.cable_taut ? 1 : 0, n(0), n(1), n(2), n(3));
  ok_ = ok_ && written > 0;
}

bool TruthLog::close() {
  if (!file_) return ok_;
  ok_ = std::fclose(file_) == 0 && ok_;
  file_ = nullptr;
  return ok_;
}

}  // namespace autotrans::sim
