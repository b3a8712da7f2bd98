// `autotrans launch FILE`: starts the participants of a launch description, shows
// who is up and at what rate (from their heartbeats), respawns per policy,
// forwards Ctrl-C, and exits non-zero when a required participant dies. However the
// launcher ends, its participants end with it (docs/launch.md).
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string_view>

#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "commands.hpp"
#include "launch_file.hpp"

extern char** environ;

namespace autotrans::cli {

using runtime::ConfigError;

namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kStopGrace = std::chrono::seconds(5);

std::chrono::milliseconds milliseconds(double seconds) {
  return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
}

// Restarts of one participant for broken DDS-Security links before its exit counts as
// a failure: a link that stays broken this often is not Fast DDS's start-up race.
constexpr int kMaxRelinks = 5;

struct Process {
  LaunchParticipant spec;
  pid_t pid = -1;  // also its process group
  int restarts = 0;
  int relinks = 0;      // restarts for a broken DDS-Security link (secure_links.hpp)
  int last_status = 0;  // exit code, or 128 + signal
  bool finished = false;
  Clock::time_point started_at{};
  Clock::time_point restart_at{};
  bool waiting_restart = false;
  RespawnBackoff backoff;
  bool running() const { return !finished && !waiting_restart && pid > 0; }
};

struct Health {
  msg::Heartbeat last;
  msg::Heartbeat previous;
  Clock::time_point last_time{}, previous_time{};
};

// The heartbeats seen, by pid. Receive threads write it until the launcher's node is gone
// (the node's own last heartbeat arrives from the node's destructor): it must outlive the node.
struct HealthTable {
  std::mutex mutex;
  std::map<uint32_t, Health> by_pid;
};

// ---- starting a participant ----

// Everything the child needs between fork and exec, made before fork: the launcher has
// Fast DDS threads, and a lock one of them holds (malloc's, the logger's) stays held
// forever in the child, so the child may only make async-signal-safe calls.
struct ExecImage {
  std::string path;
  std::vector<std::string> argv_strings, env_strings;
  std::vector<char*> argv, envp;
};

ExecImage exec_image(const LaunchDescription& launch, const LaunchParticipant& spec) {
  ExecImage image;
  image.path = spec.exec;
  image.argv_strings.push_back(spec.exec);
  image.argv_strings.insert(image.argv_strings.end(), spec.args.begin(), spec.args.end());
  for (const auto& file : spec.params) {
    image.argv_strings.push_back("--params");
    image.argv_strings.push_back(file);
  }
  std::map<std::string, std::string> overrides;
  // A supervised participant may end to be started again (secure_links.hpp).
  overrides["AUTOTRANS_SUPERVISED"] = "1";
  if (!launch.vehicle.empty()) overrides["AUTOTRANS_VEHICLE"] = launch.vehicle;
  if (launch.domain_id >= 0) overrides["AUTOTRANS_DOMAIN"] = std::to_string(launch.domain_id);
  if (launch.security) {
    overrides["AUTOTRANS_SECURITY"] = *launch.security ? "true" : "false";
    // Each participant is its own identity (its name in config/security.yaml).
    if (*launch.security) overrides["AUTOTRANS_SECURITY_DIR"] = launch.security_dir;
    overrides["AUTOTRANS_IDENTITY"] = "";
  }
  for (const auto& [name, value] : spec.env) overrides[name] = value;
  for (char** entry = environ; *entry; ++entry) {
    const std::string variable = *entry;
    if (!overrides.count(variable.substr(0, variable.find('=')))) image.env_strings.push_back(variable);
  }
  for (const auto& [name, value] : overrides) image.env_strings.push_back(name + "=" + value);
  for (auto& arg : image.argv_strings) image.argv.push_back(arg.data());
  image.argv.push_back(nullptr);
  for (auto& variable : image.env_strings) image.envp.push_back(variable.data());
  image.envp.push_back(nullptr);
  return image;
}

// The child's side, async-signal-safe calls only. The launcher's descriptors (its DDS
// sockets, shared-memory segments and their lock files) are closed: in a participant they
// would keep the launcher's ports and locks alive after the launcher. `report_fd` (close-on-
// exec) carries errno to the launcher if exec fails.
[[noreturn]] void exec_child(const ExecImage& image, pid_t launcher, int report_fd, int fd_limit) {
  setpgid(0, 0);  // its own group: the launcher decides who gets which signal
  // However the launcher ends, SIGKILL included, the participant gets SIGHUP, on which it
  // stops through its destructors and removes its shared memory. The kernel sends it each
  // time the child's parent thread ends, so a dying launcher with many threads may send it
  // several times: SIGHUP, unlike SIGTERM, never makes a participant exit at once.
  prctl(PR_SET_PDEATHSIG, SIGHUP);
  if (getppid() != launcher) _exit(128 + SIGHUP);  // the launcher died before prctl
  // Handlers run the launcher's code, and ignored signals would stay ignored after exec
  // (the launcher ignores SIGPIPE).
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  for (int signal_number = 1; signal_number < NSIG; ++signal_number)
    sigaction(signal_number, &default_action, nullptr);
  constexpr int kReportFd = 3;
  if (report_fd != kReportFd) {
    dup2(report_fd, kReportFd);
    fcntl(kReportFd, F_SETFD, FD_CLOEXEC);
  }
#ifdef SYS_close_range
  if (syscall(SYS_close_range, kReportFd + 1, ~0U, 0) != 0)
#endif
    for (int fd = kReportFd + 1; fd < fd_limit; ++fd) close(fd);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  execve(image.path.c_str(), image.argv.data(), image.envp.data());
  const int error = errno;
  ssize_t ignored = write(kReportFd, &error, sizeof(error));
  (void)ignored;
  _exit(127);
}

pid_t start(const ExecImage& image, const std::string& name) {
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0)
    throw std::runtime_error("cannot start " + name + ": pipe: " + std::strerror(errno));
  const pid_t launcher = getpid();
  const long open_max = sysconf(_SC_OPEN_MAX);
  const int fd_limit = open_max > 0 && open_max < INT_MAX ? static_cast<int>(open_max) : 65536;
  // No signal handler may run in the child before its dispositions are reset.
  sigset_t all, previous;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &previous);
  const pid_t pid = fork();
  if (pid == 0) exec_child(image, launcher, report[1], fd_limit);
  const int fork_error = errno;
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  close(report[1]);
  if (pid < 0) {
    close(report[0]);
    throw std::runtime_error("cannot start " + name + ": fork: " + std::strerror(fork_error));
  }
  setpgid(pid, pid);  // as the child does: whichever runs first, the group exists before any kill
  int exec_error = 0;
  ssize_t got;
  do {
    got = read(report[0], &exec_error, sizeof(exec_error));  // 0 bytes: exec succeeded
  } while (got < 0 && errno == EINTR);
  close(report[0]);
  if (got == static_cast<ssize_t>(sizeof(exec_error)))
    spdlog::error("cannot start {} ({}): {}", name, image.path, std::strerror(exec_error));
  return pid;
}

