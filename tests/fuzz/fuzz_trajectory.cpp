// A received Trajectory sample (idl/planning.idl): CDR bytes through
// TrajectoryPubSubType, the subscribers' validation (runtime::validation_error), then
// what autotrans-nmpc and the mission observer do with an accepted one:
// trajectory_message::from_message, and evaluating it. An input is the serialized
// payload. Decoding must never crash; a trajectory the validation accepts with status
// PLAN_OK must convert without an exception and have a finite duration.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "autotrans/runtime/validation.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"
#include "fuzz_sample.hpp"

using namespace autotrans;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  msg::Trajectory sample;
  if (!fuzz::as_sample(data, size, sample)) return 0;
  if (runtime::validation_error(sample)) return 0;
  if (sample.status() != msg::PLAN_OK) return 0;
  planner::PayloadTrajectory trajectory;
  try {
    trajectory = trajectory_message::from_message(sample);
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "validation accepted a trajectory from_message refuses: %s\n", error.what());
    std::abort();
  }
  const double duration = trajectory.duration();
  if (!std::isfinite(duration) || !(duration > 0)) {
    std::fprintf(stderr, "accepted a trajectory of duration %g s\n", duration);
    std::abort();
  }
  for (const double t : {0.0, 0.37 * duration, duration}) {
    for (int order = 0; order <= 4; ++order) (void)trajectory.derivative(t, order);
  }
  return 0;
}
