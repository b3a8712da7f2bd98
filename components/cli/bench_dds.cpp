// `autotrans bench dds`: the round trip of a VehicleState between two participants
// in two processes on this machine, next to Cyclone DDS's `ddsperf` ping-pong with a
// payload of the same serialized size.
//
// Ours: this process (ping) re-executes its own binary as `autotrans bench dds --pong`
// (the pong participant). Both use the project runtime (runtime::Node) with the QoS
// profile the contract gives VehicleState (Sensor: best effort, keep last 1) unless
// --qos command (reliable) is asked for. VehicleState is a fixed-size type, so between
// two participants of one host Fast DDS delivers it by data sharing. The pong echoes
// every sample from its receive-thread callback (publish_as_is keeps the seq). The ping
// runs twice: "listener" sends the next ping from the echo's callback, as ddsperf does
// by default, and the RTT is taken there; "thread" publishes from a thread that then
// waits on a condition variable until the echo callback reports that exact header.seq,
// and the RTT is taken after the wake-up (and also when the callback ran).
//
// ddsperf: `ddsperf pong` and `ddsperf ping size N` (one ping outstanding, a new ping
// as soon as the pong arrived; reliable, keep last 1; KS topic whose payload is N
// bytes including its 12-byte fixed part). ddsperf prints, every second, statistics
// of HALF the round trip ((now - source timestamp) / 2); they are doubled here so
// that both columns are round trips.
//
// Both stacks run with the same CPU placement (--pin): in a VM, a wake-up across CPUs
// costs tens of microseconds more than one on the same CPU.
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fastrtps/config.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "commands.hpp"
#include "options.hpp"

extern char** environ;

namespace autotrans::cli {

using runtime::ConfigError;
using Clock = std::chrono::steady_clock;

namespace {

// bench/<session>/ping and bench/<session>/pong, the session being the ping's pid:
// two benchmarks on one domain do not answer each other's samples.
// With DDS-Security (--security) the pair runs as the two identities of the inner
// control path, the simulator bridge ("sim", the ping) and INDI ("indi", the pong), on
// the topics their permissions grant: bench<session>/imu out, bench<session>/motor_command
// back (a vehicle namespace of its own; the payload stays a VehicleState).
std::string ping_topic(const std::string& session, bool secured = false) {
  return secured ? "bench" + session + "/imu" : "bench/" + session + "/ping";
}
std::string pong_topic(const std::string& session, bool secured = false) {
  return secured ? "bench" + session + "/motor_command" : "bench/" + session + "/pong";
}

constexpr const char* kBenchUsage = R"(usage: autotrans bench dds [--samples N] [--warmup N] [--transport default|udp]
                          [--qos command|sensor] [--pin split|same|none]
                          [--no-ddsperf] [--csv FILE] [--domain ID]
                          [--security --security-dir DIR]

Round trip of a VehicleState between this process and a pong participant it
starts (the same binary, `bench dds --pong`), both on the autotrans runtime,
then Cyclone DDS's ddsperf ping/pong with a payload of the same serialized size.
  --samples N    measured round trips (default 10000)
  --warmup N     round trips before those, not counted (default 1000)
  --transport    default: Fast DDS shared memory + UDPv4; udp: UDPv4 only
  --no-ddsperf   skip the ddsperf reference
  --csv FILE     write every measured round trip (us) to FILE
  --pin MODE     split (default): ping process on one CPU, pong on another;
                 same: both on one CPU; none: not pinned. Applies to ddsperf too.
  --qos NAME     sensor (default: best effort, the QoS of VehicleState's topics
                 state and ground_truth; ddsperf then runs with -u) or command
                 (reliable, keep last 4; ddsperf reliable)
  --security     with security-dir (scripts/security-setup): the round trip with
                 DDS-Security off and on, side by side, as the identities sim and
                 indi (docs/security.md); no ddsperf, no thread mode
ddsperf is $AUTOTRANS_DDSPERF when set, else the one on PATH, else /usr/bin/ddsperf.
Exit status: 0 measured (targets are reported, not asserted), 1 could not
measure, 2 bad input.
)";

// ---- argument helpers ----

uint64_t take_count(std::vector<std::string>& args, const std::string& flag, uint64_t fallback, uint64_t min,
                    uint64_t max) {
  const std::string text = take_option(args, flag);
  if (text.empty()) return fallback;
  uint64_t value = 0;
  bool ok = !text.empty() && text.size() <= 12;
  for (char c : text) {
    if (c < '0' || c > '9') {
      ok = false;
      break;
    }
    value = value * 10 + static_cast<uint64_t>(c - '0');
  }
  if (!ok) throw ConfigError("", 0, flag, "expected a whole number, got '" + text + "'");
  if (value < min || value > max)
    throw ConfigError("", 0, flag, "must be between " + std::to_string(min) + " and " + std::to_string(max));
  return value;
}

// ---- statistics ----

struct Stats {
  size_t count = 0;
  double min_us = 0, mean_us = 0, median_us = 0, p90_us = 0, p99_us = 0, max_us = 0;
};

// Nearest-rank percentiles of round trips given in nanoseconds.
Stats summarize(std::vector<int64_t> ns) {
  Stats stats;
  if (ns.empty()) return stats;
  std::sort(ns.begin(), ns.end());
  const size_t n = ns.size();
  auto rank = [&](double q) {
    size_t index = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
    index = std::clamp<size_t>(index, 1, n);
    return static_cast<double>(ns[index - 1]) * 1e-3;
  };
  double sum = 0;
  for (int64_t v : ns) sum += static_cast<double>(v);
  stats.count = n;
  stats.min_us = static_cast<double>(ns.front()) * 1e-3;
  stats.max_us = static_cast<double>(ns.back()) * 1e-3;
  stats.mean_us = sum / static_cast<double>(n) * 1e-3;
  stats.median_us = rank(0.50);
  stats.p90_us = rank(0.90);
  stats.p99_us = rank(0.99);
  return stats;
}

// ---- child processes ----

std::string status_text(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "status " + std::to_string(status);
}

// A child process started with fork+exec, in its own process group (a Ctrl-C on the
// terminal reaches only us; we stop the children), with SIGINT as its parent-death
// signal. The destructor stops it (SIGINT, then SIGKILL after a grace period) and
// reaps it, so no path leaves it behind.
class Child {
 public:
  // stdout_fd/stderr_fd: -1 to inherit ours. cpu: the one CPU it runs on, -1 for ours.
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& env, int stdout_fd, int stderr_fd,
        int cpu) {
    if (argv.empty()) throw std::logic_error("Child: empty argv");
    name_ = argv[0];
    // Everything the child needs is prepared before fork: after it, only
    // async-signal-safe calls (DDS threads may exist in this process).
    std::vector<std::string> argv_copy = argv, env_copy = env;
    std::vector<char*> argv_ptrs, env_ptrs;
    for (auto& a : argv_copy) argv_ptrs.push_back(a.data());
    argv_ptrs.push_back(nullptr);
    for (auto& e : env_copy) env_ptrs.push_back(e.data());
    env_ptrs.push_back(nullptr);
    cpu_set_t cpu_set;
    CPU_ZERO(&cpu_set);
    if (cpu >= 0) CPU_SET(cpu, &cpu_set);
    int report[2];
    if (pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) {
      const int error = errno;
      close(report[0]);
      close(report[1]);
      throw std::runtime_error(std::string("fork: ") + std::strerror(error));
    }
    if (pid == 0) {
      close(report[0]);
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGINT);
      if (getppid() != parent) _exit(127);  // the parent is already gone
      if (cpu >= 0) sched_setaffinity(0, sizeof(cpu_set), &cpu_set);
      if (stdout_fd >= 0) dup2(stdout_fd, STDOUT_FILENO);
      if (stderr_fd >= 0) dup2(stderr_fd, STDERR_FILENO);
      struct sigaction action {};
      action.sa_handler = SIG_DFL;
      sigemptyset(&action.sa_mask);
      sigaction(SIGPIPE, &action, nullptr);
      sigaction(SIGINT, &action, nullptr);
      sigaction(SIGTERM, &action, nullptr);
      execve(argv_ptrs[0], argv_ptrs.data(), env_ptrs.data());
      const int error = errno;
      ssize_t ignored = write(report[1], &error, sizeof(error));
      (void)ignored;
      _exit(127);
    }
    close(report[1]);
    setpgid(pid, pid);  // both sides set it: no race with the first signal
    pid_ = pid;
    int error = 0;
    ssize_t got;
    do {
      got = read(report[0], &error, sizeof(error));
    } while (got < 0 && errno == EINTR);
    close(report[0]);
    if (got == static_cast<ssize_t>(sizeof(error))) {
      waitpid(pid_, nullptr, 0);
      reaped_ = true;
      throw std::runtime_error("cannot execute " + name_ + ": " + std::strerror(error));
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(std::chrono::seconds(3)); }

