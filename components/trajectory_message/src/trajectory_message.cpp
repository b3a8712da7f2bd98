#include "autotrans/trajectory_message/trajectory_message.hpp"

#include <cstdint>
#include <stdexcept>

namespace autotrans::trajectory_message {

using planner::PayloadTrajectory;
using planner::PolynomialPiece;
using planner::TrajectoryFile;

namespace {

double stat(const TrajectoryFile& file, const char* key) {
  const auto it = file.stats.find(key);
  return it == file.stats.end() ? 0.0 : it->second;
}

}  // namespace

msg::Trajectory to_message(const TrajectoryFile& file, int64_t start_time_ns) {
  msg::Trajectory out;
  out.start_time_ns(start_time_ns);
  out.status(file.status == "ok" ? msg::PLAN_OK : msg::PLAN_FAILED);
  out.reason(file.reason);
  out.scenario(file.scenario);
  out.backend(file.backend);
  std::vector<msg::TrajectoryPiece> pieces;
  pieces.reserve(file.trajectory.pieces().size());
  for (const PolynomialPiece& piece : file.trajectory.pieces()) {
    msg::TrajectoryPiece m;
    m.duration(piece.duration);
    const auto columns = static_cast<int>(piece.coefficients.cols());
    m.degree(static_cast<uint16_t>(columns - 1));
    std::vector<double> coeffs(3 * static_cast<size_t>(columns));
    for (int axis = 0; axis < 3; ++axis)
      for (int j = 0; j < columns; ++j) coeffs[static_cast<size_t>(axis * columns + j)] = piece.coefficients(axis, j);
    m.coeffs(std::move(coeffs));
    pieces.push_back(std::move(m));
  }
  out.pieces(std::move(pieces));
  out.yaw_mode(file.yaw.mode);
  out.yaw_value(file.yaw.value);
  out.time_total_ms(stat(file, "time_ms.total"));
  out.time_frontend_ms(stat(file, "time_ms.frontend"));
  out.time_backend_ms(stat(file, "time_ms.backend"));
  // A file's "iterations" is any number: saturated, since a cast of one beyond uint32 is undefined.
  const double iterations = stat(file, "iterations");
  out.iterations(iterations >= 4294967295.0 ? UINT32_MAX : iterations > 0 ? static_cast<uint32_t>(iterations) : 0u);
  out.cost(stat(file, "cost"));
  return out;
}

PayloadTrajectory from_message(const msg::Trajectory& sample) {
  std::vector<PolynomialPiece> pieces;
  pieces.reserve(sample.pieces().size());
  for (const msg::TrajectoryPiece& m : sample.pieces()) {
    PolynomialPiece piece;
    piece.duration = m.duration();
    const int columns = m.degree() + 1;
    if (m.coeffs().size() != static_cast<size_t>(3 * columns))
      throw std::invalid_argument("trajectory piece: coefficient count is not 3 (degree + 1)");
    piece.coefficients.resize(3, columns);
    for (int axis = 0; axis < 3; ++axis)
      for (int j = 0; j < columns; ++j) piece.coefficients(axis, j) = m.coeffs()[static_cast<size_t>(axis * columns + j)];
    pieces.push_back(std::move(piece));
  }
  return PayloadTrajectory(std::move(pieces));
}

}  // namespace autotrans::trajectory_message
