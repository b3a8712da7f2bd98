// Samples written as YAML (components/runtime message_yaml.hpp): what `autotrans topic
// pub TOPIC YAML` reads from its command line before publishing. An input is one
// selector byte (the type: kTypes below, modulo their count) followed by the YAML text.
// Any text must be read or refused with a ConfigError; a sample read must print
// (to_yaml) and read back to the same text (the documented echo | pub round trip).
#include <cstdio>
#include <cstdlib>

#include "autotrans/runtime/message_yaml.hpp"
#include "autotrans/runtime/validation.hpp"

using namespace autotrans;

namespace {

template <class T>
void one(const std::string& text) {
  T sample;
  try {
    runtime::from_yaml(text, "command line", sample);
  } catch (const runtime::ConfigError&) {
    return;
  }
  (void)runtime::validation_error(sample);  // topic pub's publisher refuses non-finite samples
  const std::string printed = runtime::to_yaml(sample);
  T again;
  runtime::from_yaml(printed, "to_yaml", again);
  if (runtime::to_yaml(again) != printed) {
    std::fprintf(stderr, "to_yaml then from_yaml is not a round trip:\n%s\n", printed.c_str());
    std::abort();
  }
}

using Check = void (*)(const std::string&);
constexpr Check kTypes[] = {one<msg::Goal>, one<msg::Trajectory>, one<msg::VehicleState>, one<msg::MapUpdate>,
                            one<msg::Heartbeat>, one<msg::Clock>, one<msg::RotorSpeeds>, one<msg::PlannerStatus>};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  kTypes[data[0] % std::size(kTypes)](std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  return 0;
}