  pid_t pid() const { return pid_; }

  bool running() {
    if (reaped_) return false;
    int status = 0;
    const pid_t got = waitpid(pid_, &status, WNOHANG);
    if (got == pid_) {
      reaped_ = true;
      status_ = status;
      return false;
    }
    return true;
  }

  // Waits for the child to exit by itself; false on timeout.
  bool wait_for(std::chrono::nanoseconds timeout, bool stop_on_shutdown) {
    const auto end = Clock::now() + timeout;
    while (running()) {
      if (Clock::now() >= end) return false;
      if (stop_on_shutdown && runtime::shutdown_requested()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  // SIGINT, then SIGKILL when it has not exited within `grace`; reaps it. Returns the
  // wait status.
  int stop(std::chrono::nanoseconds grace) {
    if (!running()) return status_;
    kill(pid_, SIGINT);
    if (!wait_for(grace, false)) {
      std::fprintf(stderr, "bench: %s (pid %d) did not stop within %.1f s after SIGINT; killing it\n", name_.c_str(),
                   static_cast<int>(pid_), std::chrono::duration<double>(grace).count());
      kill(pid_, SIGKILL);
      int status = 0;
      while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      reaped_ = true;
      status_ = status;
      killed_ = true;
    }
    return status_;
  }

  int status() const { return status_; }
  bool killed() const { return killed_; }

 private:
  std::string name_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  bool killed_ = false;
  int status_ = 0;
};

// A file under $TMPDIR (or /tmp), removed by the destructor.
class TempFile {
 public:
  explicit TempFile(const std::string& stem) {
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/autotrans-bench-" + stem + "-XXXXXX";
    fd_ = mkstemp(pattern.data());
    if (fd_ < 0) throw std::runtime_error("cannot create a temporary file " + pattern + ": " + std::strerror(errno));
    path_ = pattern;
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) close(fd_);
    if (!path_.empty()) unlink(path_.c_str());
  }
  int fd() const { return fd_; }
  std::string read_all() const {
    std::ifstream file(path_);
    std::stringstream text;
    text << file.rdbuf();
    return text.str();
  }

 private:
  int fd_ = -1;
  std::string path_;
};

std::string self_executable() {
  char buffer[4096];
  const ssize_t length = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (length <= 0) return "/proc/self/exe";
  return std::string(buffer, static_cast<size_t>(length));
}

std::vector<std::string> current_environment(const std::string& drop_prefix = "") {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    std::string entry(*e);
    if (!drop_prefix.empty() && entry.rfind(drop_prefix, 0) == 0) continue;
    env.push_back(entry);
  }
  return env;
}

std::optional<std::string> find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path && *path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  if (access(("/usr/bin/" + name).c_str(), X_OK) == 0) return "/usr/bin/" + name;
  return std::nullopt;
}

// $AUTOTRANS_DDSPERF when set (a path; nothing there means "not installed"), else
// ddsperf on PATH, else /usr/bin/ddsperf.
std::optional<std::string> ddsperf_program() {
  if (const char* path = std::getenv("AUTOTRANS_DDSPERF")) {
    if (access(path, X_OK) == 0) return std::string(path);
    return std::nullopt;
  }
  return find_program("ddsperf");
}

// ---- machine ----

struct Machine {
  std::string cpu = "unknown CPU";
  int logical_cpus = 0;
  int usable_cpus = 0;
  std::string kernel;
  std::string load;
};

