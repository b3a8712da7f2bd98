// `autotrans launch FILE`: starts the participants of a launch description, shows
// who is up and at what rate (from their heartbeats), respawns per policy,
// forwards Ctrl-C, and exits non-zero when a required participant dies.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>

#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "commands.hpp"
#include "launch_file.hpp"

namespace autotrans::cli {

using runtime::ConfigError;

namespace {

struct Process {
  LaunchParticipant spec;
  pid_t pid = -1;
  int restarts = 0;
  int last_status = 0;  // exit code, or 128 + signal
  bool finished = false;
  std::chrono::steady_clock::time_point restart_at{};
  bool waiting_restart = false;
};

struct Health {
  msg::Heartbeat last;
  msg::Heartbeat previous;
  std::chrono::steady_clock::time_point last_time{}, previous_time{};
};

pid_t start(const LaunchDescription& launch, const LaunchParticipant& spec) {
  std::vector<std::string> argv_strings{spec.exec};
  argv_strings.insert(argv_strings.end(), spec.args.begin(), spec.args.end());
  for (const auto& file : spec.params) {
    argv_strings.push_back("--params");
    argv_strings.push_back(file);
  }
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);  // its own group: the launcher decides who gets which signal
    if (!launch.vehicle.empty()) setenv("AUTOTRANS_VEHICLE", launch.vehicle.c_str(), 1);
    if (launch.domain_id >= 0) setenv("AUTOTRANS_DOMAIN", std::to_string(launch.domain_id).c_str(), 1);
    for (const auto& [name, value] : spec.env) setenv(name.c_str(), value.c_str(), 1);
    std::vector<char*> argv;
    for (auto& arg : argv_strings) argv.push_back(arg.data());
    argv.push_back(nullptr);
    execv(spec.exec.c_str(), argv.data());
    std::fprintf(stderr, "launch: cannot start %s (%s): %s\n", spec.name.c_str(), spec.exec.c_str(),
                 std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

std::string status_text(int status) {
  if (status >= 128) return "killed by signal " + std::to_string(status - 128);
  return "exit " + std::to_string(status);
}

const char* health_state(msg::ParticipantState state) {
  switch (state) {
    case msg::PARTICIPANT_STARTING: return "starting";
    case msg::PARTICIPANT_RUNNING: return "running";
    case msg::PARTICIPANT_DEGRADED: return "degraded";
    case msg::PARTICIPANT_STOPPING: return "stopping";
  }
  return "?";
}

void print_table(const std::vector<Process>& processes, const std::map<uint32_t, Health>& health, bool tty) {
  std::string out = tty ? "\033[H\033[2J" : "";
  char line[512];
  std::snprintf(line, sizeof(line), "%-16s %8s %-10s %-9s %8s %9s %9s %8s %7s\n", "PARTICIPANT", "PID", "PROCESS",
                "HEALTH", "RESTARTS", "PUB/S", "RECV/S", "REJECTED", "MISSED");
  out += line;
  const auto now = std::chrono::steady_clock::now();
  for (const auto& process : processes) {
    std::string state = process.finished ? status_text(process.last_status)
                                         : (process.waiting_restart ? "respawning" : "up");
    std::string health_column = "-", pub = "-", recv = "-", rejected = "-", missed = "-";
    if (!process.finished && !process.waiting_restart) {
      auto it = health.find(static_cast<uint32_t>(process.pid));
      if (it != health.end()) {
        const Health& h = it->second;
        const bool stale = now - h.last_time > std::chrono::seconds(3);
        health_column = stale ? "silent" : health_state(h.last.state());
        const double dt = std::chrono::duration<double>(h.last_time - h.previous_time).count();
        if (h.previous_time.time_since_epoch().count() != 0 && dt > 0) {
          char number[32];
          std::snprintf(number, sizeof(number), "%.1f",
                        static_cast<double>(h.last.samples_published() - h.previous.samples_published()) / dt);
          pub = number;
          std::snprintf(number, sizeof(number), "%.1f",
                        static_cast<double>(h.last.samples_received() - h.previous.samples_received()) / dt);
          recv = number;
        }
        rejected = std::to_string(h.last.samples_rejected());
        missed = std::to_string(h.last.deadlines_missed());
      } else {
        health_column = "no heartbeat";
      }
    }
    std::snprintf(line, sizeof(line), "%-16s %8d %-10s %-9s %8d %9s %9s %8s %7s\n", process.spec.name.c_str(),
                  process.finished ? 0 : process.pid, state.c_str(), health_column.c_str(), process.restarts,
                  pub.c_str(), recv.c_str(), rejected.c_str(), missed.c_str());
    out += line;
  }
  if (!tty) out += "\n";
  std::fputs(out.c_str(), stdout);
  std::fflush(stdout);
}

void signal_all(std::vector<Process>& processes, int signal_number) {
  for (auto& process : processes)
    if (!process.finished && !process.waiting_restart && process.pid > 0) kill(-process.pid, signal_number);
}

}  // namespace

int launch_command(std::vector<std::string> args) {
  double status_period = 2.0;
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--status-period" && i + 1 < args.size()) {
      status_period = std::stod(args[++i]);
    } else {
      rest.push_back(args[i]);
    }
  }
  auto options = runtime::node_options_from_args("launch", rest);
  if (rest.size() != 1) throw ConfigError("", 0, "FILE", "usage: autotrans launch FILE [--status-period S]");
  // Nothing starts unless the whole file is right.
  const LaunchDescription launch = read_launch_file(rest[0], executable_dir());
  if (!launch.vehicle.empty()) options.vehicle = launch.vehicle;
  if (launch.domain_id >= 0) options.domain_id = launch.domain_id;