// ---- the shared memory participants leave ----

// Fast DDS's /dev/shm files: segments and ports ("fastrtps_port7410"), each with a lock
// file ("…_el") and for ports a semaphore ("sem.…_mutex"); data-sharing pools.
bool is_dds_shm_file(const std::string& name) {
  return name.rfind("fastrtps_", 0) == 0 || name.rfind("sem.fastrtps_", 0) == 0 ||
         name.rfind("fast_datasharing", 0) == 0;
}

// The segment a file belongs to: its lock file and semaphore go with it.
std::string segment_of(std::string name) {
  if (name.rfind("sem.", 0) == 0) name.erase(0, 4);
  for (const std::string suffix : {"_el", "_mutex"})
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      name.erase(name.size() - suffix.size());
  return name;
}

// Adds the segments of the /dev/shm files process `pid` has mapped or open.
void add_segments_of_process(const std::string& pid, std::set<std::string>& segments) {
  constexpr std::string_view kShm = "/dev/shm/";
  std::ifstream maps("/proc/" + pid + "/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find(kShm);
    if (at == std::string::npos) continue;
    const std::string name = line.substr(at + kShm.size());
    if (is_dds_shm_file(name)) segments.insert(segment_of(name));
  }
  const std::string fd_dir = "/proc/" + pid + "/fd";
  if (DIR* fds = opendir(fd_dir.c_str())) {
    while (dirent* fd = readdir(fds)) {
      char target[512];
      const ssize_t length = readlink((fd_dir + "/" + fd->d_name).c_str(), target, sizeof(target) - 1);
      if (length <= static_cast<ssize_t>(kShm.size()) || std::string_view(target, kShm.size()) != kShm) continue;
      const std::string name(target + kShm.size(), static_cast<size_t>(length) - kShm.size());
      if (is_dds_shm_file(name)) segments.insert(segment_of(name));
    }
    closedir(fds);
  }
}