Machine describe_machine() {
  Machine machine;
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  bool have_model = false;
  while (std::getline(cpuinfo, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    std::string value = line.substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.erase(value.begin());
    if (key == "processor") machine.logical_cpus++;
    if (key == "model name" && !have_model) {
      machine.cpu = value;
      have_model = true;
    }
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) machine.usable_cpus = CPU_COUNT(&set);
  utsname name{};
  if (uname(&name) == 0) machine.kernel = std::string(name.sysname) + " " + name.release + " " + name.machine;
  std::ifstream loadavg("/proc/loadavg");
  double l1 = 0, l5 = 0, l15 = 0;
  if (loadavg >> l1 >> l5 >> l15) {
    char text[64];
    std::snprintf(text, sizeof(text), "%.2f %.2f %.2f", l1, l5, l15);
    machine.load = text;
  }
  return machine;
}

// CPU time of the whole machine against that of the processes measured: what else
// ran during a measurement (a benchmark on a shared machine must say so).
struct CpuSample {
  uint64_t busy = 0, steal = 0, total = 0;  // /proc/stat jiffies
  double self_s = 0, children_s = 0;        // getrusage: us, and our reaped children
  Clock::time_point at{};
};

CpuSample cpu_sample() {
  CpuSample sample;
  std::ifstream stat("/proc/stat");
  std::string label;
  uint64_t user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  if (stat >> label >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal && label == "cpu") {
    sample.busy = user + nice + system + irq + softirq;
    sample.steal = steal;
    sample.total = user + nice + system + idle + iowait + irq + softirq + steal;
  }
  auto seconds = [](const rusage& usage) {
    return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
  };
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) sample.self_s = seconds(usage);
  if (getrusage(RUSAGE_CHILDREN, &usage) == 0) sample.children_s = seconds(usage);
  sample.at = Clock::now();
  return sample;
}

struct CpuUse {
  double others_cpus = 0;  // CPUs kept busy by processes other than the measured ones
  double steal_percent = 0;
  bool valid = false;
};

CpuUse cpu_use(const CpuSample& from, const CpuSample& to) {
  CpuUse use;
  const double elapsed = std::chrono::duration<double>(to.at - from.at).count();
  const long hz = sysconf(_SC_CLK_TCK);
  if (elapsed <= 0 || hz <= 0 || to.total <= from.total) return use;
  const double busy_s = static_cast<double>(to.busy - from.busy) / static_cast<double>(hz);
  const double measured_s = (to.self_s - from.self_s) + (to.children_s - from.children_s);
  use.others_cpus = std::max(0.0, busy_s - measured_s) / elapsed;
  use.steal_percent = 100.0 * static_cast<double>(to.steal - from.steal) / static_cast<double>(to.total - from.total);
  use.valid = true;
  return use;
}

// ---- placement ----

// Where the ping and pong processes run; the same for our stack and for ddsperf.
// In a VM a wake-up across CPUs costs far more than one on the same CPU, and an
// unpinned run lands on either at the scheduler's whim: pinning makes runs comparable.
struct Placement {
  std::string mode;  // split, same, none
  int ping_cpu = -1, pong_cpu = -1;
  std::string describe() const {
    if (ping_cpu < 0) return "not pinned (the scheduler places every thread)";
    if (ping_cpu == pong_cpu) return "ping and pong processes both on CPU " + std::to_string(ping_cpu);
    return "ping process on CPU " + std::to_string(ping_cpu) + ", pong process on CPU " + std::to_string(pong_cpu);
  }
};

Placement make_placement(const std::string& mode) {
  Placement placement;
  placement.mode = mode;
  if (mode == "none") return placement;
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
      if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  if (cpus.empty()) {
    placement.mode = "none";
    return placement;
  }
  placement.ping_cpu = cpus[0];
  placement.pong_cpu = mode == "split" && cpus.size() > 1 ? cpus[1] : cpus[0];
  return placement;
}

// Pins the calling thread (and the threads it creates later) to one CPU; restores
// the previous affinity when destroyed.
class ScopedPin {
 public:
  explicit ScopedPin(int cpu) {
    if (cpu < 0 || sched_getaffinity(0, sizeof(saved_), &saved_) != 0) return;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    active_ = sched_setaffinity(0, sizeof(set), &set) == 0;
  }
  ScopedPin(const ScopedPin&) = delete;
  ScopedPin& operator=(const ScopedPin&) = delete;
  ~ScopedPin() {
    if (active_) sched_setaffinity(0, sizeof(saved_), &saved_);
  }

 private:
  cpu_set_t saved_{};
  bool active_ = false;
};

// ---- the sample ----

msg::VehicleState bench_sample() {
  msg::VehicleState sample;
  sample.header().frame_id("world");
  sample.quad_position().x(1.0);
  sample.quad_position().y(-2.0);
  sample.quad_position().z(3.5);
  sample.quad_velocity().x(0.25);
  sample.quad_attitude().w(1.0);
  sample.payload_position().z(2.5);
  sample.cable_direction().z(-1.0);
  return sample;
}

// CDR size of the sample on the wire, with and without the 4-byte encapsulation header.
uint32_t serialized_size(const msg::VehicleState& sample) {
  msg::VehicleStatePubSubType type;
  msg::VehicleState copy = sample;
  copy.header().seq(1);
  copy.header().stamp_ns(1);
  return type.getSerializedSizeProvider(&copy)();
}

// ---- our measurement ----

struct Ours {
  bool ok = false;
  std::string failure;
  std::vector<int64_t> rtt_ns;       // woken ping thread
  std::vector<int64_t> callback_ns;  // echo callback on the receive thread (thread mode only)
  bool listener = false;              // pings sent from the echo callback
  uint64_t timeouts = 0;
  double seconds = 0;  // warm-up + measurement
  size_t extra_readers = 0;
  CpuUse cpu;  // from the pong's start to its exit
};

