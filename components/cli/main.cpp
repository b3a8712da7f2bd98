// `autotrans`: the command-line entry to the system (topics, launch, doctor, bench).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "autotrans/runtime/params.hpp"
#include "commands.hpp"

namespace {

constexpr const char* kUsage = R"(usage: autotrans COMMAND ...

  topic list [--contract] [--markdown] [--endpoints] [--wait S]
                                    topics seen on the domain (or the contract's); --endpoints
                                    names each topic's writing and reading participants
  topic echo TOPIC [-n N]                           print samples as YAML
  topic hz TOPIC [--window N] [--duration S]        measure a topic's rate
  topic pub TOPIC YAML|@FILE [--rate HZ] [--count N] publish samples given as YAML
  launch FILE                                       start participants from a launch file
  doctor [--fix]                                    check packages, shared memory, loopback discovery
  bench dds [--samples N]                           VehicleState round trip vs Cyclone's ddsperf
  sim --scenario FILE --duration T [--rotors hover|RPM|FILE.csv] [--set key=value] [--log out.csv]
                                                    the simulator headless (no other participant)
  plan --scenario FILE --out traj.json [--backend lbfgs|ipopt] [--set key=value] [--png out.png]
                                                    plan the payload trajectory of a scenario
  bench planning [--families ...] [--scenarios DIR] planning success and time (the paper's Table I)
  bench control [--conditions ...] [--controllers ...] [--out DIR]
                                                    tracking errors through the DDS stack (Table II)
  bench envelope [--axes ...] [--no-pairs] [--out DIR]
                                                    where the stack flies under model mismatches and wind
  bench missions [--clutter N] [--gap N] [--held-out] [--out DIR]
                                                    the whole stack over generated unknown-map courses
  check --scenario FILE --trajectory FILE [--png out.png]
                                                    independent validity check of a trajectory
  record [--vehicle V | --all] [--duration S] --out FILE.mcap
                                                    record every contract topic to MCAP (docs/formats.md)
  replay FILE.mcap [--rate R] [--loop] [--exclude TOPIC]
                                                    publish a recording again at its recorded pace
  mission FILE [--out DIR]                          fly a mission (autotrans-mission/1) with the whole stack,
                                                    write its report folder (docs/missions.md)
  report FILE.mcap [--mission FILE] [--out DIR]     a mission's report folder made again from its recording
  security identities|governance|permissions NAME [--not-before T] [--not-after T]|subject NAME [--policy FILE]
                                                    DDS-Security documents from config/security.yaml
                                                    (scripts/security-setup signs them; docs/security.md)

Common flags: --vehicle NAME --domain ID --transport default|udp --log-level LEVEL
              --runtime-config FILE (default config/runtime.yaml)
              --security --security-dir DIR --identity NAME (DDS-Security; tools default to
              identity observer, a mission to operator)
)";

}  // namespace

std::string autotrans::cli::executable_dir() {
  char buffer[4096];
  const ssize_t length = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (length <= 0) return ".";
  std::string path(buffer, static_cast<size_t>(length));
  return path.substr(0, path.rfind('/'));
}

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "topic") return autotrans::cli::topic_command(args);
    if (command == "launch") return autotrans::cli::launch_command(args);
    if (command == "doctor") return autotrans::cli::doctor_command(args);
    if (command == "bench") return autotrans::cli::bench_command(args);
    if (command == "sim") return autotrans::cli::sim_command(args);
    if (command == "check") return autotrans::cli::check_command(args);
    if (command == "plan") return autotrans::cli::plan_command(args);
    if (command == "record") return autotrans::cli::record_command(args);
    if (command == "replay") return autotrans::cli::replay_command(args);
    if (command == "mission") return autotrans::cli::mission_command(args);
    if (command == "report") return autotrans::cli::report_command(args);
    if (command == "security") return autotrans::cli::security_command(args);
  } catch (const autotrans::runtime::ConfigError& error) {
    std::fprintf(stderr, "autotrans %s: %s\n", command.c_str(), error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "autotrans %s: %s\n", command.c_str(), error.what());
    return 1;
  }
  std::fprintf(stderr, "autotrans: unknown command '%s'\n\n%s", command.c_str(), kUsage);
  return 2;
}
