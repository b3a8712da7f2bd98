// The contract's Trajectory message <-> planner::PayloadTrajectory (field for field,
// as autotrans-trajectory/1: per piece 3 x (degree + 1) coefficients, axis-major,
// ascending powers). Used by autotrans-nmpc and `autotrans bench control`.
#pragma once

#include "autotrans/planner/trajectory.hpp"
#include "autotrans_reflect.hpp"

namespace autotrans::nmpc_participant {

// Throws std::invalid_argument for a message that is no valid trajectory.
inline planner::PayloadTrajectory trajectory_of(const msg::Trajectory& message) {
  std::vector<planner::PolynomialPiece> pieces;
  pieces.reserve(message.pieces().size());
  for (const auto& in : message.pieces()) {
    const int columns = in.degree() + 1;
    if (in.coeffs().size() != static_cast<size_t>(3 * columns))
      throw std::invalid_argument("trajectory piece: coefficient count is not 3 (degree + 1)");
    planner::PolynomialPiece piece;
    piece.duration = in.duration();
    piece.coefficients.resize(3, columns);
    for (int axis = 0; axis < 3; ++axis)
      for (int j = 0; j < columns; ++j) piece.coefficients(axis, j) = in.coeffs()[static_cast<size_t>(axis * columns + j)];
    pieces.push_back(std::move(piece));
  }
  return planner::PayloadTrajectory(std::move(pieces));
}

inline msg::Trajectory message_of(const planner::PayloadTrajectory& trajectory, int64_t start_time_ns, double yaw) {
  msg::Trajectory message;
  message.start_time_ns(start_time_ns);
  message.status(msg::PLAN_OK);
  message.backend("figure_eight");
  message.yaw_mode("constant");
  message.yaw_value(yaw);
  for (const auto& piece : trajectory.pieces()) {
    msg::TrajectoryPiece out;
    out.duration(piece.duration);
    out.degree(static_cast<uint16_t>(piece.coefficients.cols() - 1));
    std::vector<double> coeffs;
    for (int axis = 0; axis < 3; ++axis)
      for (int j = 0; j < piece.coefficients.cols(); ++j) coeffs.push_back(piece.coefficients(axis, j));
    out.coeffs(coeffs);
    message.pieces().push_back(out);
  }
  return message;
}

}  // namespace autotrans::nmpc_participant