// What the echo callback and the measuring thread share. Thread mode: the callback
// records the echo and wakes the thread, which sends the next ping. Listener mode (as
// ddsperf's default): the callback itself records the round trip and sends the next
// ping, the thread only watches for lost samples.
struct EchoBox {
  std::mutex mutex;
  std::condition_variable cv;
  uint64_t seq = 0;
  Clock::time_point at{};
  // Listener mode only.
  bool listener = false;
  std::shared_ptr<runtime::Publisher<msg::VehicleState>> ping;
  msg::VehicleState sample;
  uint64_t expected = 0;       // seq of the ping in flight
  Clock::time_point sent{};    // when it was published
  uint64_t answered = 0;       // echoes of pings in flight, priming included
  uint64_t wanted = 0;         // stop after this many
  uint64_t skipped = 0;        // the first ones (priming, warm-up) are not recorded
  std::vector<int64_t>* rtts = nullptr;

  // Publishes the next ping; the caller holds `mutex`.
  bool send_locked() {
    sample.header().stamp_ns(0);  // stamped by the publisher, as in every participant
    expected = ping->last_seq() + 1;
    sent = Clock::now();
    return ping->publish(sample);
  }
  // The echo callback in listener mode (a Fast DDS receive thread).
  void on_echo_listener(uint64_t echo_seq, Clock::time_point now) {
    std::lock_guard<std::mutex> lock(mutex);
    if (echo_seq != expected || answered >= wanted) return;
    ++answered;
    if (answered > skipped) rtts->push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(now - sent).count());
    if (answered < wanted) send_locked();
    cv.notify_one();  // progress, for the watchdog; cheap when nobody waits
  }
};

