// Launch files (autotrans-launch/1, components/cli/launch_file.*): what `autotrans
// launch FILE` reads. An input is a file's bytes, read from a directory holding a
// parameter file `p.yaml`, with executables named as the project's participants in the
// search directory. Any input must be read or refused with a ConfigError.
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "fuzz_input.hpp"
#include "launch_file.hpp"
#include "autotrans/runtime/params.hpp"

using namespace autotrans;

namespace {

std::string prepare_search_dir() {
  const auto bin = fuzz::work_dir() / "bin";
  std::filesystem::create_directories(bin);
  for (const char* name : {"autotrans-planner", "autotrans-state-estimator", "autotrans-estimator",
                           "autotrans-nmpc", "autotrans-indi", "autotrans-sim-bridge", "autotrans-mapper"}) {
    const auto path = bin / name;
    std::ofstream(path) << "#!/bin/sh\n";
    chmod(path.c_str(), 0755);
  }
  std::ofstream(fuzz::work_dir() / "p.yaml") << "a: 1\n";
  return bin.string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string search_dir = prepare_search_dir();
  const std::string path = fuzz::as_file(data, size, "launch.yaml");
  try {
    const cli::LaunchDescription launch = cli::read_launch_file(path, search_dir);
    if (launch.participants.empty()) {
      std::fprintf(stderr, "a launch without participants was accepted\n");
      std::abort();
    }
    for (const auto& participant : launch.participants) {
      if (participant.name.empty() || participant.exec.empty()) {
        std::fprintf(stderr, "a participant without name or executable was accepted\n");
        std::abort();
      }
    }
  } catch (const runtime::ConfigError&) {
  }
  return 0;
}
