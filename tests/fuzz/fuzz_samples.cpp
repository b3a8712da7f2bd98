// Every other received sample: the contract types a participant subscribes to, as CDR
// bytes through the type's PubSubType, then the subscribers' validation
// (runtime::validation_error) and, for an accepted one, the YAML `autotrans topic echo`
// prints. An input is one selector byte (the type: kTypes below, modulo their count)
// followed by the serialized payload. Nothing may crash; an accepted sample must have
// no non-finite field.
#include <cstdio>
#include <cstdlib>

#include "autotrans/runtime/message_yaml.hpp"
#include "autotrans/runtime/validation.hpp"
#include "fuzz_sample.hpp"

using namespace autotrans;

namespace {

template <class T>
void one(const uint8_t* data, size_t size) {
  T sample;
  if (!fuzz::as_sample(data, size, sample)) return;
  if (runtime::validation_error(sample)) return;
  if (runtime::finite_error(sample)) {
    std::fprintf(stderr, "validation accepted a non-finite sample\n");
    std::abort();
  }
  (void)runtime::to_yaml(sample);
}

using Check = void (*)(const uint8_t*, size_t);
// Selector byte values 0 .. 16 in this order (tests/fuzz/make_corpus.cpp writes seeds).
constexpr Check kTypes[] = {
    one<msg::VehicleState>,  one<msg::MotionCapture>,   one<msg::ImuSample>,       one<msg::RotorSpeeds>,
    one<msg::PointCloud>,    one<msg::MapUpdate>,       one<msg::Goal>,            one<msg::Trajectory>,
    one<msg::PlannerStatus>, one<msg::ExternalForces>,  one<msg::RateThrustCommand>, one<msg::TrackingStatus>,
    one<msg::MotorCommand>,  one<msg::Clock>,           one<msg::LockstepAnnounce>, one<msg::StepAck>,
    one<msg::Heartbeat>,
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  kTypes[data[0] % std::size(kTypes)](data + 1, size - 1);
  return 0;
}