// Calls `visit(pid, process group)` for every process.
template <class Visit>
void for_each_process(Visit visit) {
  DIR* proc = opendir("/proc");
  if (!proc) return;
  while (dirent* entry = readdir(proc)) {
    if (entry->d_name[0] < '0' || entry->d_name[0] > '9') continue;
    std::ifstream stat(std::string("/proc/") + entry->d_name + "/stat");
    std::string text;
    std::getline(stat, text);
    // "pid (comm) state ppid pgrp ...": comm may hold spaces and parentheses.
    const auto close_paren = text.rfind(')');
    if (close_paren == std::string::npos) continue;
    char state = 0;
    long parent = 0, group = 0;
    if (std::sscanf(text.c_str() + close_paren + 1, " %c %ld %ld", &state, &parent, &group) != 3) continue;
    visit(std::string(entry->d_name), static_cast<pid_t>(group));
  }
  closedir(proc);
}

// Which segments the participants use. One that ends through its destructors removes its
// own files; one killed with SIGKILL (after the grace, or at a second Ctrl-C) or crashed
// cannot, so the launcher notes its participants' segments while they run and at its end
// removes the files of those no process uses any more.
class SharedMemoryLedger {
 public:
  void note_process(pid_t pid) { add_segments_of_process(std::to_string(pid), segments_); }
  // Every process of the group, the participant's own children too (just before SIGKILL).
  void note_group(pid_t group) {
    for_each_process([&](const std::string& pid, pid_t pgrp) {
      if (pgrp == group) add_segments_of_process(pid, segments_);
    });
  }
  // Returns the number of files removed.
  size_t remove_unused() const {
    if (segments_.empty()) return 0;
    std::set<std::string> in_use;
    for_each_process([&](const std::string& pid, pid_t) { add_segments_of_process(pid, in_use); });
    DIR* dir = opendir("/dev/shm");
    if (!dir) return 0;
    size_t removed = 0;
    while (dirent* entry = readdir(dir)) {
      const std::string name = entry->d_name;
      if (!is_dds_shm_file(name)) continue;
      const std::string segment = segment_of(name);
      if (segments_.count(segment) && !in_use.count(segment)) removed += unlink(("/dev/shm/" + name).c_str()) == 0;
    }
    closedir(dir);
    return removed;
  }

 private:
  std::set<std::string> segments_;
};

// ---- status ----

std::string status_text(int status) {
  if (status >= 128) return "killed by signal " + std::to_string(status - 128);
  return "exit " + std::to_string(status);
}