  runtime::Node node(options);
  std::mutex health_mutex;
  std::map<uint32_t, Health> health;
  auto subscription = node.subscribe<msg::Heartbeat>("health", runtime::QosProfile::Status,
                                                     [&](const msg::Heartbeat& heartbeat) {
    std::lock_guard<std::mutex> lock(health_mutex);
    Health& h = health[heartbeat.pid()];
    const auto now = std::chrono::steady_clock::now();
    if (h.last_time.time_since_epoch().count() != 0) {
      h.previous = h.last;
      h.previous_time = h.last_time;
    }
    h.last = heartbeat;
    h.last_time = now;
  });

  std::vector<Process> processes;
  for (const auto& spec : launch.participants) {
    Process process;
    process.spec = spec;
    process.pid = start(launch, spec);
    spdlog::info("started {} (pid {})", spec.name, process.pid);
    processes.push_back(std::move(process));
  }

  const bool tty = isatty(STDOUT_FILENO);
  int exit_code = 0;
  auto next_table = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(status_period * 1000));
  bool stopping = false;
  while (!stopping) {
    if (runtime::shutdown_requested()) {
      spdlog::info("stopping all participants");
      break;
    }
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
      for (auto& process : processes) {
        if (process.pid != pid || process.finished || process.waiting_restart) continue;
        process.last_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        const bool failed = process.last_status != 0;
        const bool respawn = (process.spec.respawn == Respawn::Always ||
                              (process.spec.respawn == Respawn::OnFailure && failed)) &&
                             process.restarts < process.spec.max_respawns;
        spdlog::log(failed ? spdlog::level::err : spdlog::level::info, "{} ({}) ended: {}{}", process.spec.name, pid,
                    status_text(process.last_status), respawn ? ", respawning" : "");
        if (respawn) {
          process.waiting_restart = true;
          process.restart_at = std::chrono::steady_clock::now() +
                               std::chrono::milliseconds(static_cast<int64_t>(process.spec.respawn_delay_s * 1000));
        } else {
          process.finished = true;
          if (process.spec.required && failed) {
            spdlog::error("required participant {} died ({}); stopping the launch", process.spec.name,
                          status_text(process.last_status));
            exit_code = 1;
            stopping = true;
          } else if (process.spec.required && process.spec.respawn == Respawn::Always) {
            spdlog::error("required participant {} is out of respawns; stopping the launch", process.spec.name);
            exit_code = 1;
            stopping = true;
          }
        }
      }
    }
    const auto now = std::chrono::steady_clock::now();
    for (auto& process : processes) {
      if (process.waiting_restart && now >= process.restart_at) {
        process.pid = start(launch, process.spec);
        process.restarts++;
        process.waiting_restart = false;
      }
    }
    if (std::all_of(processes.begin(), processes.end(), [](const Process& p) { return p.finished; })) {
      for (const auto& process : processes)
        if (process.last_status != 0) exit_code = 1;
      break;
    }
    if (now >= next_table) {
      std::lock_guard<std::mutex> lock(health_mutex);
      print_table(processes, health, tty);
      next_table = now + std::chrono::milliseconds(static_cast<int64_t>(status_period * 1000));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  // Ask politely, then insist.
  signal_all(processes, SIGINT);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < deadline) {
    bool any = false;
    for (auto& process : processes) {
      if (process.finished || process.waiting_restart || process.pid <= 0) continue;
      int status = 0;
      if (waitpid(process.pid, &status, WNOHANG) == process.pid) {
        process.finished = true;
        process.last_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      } else {
        any = true;
      }
    }
    if (!any) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& process : processes) {
    if (process.finished || process.waiting_restart || process.pid <= 0) continue;
    spdlog::warn("{} did not stop within 5 s; killing it", process.spec.name);
    kill(-process.pid, SIGKILL);
    waitpid(process.pid, nullptr, 0);
  }
  return exit_code;
}

}  // namespace autotrans::cli
