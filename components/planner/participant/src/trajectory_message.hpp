#pragma once
// Conversions between the planner's TrajectoryFile (autotrans-trajectory/1) and the
// contract's Trajectory sample, field for field (idl/planning.idl).
#include "autotrans/planner/trajectory.hpp"
#include "autotrans_reflect.hpp"

namespace autotrans::planner {

// start_time_ns: clock time of the first piece's t = 0. Stats map to the timing fields
// (time_ms.total, .frontend, .backend), iterations and cost; absent stats are 0.
msg::Trajectory to_message(const TrajectoryFile& file, int64_t start_time_ns);
// The pieces of a sample as a trajectory (throws std::invalid_argument when invalid).
PayloadTrajectory from_message(const msg::Trajectory& sample);

}  // namespace autotrans::planner