Ours measure_ours(const runtime::NodeOptions& options, runtime::QosProfile qos, const std::string& session,
                  const Placement& placement, uint64_t samples, uint64_t warmup,
                  const std::vector<std::string>& pong_argv, bool listener) {
  Ours result;
  result.listener = listener;
  const CpuSample cpu_start = cpu_sample();
  ScopedPin pin(placement.ping_cpu);  // every DDS thread of ours inherits it
  // The pong first, while this process has no DDS threads yet.
  Child pong(pong_argv, current_environment(), -1, -1, placement.pong_cpu);
  auto fail = [&](const std::string& why) {
    result.ok = false;
    result.failure = why;
    const bool was_running = pong.running();
    const int status = pong.stop(std::chrono::seconds(3));
    if (was_running && (pong.killed() || !WIFEXITED(status) || WEXITSTATUS(status) != 0))
      result.failure += " (then the pong participant ended: " + status_text(status) + ")";
    return result;
  };

  EchoBox box;  // before the node: its callback must not outlive the box
  box.listener = listener;
  box.sample = bench_sample();
  runtime::Node node(options);
  auto ping = node.publisher<msg::VehicleState>(ping_topic(session, options.security), qos);
  box.ping = ping;
  auto echo = node.subscribe<msg::VehicleState>(pong_topic(session, options.security), qos,
                                                [&box](const msg::VehicleState& sample) {
                                                  const auto now = Clock::now();
                                                  if (box.listener) return box.on_echo_listener(sample.header().seq(), now);
                                                  {
                                                    // A late echo of an older sample never
                                                    // overwrites the newer one.
                                                    std::lock_guard<std::mutex> lock(box.mutex);
                                                    if (sample.header().seq() <= box.seq) return;
                                                    box.seq = sample.header().seq();
                                                    box.at = now;
                                                  }
                                                  box.cv.notify_one();
                                                });

  // Matching both ways: the pong's reader of bench/ping, its writer of bench/pong.
  const auto match_end = Clock::now() + std::chrono::seconds(20);
  while (ping->matched() < 1 || echo->matched() < 1) {
    if (runtime::shutdown_requested()) return fail("interrupted");
    if (!pong.running()) return fail("the pong participant exited before matching: " + status_text(pong.status()));
    if (Clock::now() >= match_end)
      return fail("the pong participant did not match within 20 s (writer matched " +
                  std::to_string(ping->matched()) + ", reader matched " + std::to_string(echo->matched()) + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  result.extra_readers = ping->matched() > 1 ? ping->matched() - 1 : 0;
  result.rtt_ns.reserve(samples);
  result.callback_ns.reserve(samples);
  constexpr uint64_t kMaxTimeouts = 5;

  if (listener) {
    // One priming echo (a writer can match before the other side's reader has matched
    // it), then warm-up and measured round trips, all sent from the callback. A ping
    // without an echo for 200 ms (priming) or 1 s is replaced by a new one from here.
    std::unique_lock<std::mutex> lock(box.mutex);
    // Stopping the pong (in fail) waits for it; the echo callback must not block on us.
    const auto bail = [&](const std::string& why) {
      lock.unlock();
      return fail(why);
    };
    box.rtts = &result.rtt_ns;
    box.skipped = 1 + warmup;
    box.wanted = 1 + warmup + samples;
    const auto prime_end = Clock::now() + std::chrono::seconds(10);
    std::chrono::steady_clock::time_point started{};
    while (box.answered < box.wanted) {
      if (runtime::shutdown_requested()) return bail("interrupted");
      if (!pong.running()) return bail("the pong participant exited: " + status_text(pong.status()));
      const uint64_t before = box.answered;
      if (before == 0 && Clock::now() >= prime_end) return bail("no echo came back within 10 s of matching");
      if (before == 0 && !box.send_locked()) return bail("the ping could not be published");
      const auto patience = before == 0 ? std::chrono::milliseconds(200) : std::chrono::milliseconds(1000);
      if (box.cv.wait_for(lock, patience, [&] { return box.answered != before; })) {
        if (before == 0) started = Clock::now();
        continue;
      }
      if (before == 0) continue;  // priming: try again
      if (++result.timeouts >= kMaxTimeouts)
        return bail(std::to_string(result.timeouts) + " samples got no echo within 1 s");
      if (!box.send_locked()) return bail("the ping could not be published");
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  } else {
    msg::VehicleState sample = bench_sample();
    // Sends one sample and waits for its echo. The RTT is taken right after the wait
    // returns in this thread; the callback's time is kept too.
    auto exchange = [&](std::chrono::nanoseconds timeout, int64_t* rtt, int64_t* at_callback) {
      sample.header().stamp_ns(0);  // stamped by the publisher, as in every participant
      const uint64_t expected = ping->last_seq() + 1;
      const auto start = Clock::now();
      if (!ping->publish(sample)) return false;
      std::unique_lock<std::mutex> lock(box.mutex);
      if (!box.cv.wait_until(lock, start + timeout, [&] { return box.seq == expected; })) return false;
      const auto woke = Clock::now();
      *rtt = std::chrono::duration_cast<std::chrono::nanoseconds>(woke - start).count();
      *at_callback = std::chrono::duration_cast<std::chrono::nanoseconds>(box.at - start).count();
      return true;
    };

    // Priming: a writer can match before the other side's reader has matched it, so
    // repeat until one echo made it back (then both directions deliver).
    int64_t rtt = 0, at_callback = 0;
    const auto prime_end = Clock::now() + std::chrono::seconds(10);
    while (!exchange(std::chrono::milliseconds(200), &rtt, &at_callback)) {
      if (runtime::shutdown_requested()) return fail("interrupted");
      if (!pong.running()) return fail("the pong participant exited: " + status_text(pong.status()));
      if (Clock::now() >= prime_end) return fail("no echo came back within 10 s of matching");
    }

    const auto started = Clock::now();
    for (uint64_t i = 0; i < warmup + samples;) {
      if (runtime::shutdown_requested()) return fail("interrupted");
      if (!exchange(std::chrono::seconds(1), &rtt, &at_callback)) {
        ++result.timeouts;
        if (!pong.running()) return fail("the pong participant exited: " + status_text(pong.status()));
        if (result.timeouts >= kMaxTimeouts)
          return fail(std::to_string(result.timeouts) + " samples got no echo within 1 s");
        continue;  // a new sample (new seq) replaces the lost one
      }
      if (i >= warmup) {
        result.rtt_ns.push_back(rtt);
        result.callback_ns.push_back(at_callback);
      }
      ++i;
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  }

  const int status = pong.stop(std::chrono::seconds(5));
  if (pong.killed() || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    std::fprintf(stderr, "bench: the pong participant did not exit cleanly: %s\n", status_text(status).c_str());
  result.cpu = cpu_use(cpu_start, cpu_sample());
  result.ok = true;
  return result;
}

// The pong participant (internal mode): echoes every sample of bench/<session>/ping on
// bench/<session>/pong.
int run_pong(const runtime::NodeOptions& options, runtime::QosProfile qos, const std::string& session) {
  const pid_t parent = getppid();
  runtime::Node node(options);
  auto echo = node.publisher<msg::VehicleState>(pong_topic(session, options.security), qos);
  auto ping = node.subscribe<msg::VehicleState>(
      ping_topic(session, options.security), qos, [echo](const msg::VehicleState& sample) { echo->publish_as_is(sample); });
  while (!runtime::shutdown_requested() && getppid() == parent)
    runtime::wait_for_shutdown(std::chrono::milliseconds(100));
  return 0;
}

// ---- ddsperf ----

struct Ddsperf {
  bool ran = false;
  std::string mode;     // "listener" or "waitset" (the ping side's triggering)
  std::string note;     // why it did not run, or warnings
  Stats rtt;            // round trips (twice what ddsperf prints), weighted over the kept intervals
  size_t intervals = 0; // per-second lines kept
  std::string raw;      // ddsperf ping's output
  CpuUse cpu;
};

struct DdsperfLine {
  double mean = 0, min = 0, p50 = 0, p90 = 0, p99 = 0, max = 0;
  double count = 0;
};

// Parses "[pid] T  host:pid size S mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N".
std::optional<DdsperfLine> parse_ddsperf_line(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  for (std::string token; in >> token;) tokens.push_back(token);
  std::map<std::string, double> values;
  for (size_t i = 0; i + 1 < tokens.size(); ++i) {
    const std::string& key = tokens[i];
    if (key != "mean" && key != "min" && key != "50%" && key != "90%" && key != "99%" && key != "max" &&
        key != "cnt")
      continue;
    std::string value = tokens[i + 1];
    if (key != "cnt") {
      if (value.size() < 3 || value.compare(value.size() - 2, 2, "us") != 0) return std::nullopt;
      value.resize(value.size() - 2);
    }
    try {
      size_t used = 0;
      const double number = std::stod(value, &used);
      if (used != value.size()) return std::nullopt;
      values[key] = number;
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  for (const char* key : {"mean", "min", "50%", "90%", "99%", "max", "cnt"})
    if (!values.count(key)) return std::nullopt;
  DdsperfLine parsed;
  parsed.mean = values["mean"];
  parsed.min = values["min"];
  parsed.p50 = values["50%"];
  parsed.p90 = values["90%"];
  parsed.p99 = values["99%"];
  parsed.max = values["max"];
  parsed.count = values["cnt"];
  return parsed;
}

const char* kCycloneConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "</General></Domain></CycloneDDS>";

Ddsperf measure_ddsperf(const std::string& program, int domain, uint32_t size, int seconds, const std::string& mode,
                        bool best_effort, const Placement& placement) {
  Ddsperf result;
  result.mode = mode;
  const CpuSample cpu_start = cpu_sample();
  std::vector<std::string> env = current_environment("CYCLONEDDS_URI=");
  env.push_back(std::string("CYCLONEDDS_URI=") + kCycloneConfig);
  TempFile pong_out("ddsperf-pong"), ping_out("ddsperf-ping");
  const std::string domain_text = std::to_string(domain);
  // The pong always echoes from its listener (as ours does from its callback).
  std::vector<std::string> pong_argv{program, "-i", domain_text, "-D", std::to_string(seconds + 30)};
  std::vector<std::string> ping_argv{program, "-i", domain_text, "-D", std::to_string(seconds),
                                     "-Qminmatch:1", "-Qinitwait:10"};
  if (best_effort) {
    pong_argv.push_back("-u");
    ping_argv.push_back("-u");
  }
  pong_argv.push_back("pong");
  for (const char* word : {"ping", "size"}) ping_argv.push_back(word);
  ping_argv.push_back(std::to_string(size));
  Child pong(pong_argv, env, pong_out.fd(), pong_out.fd(), placement.pong_cpu);
  if (mode == "waitset") ping_argv.push_back("waitset");
  Child ping(ping_argv, env, ping_out.fd(), ping_out.fd(), placement.ping_cpu);
  const bool finished = ping.wait_for(std::chrono::seconds(seconds + 20), true);
  if (!finished) {
    ping.stop(std::chrono::seconds(3));
    pong.stop(std::chrono::seconds(3));
    result.note = runtime::shutdown_requested() ? "interrupted" : "ddsperf ping did not finish in time";
    return result;
  }
  const int ping_status = ping.status();
  const int pong_status = pong.stop(std::chrono::seconds(5));
  result.cpu = cpu_use(cpu_start, cpu_sample());
  result.raw = ping_out.read_all();
  if (!WIFEXITED(ping_status) || WEXITSTATUS(ping_status) != 0)
    result.note = "ddsperf ping: " + status_text(ping_status);
  if (pong.killed() || !WIFEXITED(pong_status) || WEXITSTATUS(pong_status) != 0)
    result.note += std::string(result.note.empty() ? "" : "; ") + "ddsperf pong: " + status_text(pong_status);

  std::vector<DdsperfLine> lines;
  std::istringstream in(result.raw);
  for (std::string line; std::getline(in, line);)
    if (auto parsed = parse_ddsperf_line(line)) lines.push_back(*parsed);
  if (lines.empty()) {
    if (result.note.empty()) result.note = "ddsperf printed no round-trip statistics";
    return result;
  }
  // The first interval includes discovery and start-up: it is the warm-up.
  if (lines.size() > 1) lines.erase(lines.begin());
  double total = 0;
  Stats& s = result.rtt;
  s.min_us = lines.front().min * 2;
  s.max_us = lines.front().max * 2;
  for (const auto& line : lines) {
    total += line.count;
    s.mean_us += line.mean * line.count;
    s.median_us += line.p50 * line.count;
    s.p90_us += line.p90 * line.count;
    s.p99_us += line.p99 * line.count;
    s.min_us = std::min(s.min_us, line.min * 2);
    s.max_us = std::max(s.max_us, line.max * 2);
  }
  if (total <= 0) {
    result.note = "ddsperf counted no round trips";
    return result;
  }
  // Weighted by count; doubled: ddsperf prints half round trips.
  s.mean_us = s.mean_us / total * 2;
  s.median_us = s.median_us / total * 2;
  s.p90_us = s.p90_us / total * 2;
  s.p99_us = s.p99_us / total * 2;
  s.count = static_cast<size_t>(total);
  result.intervals = lines.size();
  result.ran = true;
  return result;
}

// ---- output ----

std::string cpu_text(const CpuUse& use) {
  if (!use.valid) return "?";
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f", use.others_cpus);
  return text;
}

void print_row(const std::string& label, const Stats& s, const CpuUse& cpu) {
  std::printf("  %-40s %8.1f %8.1f %8.1f %9.1f %8zu %7s\n", label.c_str(), s.median_us, s.p90_us, s.p99_us, s.max_us,
              s.count, cpu_text(cpu).c_str());
}

bool write_csv(const std::string& path, const Ours& listener, const Ours& thread) {
  std::ofstream out(path);
  if (!out) return false;
  out << "sample,listener_rtt_us,thread_rtt_us,thread_rtt_at_callback_us\n";
  char line[128];
  const size_t rows = std::max(listener.rtt_ns.size(), thread.rtt_ns.size());
  auto us = [](const std::vector<int64_t>& values, size_t i) {
    return i < values.size() ? static_cast<double>(values[i]) * 1e-3 : std::nan("");
  };
  for (size_t i = 0; i < rows; ++i) {
    std::snprintf(line, sizeof(line), "%zu,%.3f,%.3f,%.3f\n", i + 1, us(listener.rtt_ns, i), us(thread.rtt_ns, i),
                  us(thread.callback_ns, i));
    out << line;
  }
  return static_cast<bool>(out);
}

// The pong participant's command line: this binary in --pong mode with the ping's
// runtime settings (with security, as the identity indi).
std::vector<std::string> pong_arguments(const runtime::NodeOptions& options, const std::string& qos_name,
                                        const std::string& session, const std::string& runtime_config) {
  std::vector<std::string> argv{self_executable(), "bench", "dds", "--pong", "--session", session,
                                "--qos", qos_name,
                                "--domain", std::to_string(options.domain_id),
                                "--transport", options.transport,
                                "--vehicle", options.vehicle,
                                "--log-level", options.log_level};
  if (!runtime_config.empty()) argv.insert(argv.end(), {"--runtime-config", runtime_config});
  if (options.security)
    argv.insert(argv.end(), {"--security", "--security-dir", options.security_dir, "--identity", "indi"});
  return argv;
}

// `bench dds --security`: the listener round trip with security off and on, side by
// side in one run (the same machine state, the same placement), and their ratio.
int bench_dds_security(const runtime::NodeOptions& secured, runtime::QosProfile qos, const std::string& qos_name,
                       const std::string& session, const std::string& runtime_config, uint64_t samples,
                       uint64_t warmup, const Placement& placement) {
  runtime::NodeOptions plain = secured;
  plain.security = false;
  const Machine machine = describe_machine();
  std::printf("DDS round trip of autotrans::msg::VehicleState, DDS-Security off and on (%s)\n", secured.security_dir.c_str());
  std::printf("machine:   %s, %d logical CPUs (%d usable), %s, load average %s\n", machine.cpu.c_str(),
              machine.logical_cpus, machine.usable_cpus, machine.kernel.c_str(), machine.load.c_str());
  std::printf("placement: %s (--pin %s)\n", placement.describe().c_str(), placement.mode.c_str());
  std::printf("off:       topics %s and %s\n", ping_topic(session).c_str(), pong_topic(session).c_str());
  std::printf("on:        identities sim (ping) and indi (pong), topics %s and %s; protection as the\n"
              "           directory's governance says (%s/governance.xml; data sharing off)\n",
              ping_topic(session, true).c_str(), pong_topic(session, true).c_str(), secured.security_dir.c_str());
  std::printf("           Fast DDS %s, %s, QoS %s; %llu round trips after %llu warm-up each, the ping's\n"
              "           next sample sent from the echo's callback (\"listener\")\n",
              FASTRTPS_VERSION_STR, secured.transport == "udp" ? "UDPv4 only" : "shared memory + UDPv4",
              qos_name.c_str(), static_cast<unsigned long long>(samples), static_cast<unsigned long long>(warmup));
  std::fflush(stdout);
  std::vector<Ours> runs;
  for (const runtime::NodeOptions* options : {static_cast<const runtime::NodeOptions*>(&plain), &secured}) {
    const auto pong_argv = pong_arguments(*options, qos_name, session, runtime_config);
    runs.push_back(measure_ours(*options, qos, session, placement, samples, warmup, pong_argv, true));
    if (!runs.back().ok) {
      std::fprintf(stderr, "autotrans bench: the round trip with security %s could not be measured: %s\n",
                   options->security ? "on" : "off", runs.back().failure.c_str());
      return 1;
    }
    if (runtime::shutdown_requested()) return 1;
  }
  const Stats off = summarize(runs[0].rtt_ns), on = summarize(runs[1].rtt_ns);
  std::printf("\nround trip, us                               median      p90      p99       max  samples  bg CPU\n");
  print_row("security off", off, runs[0].cpu);
  print_row("security on", on, runs[1].cpu);
  std::printf("\nsecurity on / off: median %.2fx, p99 %.2fx\n", on.median_us / off.median_us, on.p99_us / off.p99_us);
  if ((runs[0].cpu.valid && runs[0].cpu.others_cpus > 0.1) || (runs[1].cpu.valid && runs[1].cpu.others_cpus > 0.1))
    std::printf("warning:  other processes were busy during the measurement: the figures are inflated\n");
  std::fflush(stdout);
  return 0;
}

int bench_dds(std::vector<std::string> args) {
  if (take_flag(args, "-h") || take_flag(args, "--help")) {
    std::fputs(kBenchUsage, stdout);
    return 0;
  }
  const bool pong_mode = take_flag(args, "--pong");
  std::string session = take_option(args, "--session");
  if (pong_mode && session.empty()) throw ConfigError("", 0, "--session", "the pong mode needs the ping's session");
  if (session.empty()) session = std::to_string(getpid());
  const std::string runtime_config = [&] {
    auto it = std::find(args.begin(), args.end(), "--runtime-config");
    return it != args.end() && it + 1 != args.end() ? *(it + 1) : std::string();
  }();
  const uint64_t samples = take_count(args, "--samples", 10000, 1, 100000000);
  const uint64_t warmup = take_count(args, "--warmup", 1000, 0, 100000000);
  const bool no_ddsperf = take_flag(args, "--no-ddsperf");
  const std::string csv = take_option(args, "--csv");
  const std::string qos_name = [&] {
    std::string name = take_option(args, "--qos");
    return name.empty() ? std::string("sensor") : name;
  }();
  if (qos_name != "command" && qos_name != "sensor")
    throw ConfigError("", 0, "--qos", "expected command (reliable) or sensor (best effort), got '" + qos_name + "'");
  const runtime::QosProfile qos = *runtime::qos_from_string(qos_name);
  std::string pin_mode = take_option(args, "--pin");
  if (pin_mode.empty()) pin_mode = "split";
  if (pin_mode != "split" && pin_mode != "same" && pin_mode != "none")
    throw ConfigError("", 0, "--pin", "expected split, same or none, got '" + pin_mode + "'");
  const bool best_effort = qos == runtime::QosProfile::Sensor;
  auto options = runtime::node_options_from_args(pong_mode ? "bench-pong" : "bench-ping", args, pong_mode ? "indi" : "sim");
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument; see autotrans bench dds --help");
  // Round trips are wall-clock measurements; simulated time and lockstep do not apply.
  options.clock = runtime::ClockSource::Wall;
  options.lockstep = false;
  runtime::install_shutdown_handlers();
  if (pong_mode) return run_pong(options, qos, session);
  if (options.security) return bench_dds_security(options, qos, qos_name, session, runtime_config, samples, warmup,
                                                  make_placement(pin_mode));

  const std::string transport_text =
      options.transport == "udp"
          ? "Fast DDS " FASTRTPS_VERSION_STR ", UDPv4 only (--transport udp)"
          : "Fast DDS " FASTRTPS_VERSION_STR
            ", builtin transports: shared memory + UDPv4 (one host: data over shared memory)";
  const Machine machine = describe_machine();
  const msg::VehicleState sample = bench_sample();
  const uint32_t wire_size = serialized_size(sample);
  const uint32_t payload_size = wire_size > 4 ? wire_size - 4 : wire_size;  // without the encapsulation header
  const Placement placement = make_placement(pin_mode);
  const std::string qos_text =
      best_effort ? "QoS sensor (best effort, keep last 1)" : "QoS command (reliable, keep last 4)";
  std::optional<std::string> program;
  if (!no_ddsperf) program = ddsperf_program();

  std::printf("DDS round trip of autotrans::msg::VehicleState (%u bytes serialized: CDR %u + 4-byte encapsulation)\n",
              wire_size, payload_size);
  std::printf("machine:   %s, %d logical CPUs (%d usable), %s, load average %s\n", machine.cpu.c_str(),
              machine.logical_cpus, machine.usable_cpus, machine.kernel.c_str(), machine.load.c_str());
  std::printf("placement: %s (--pin %s; the same for ddsperf)\n", placement.describe().c_str(),
              placement.mode.c_str());
  std::printf("ours:      %s\n"
              "           %s, topics %s and %s, domain %d\n"
              "           %llu round trips after %llu warm-up, twice: \"listener\" sends the next ping from the\n"
              "           echo's callback (a Fast DDS receive thread), as ddsperf's default does; \"thread\" has\n"
              "           a thread publish, then wait on a condition variable that the echo's callback signals.\n"
              "           The pong echoes from its callback.\n",
              transport_text.c_str(), qos_text.c_str(), ping_topic(session).c_str(), pong_topic(session).c_str(),
              options.domain_id, static_cast<unsigned long long>(samples), static_cast<unsigned long long>(warmup));
  if (program)
    std::printf("ddsperf:   %s: Cyclone DDS, UDPv4 on lo (CYCLONEDDS_URI selects lo; Cyclone's shared\n"
                "           memory is off), KS topic of %u bytes, %s, keep last 1. The pong echoes from its\n"
                "           listener; the ping sends the next ping from its listener (\"listener\", ddsperf's\n"
                "           default) or from a thread woken by a waitset (\"waitset\"). ddsperf prints half round\n"
                "           trips each second: shown doubled, count-weighted over the seconds after the first.\n",
                program->c_str(), payload_size, best_effort ? "best effort (-u)" : "reliable");
  std::fflush(stdout);

  const auto pong_argv = pong_arguments(options, qos_name, session, runtime_config);
  const Ours ours = measure_ours(options, qos, session, placement, samples, warmup, pong_argv, true);
  const Ours threaded = ours.ok && !runtime::shutdown_requested()
                            ? measure_ours(options, qos, session, placement, samples, warmup, pong_argv, false)
                            : Ours{};
  for (const Ours* run : {&ours, &threaded})
    if (!run->ok) {
      std::fprintf(stderr, "autotrans bench: our round trip (%s) could not be measured: %s\n",
                   run->listener ? "listener" : "thread", run->failure.c_str());
      return 1;
    }
  for (const Ours* run : {&ours, &threaded})
    if (run->extra_readers > 0)
      std::printf("warning:  %zu more reader(s) of %s took part\n", run->extra_readers, ping_topic(session).c_str());
  const Stats our_stats = summarize(ours.rtt_ns);
  const Stats thread_stats = summarize(threaded.rtt_ns);
  const Stats thread_callback_stats = summarize(threaded.callback_ns);
  if (!csv.empty() && !write_csv(csv, ours, threaded))
    std::fprintf(stderr, "autotrans bench: cannot write %s\n", csv.c_str());

  std::vector<Ddsperf> references;
  std::string ddsperf_note;
  if (no_ddsperf) {
    ddsperf_note = "ddsperf: skipped (--no-ddsperf)";
  } else if (!program) {
    ddsperf_note = "ddsperf: NOT FOUND (Debian package cyclonedds-tools): no reference measurement";
  } else {
    // About as many round trips as ours, plus the first second that is dropped.
    const int seconds = std::max(4, static_cast<int>(std::ceil(std::max(ours.seconds, threaded.seconds))) + 2);
    for (const char* mode : {"listener", "waitset"}) {
      if (runtime::shutdown_requested()) break;
      try {
        references.push_back(
            measure_ddsperf(*program, options.domain_id, payload_size, seconds, mode, best_effort, placement));
      } catch (const std::exception& error) {
        Ddsperf failed;
        failed.mode = mode;
        failed.note = error.what();
        references.push_back(failed);
      }
    }
  }

  std::printf("\nround trip, us                               median      p90      p99       max  samples  bg CPU\n");
  print_row("ours, ping listener (the figure)", our_stats, ours.cpu);
  print_row("ours, ping thread", thread_stats, threaded.cpu);
  print_row("ours, ping thread, timed at the callback", thread_callback_stats, threaded.cpu);
  for (const auto& reference : references) {
    if (reference.ran)
      print_row("ddsperf, ping " + reference.mode, reference.rtt, reference.cpu);
    else
      std::printf("  ddsperf, ping %s: no result: %s\n", reference.mode.c_str(), reference.note.c_str());
  }
  if (!ddsperf_note.empty()) std::printf("  %s\n", ddsperf_note.c_str());
  std::printf("  (bg CPU: CPUs kept busy by other processes during that measurement; hypervisor steal %.1f%%)\n",
              ours.cpu.steal_percent);
  for (const Ours* run : {&ours, &threaded})
    if (run->timeouts > 0)
      std::printf("note:     %llu of our samples (%s) got no echo within 1 s and were replaced by new ones\n",
                  static_cast<unsigned long long>(run->timeouts), run->listener ? "listener" : "thread");
  for (const auto& reference : references)
    if (reference.ran && !reference.note.empty())
      std::printf("note:     ddsperf ping %s: %s\n", reference.mode.c_str(), reference.note.c_str());
  if ((ours.cpu.valid && ours.cpu.others_cpus > 0.1) || (threaded.cpu.valid && threaded.cpu.others_cpus > 0.1))
    std::printf("warning:  other processes were busy during our measurement: the figures are inflated\n");

  // Like against like: our listener mode against ddsperf's listener, our thread mode
  // against ddsperf's waitset (a thread woken per echo).
  auto find_reference = [&](const char* mode) -> const Ddsperf* {
    for (const auto& r : references)
      if (r.ran && r.mode == mode && r.rtt.median_us > 0) return &r;
    return nullptr;
  };
  const Ddsperf* reference = find_reference("listener");
  const bool under_100 = our_stats.median_us < 100.0;
  std::printf("\ntargets (reported, not asserted), on the listener figures:\n");
  std::printf("  our median under 100 us:            %-8s (%.1f us)\n", under_100 ? "met" : "NOT met",
              our_stats.median_us);
  if (reference) {
    const double ratio = our_stats.median_us / reference->rtt.median_us;
    std::printf("  median within 2x of ddsperf:        %-8s (ours/ddsperf = %.2f; %.1f us vs %.1f us)\n",
                ratio <= 2.0 ? "met" : "NOT met", ratio, our_stats.median_us, reference->rtt.median_us);
  } else {
    std::printf("  median within 2x of ddsperf:        not evaluated (no ddsperf result)\n");
  }
  if (const Ddsperf* waitset = find_reference("waitset"))
    std::printf("  for reference, ours thread / ddsperf waitset: %.2f (%.1f us vs %.1f us)\n",
                thread_stats.median_us / waitset->rtt.median_us, thread_stats.median_us, waitset->rtt.median_us);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int bench_command(std::vector<std::string> args) {
  if (args.empty())
    throw ConfigError("", 0, "bench", "expected dds, planning, control, envelope or missions (autotrans bench dds --help)");
  const std::string what = args[0];
  args.erase(args.begin());
  if (what == "dds") return bench_dds(args);
  if (what == "planning") return bench_planning(args);
  if (what == "control") return bench_control(args);
  if (what == "envelope") return bench_envelope(args);
  if (what == "missions") return bench_missions(args);
  if (what == "-h" || what == "--help") {
    std::fputs(kBenchUsage, stdout);
    return 0;
  }
  throw ConfigError("", 0, what, "unknown benchmark; expected dds, planning, control, envelope or missions");
}

}  // namespace autotrans::cli
