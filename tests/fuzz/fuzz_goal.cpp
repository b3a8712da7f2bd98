// A received Goal sample (idl/planning.idl): CDR bytes as a DataReader hands them to
// GoalPubSubType, then the validation every subscriber applies before the planner acts
// on it (runtime::validation_error, components/runtime/validation.hpp). An input is the
// serialized payload (4-byte encapsulation header, XCDR1). Decoding must never crash;
// an accepted goal must be finite and within kLimits.position_m.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "autotrans/runtime/validation.hpp"
#include "fuzz_sample.hpp"

using namespace autotrans;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  msg::Goal goal;
  if (!fuzz::as_sample(data, size, goal)) return 0;
  if (runtime::validation_error(goal)) return 0;
  const msg::Vector3& p = goal.payload_position();
  for (const double c : {p.x(), p.y(), p.z()}) {
    if (!std::isfinite(c) || std::abs(c) > runtime::kLimits.position_m) {
      std::fprintf(stderr, "accepted a goal at %g\n", c);
      std::abort();
    }
  }
  if (!std::isfinite(goal.yaw())) {
    std::fprintf(stderr, "accepted a non-finite yaw\n");
    std::abort();
  }
  return 0;
}
