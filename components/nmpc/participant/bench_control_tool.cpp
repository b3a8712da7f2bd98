// Stand-alone driver of `autotrans bench control` (components/cli/bench_control.cpp)
// until the `autotrans` tool registers it: autotrans-bench-control [options].
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "autotrans/runtime/params.hpp"

namespace autotrans::cli {
int bench_control(std::vector<std::string> args);

std::string executable_dir() {
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return ".";
  const std::string self(path, static_cast<size_t>(n));
  return self.substr(0, self.rfind('/'));
}
}  // namespace autotrans::cli

int main(int argc, char** argv) {
  try {
    return autotrans::cli::bench_control(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const autotrans::runtime::ConfigError& error) {
    std::fprintf(stderr, "autotrans-bench-control: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "autotrans-bench-control: %s\n", error.what());
    return 1;
  }
}
