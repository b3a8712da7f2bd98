#pragma once
// The contract's Trajectory sample (idl/planning.idl) <-> the planner's TrajectoryFile
// (autotrans-trajectory/1), field for field: per piece 3 x (degree + 1) coefficients,
// axis-major, ascending powers. Shared by autotrans-planner (publishes), autotrans-nmpc
// (tracks) and `autotrans bench control` (publishes its reference trajectory).
#include <cstdint>

#include "autotrans/planner/trajectory.hpp"
#include "autotrans_reflect.hpp"

namespace autotrans::trajectory_message {

// start_time_ns: clock time of the first piece's t = 0. Stats map to the timing fields
// (time_ms.total, .frontend, .backend), iterations and cost; absent stats are 0.
msg::Trajectory to_message(const planner::TrajectoryFile& file, int64_t start_time_ns);

// The pieces of a sample as a trajectory. Throws std::invalid_argument when a piece's
// coefficient count is not 3 (degree + 1) or the pieces are no valid PayloadTrajectory.
planner::PayloadTrajectory from_message(const msg::Trajectory& sample);

}  // namespace autotrans::trajectory_message
