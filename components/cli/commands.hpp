// Subcommands of the `autotrans` tool. Each takes its arguments after the
// subcommand name and returns the process exit code: 0 success, 1 a failure the
// command found (a dead participant, a failed check), 2 bad input.
#pragma once

#include <string>
#include <vector>

namespace autotrans::cli {

int topic_command(std::vector<std::string> args);
int launch_command(std::vector<std::string> args);
int doctor_command(std::vector<std::string> args);
int bench_command(std::vector<std::string> args);
int sim_command(std::vector<std::string> args);
int check_command(std::vector<std::string> args);
int plan_command(std::vector<std::string> args);
int bench_planning(std::vector<std::string> args);
int bench_control(std::vector<std::string> args);
int bench_envelope(std::vector<std::string> args);
int bench_missions(std::vector<std::string> args);
int record_command(std::vector<std::string> args);
int replay_command(std::vector<std::string> args);
int mission_command(std::vector<std::string> args);
int report_command(std::vector<std::string> args);
int security_command(std::vector<std::string> args);

// Path of the running executable's directory (participants are looked up there).
std::string executable_dir();

}  // namespace autotrans::cli