int exit_status(int wait_status) {
  return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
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
  const auto now = Clock::now();
  for (const auto& process : processes) {
    std::string state = process.finished ? status_text(process.last_status)
                                         : (process.waiting_restart ? "respawning" : "up");
    std::string health_column = "-", pub = "-", recv = "-", rejected = "-", missed = "-";
    if (process.running()) {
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

// ---- running and stopping ----

class Launch {
 public:
  Launch(const LaunchDescription& launch, SharedMemoryLedger& ledger) : launch_(launch), ledger_(ledger) {}
  // Whatever ended the launch (an exception included), no participant outlives it.
  ~Launch() { stop(); }

  // Starts every participant, then supervises them until the launch ends; returns the exit code.
  int run(double status_period_s, HealthTable& health);
  // Ask politely (SIGINT), then insist (SIGKILL): after kStopGrace, or at once on a
  // further signal to the launcher.
  void stop();

 private:
  void start_process(Process& process);
  void reap();
  void kill_group(Process& process, const char* why);

  const LaunchDescription& launch_;
  SharedMemoryLedger& ledger_;
  std::vector<Process> processes_;
  int exit_code_ = 0;
  bool ending_ = false;
  bool stopped_ = false;
};

void Launch::start_process(Process& process) {
  process.pid = start(exec_image(launch_, process.spec), process.spec.name);
  process.started_at = Clock::now();
  process.waiting_restart = false;
}

void Launch::reap() {
  int status = 0;
  pid_t pid;
  while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
    for (auto& process : processes_) {
      if (process.pid != pid || !process.running()) continue;
      process.last_status = exit_status(status);
      if (process.last_status == runtime::kRelinkExitCode && process.relinks < kMaxRelinks && !ending_) {
        // It ended to renew a DDS-Security link that never authenticated: at once, and
        // not counted against its respawns (it did not fail).
        process.relinks++;
        spdlog::warn("{} ({}) ended to renew a DDS-Security link: starting it again ({} of at most {})",
                     process.spec.name, pid, process.relinks, kMaxRelinks);
        start_process(process);
        continue;
      }
      const bool failed = process.last_status != 0;
      const bool respawn = (process.spec.respawn == Respawn::Always ||
                            (process.spec.respawn == Respawn::OnFailure && failed)) &&
                           process.restarts < process.spec.max_respawns;
      if (respawn) {
        const double ran_s = std::chrono::duration<double>(Clock::now() - process.started_at).count();
        const double delay_s = process.backoff.next_delay_s(process.spec.respawn_delay_s, ran_s);
        spdlog::log(failed ? spdlog::level::err : spdlog::level::info, "{} ({}) ended: {}, respawning in {:g} s",
                    process.spec.name, pid, status_text(process.last_status), delay_s);
        process.waiting_restart = true;
        process.restart_at = Clock::now() + milliseconds(delay_s);
        continue;
      }
      spdlog::log(failed ? spdlog::level::err : spdlog::level::info, "{} ({}) ended: {}", process.spec.name, pid,
                  status_text(process.last_status));
      process.finished = true;
      if (process.spec.required && failed) {
        spdlog::error("required participant {} died ({}); stopping the launch", process.spec.name,
                      status_text(process.last_status));
        exit_code_ = 1;
        ending_ = true;
      } else if (process.spec.required && process.spec.respawn == Respawn::Always) {
        spdlog::error("required participant {} is out of respawns; stopping the launch", process.spec.name);
        exit_code_ = 1;
        ending_ = true;
      }
    }
  }
}

int Launch::run(double status_period_s, HealthTable& health) {
  for (const auto& spec : launch_.participants) {
    if (runtime::shutdown_requested()) return exit_code_;
    Process process;
    process.spec = spec;
    processes_.push_back(process);  // before the start: stop() must know every child
    start_process(processes_.back());
    spdlog::info("started {} (pid {})", spec.name, processes_.back().pid);
  }
  const bool tty = isatty(STDOUT_FILENO);
  auto next_table = Clock::now() + milliseconds(status_period_s);
  auto next_ledger = Clock::now();
  while (!ending_) {
    if (runtime::shutdown_requested()) {
      spdlog::info("stopping all participants");
      break;
    }
    reap();
    const auto now = Clock::now();
    for (auto& process : processes_) {
      if (process.waiting_restart && now >= process.restart_at && !ending_) {
        start_process(process);
        process.restarts++;
      }
    }
    if (std::all_of(processes_.begin(), processes_.end(), [](const Process& p) { return p.finished; })) {
      for (const auto& process : processes_)
        if (process.last_status != 0) exit_code_ = 1;
      break;
    }
    if (now >= next_ledger) {
      for (const auto& process : processes_)
        if (process.running()) ledger_.note_process(process.pid);
      next_ledger = now + std::chrono::milliseconds(500);
    }
    if (now >= next_table) {
      std::lock_guard<std::mutex> lock(health.mutex);
      print_table(processes_, health.by_pid, tty);
      next_table = now + milliseconds(status_period_s);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return exit_code_;
}

// True while any process of the group exists (a zombie leader included).
bool group_alive(pid_t group) { return kill(-group, 0) == 0 || errno == EPERM; }

void Launch::kill_group(Process& process, const char* why) {
  spdlog::warn("{} {}; killing it", process.spec.name, why);
  ledger_.note_group(process.pid);  // its files stay behind: the launcher removes them
  kill(-process.pid, SIGKILL);
  if (!process.running()) return;  // only the participant's own children were left
  int status = 0;
  while (waitpid(process.pid, &status, 0) < 0 && errno == EINTR) {
  }
  process.finished = true;
  process.last_status = exit_status(status);
}

void Launch::stop() {
  if (stopped_) return;
  stopped_ = true;
  // The signal that asked for the stop (if one did) was the polite request; any further one insists.
  const int patience = std::min(runtime::shutdown_signals(), 1);
  const auto insisted = [patience] { return runtime::shutdown_signals() > patience; };
  std::vector<Process*> stopping;
  for (auto& process : processes_) {
    if (!process.running()) continue;
    kill(-process.pid, SIGINT);
    stopping.push_back(&process);
  }
  // Done when the participant and whatever it started in its group are gone.
  const auto deadline = Clock::now() + kStopGrace;
  while (Clock::now() < deadline && !insisted()) {
    bool any = false;
    for (Process* process : stopping) {
      int status = 0;
      if (process->running() && waitpid(process->pid, &status, WNOHANG) == process->pid) {
        process->finished = true;
        process->last_status = exit_status(status);
      }
      any = any || process->running() || group_alive(process->pid);
    }
    if (!any) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (Process* process : stopping)
    if (process->running() || group_alive(process->pid))
      kill_group(*process, insisted() ? "is still running at the second signal" : "did not stop within 5 s");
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
  // The launcher's own node reads heartbeats only (one a second per participant): UDP
  // carries them, and a launcher killed with SIGKILL then leaves nothing in /dev/shm, not
  // even its share of a port its participants use, which would keep that port's files.
  const bool transport_given = std::find(rest.begin(), rest.end(), "--transport") != rest.end();
  auto options = runtime::node_options_from_args("launch", rest, "observer");
  if (!transport_given) options.transport = "udp";
  if (rest.size() != 1) throw ConfigError("", 0, "FILE", "usage: autotrans launch FILE [--status-period S]");
  // Nothing starts unless the whole file is right.
  LaunchDescription launch = read_launch_file(rest[0], executable_dir());
  if (!launch.vehicle.empty()) options.vehicle = launch.vehicle;
  if (launch.domain_id >= 0) options.domain_id = launch.domain_id;
  if (launch.security) {
    // The launcher reads its participants' heartbeats: it is secured with them.
    options.security = *launch.security;
    if (!launch.security_dir.empty()) options.security_dir = launch.security_dir;
    runtime::resolve_security(options, "observer");
    launch.security_dir = options.security_dir;
  }

  // A second Ctrl-C must not end the launcher before its participants.
  runtime::set_second_signal(runtime::SecondSignal::Count);
  SharedMemoryLedger ledger;
  std::shared_ptr<spdlog::logger> log;
  std::exception_ptr failure;
  int exit_code = 1;
  {
    HealthTable health;  // before the node, which calls back into it until destroyed
    runtime::Node node(options);
    log = spdlog::default_logger();  // the node's logger, dropped with it
    auto subscription = node.subscribe<msg::Heartbeat>("health", runtime::QosProfile::Status,
                                                       [&health](const msg::Heartbeat& heartbeat) {
      std::lock_guard<std::mutex> lock(health.mutex);
      Health& h = health.by_pid[heartbeat.pid()];
      const auto now = Clock::now();
      // A participant's change of state is published at once, between its periodic
      // heartbeats: the rates are taken over at least half a second, not over the few
      // milliseconds between such a heartbeat and the one before it.
      if (h.last_time.time_since_epoch().count() != 0 &&
          (h.previous_time.time_since_epoch().count() == 0 || now - h.last_time >= std::chrono::milliseconds(500))) {
        h.previous = h.last;
        h.previous_time = h.last_time;
      }
      h.last = heartbeat;
      h.last_time = now;
    });
    Launch running(launch, ledger);
    try {
      exit_code = running.run(status_period, health);
    } catch (...) {
      failure = std::current_exception();
    }
    running.stop();
  }
  // After the node: until then a segment the launcher shared was in use.
  if (const size_t removed = ledger.remove_unused())
    log->info("removed {} shared-memory file(s) the stopped participants left in /dev/shm", removed);
  if (failure) std::rethrow_exception(failure);
  return exit_code;
}

}  // namespace autotrans::cli
