// `autotrans doctor [--fix]`: checks what a participant needs and says what to do
// about each problem: packages, configuration, leftover shared-memory files, the
// loopback interface, discovery plus a round trip between two participants, and
// writers and readers on the domain whose QoS cannot match.
#include <dirent.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "commands.hpp"
#include "discovery.hpp"

namespace autotrans::cli {

namespace {

struct Report {
  int problems = 0;
  void ok(const std::string& what) { std::printf("  ok    %s\n", what.c_str()); }
  void problem(const std::string& what, const std::string& fix) {
    ++problems;
    std::printf("  FAIL  %s\n        fix: %s\n", what.c_str(), fix.c_str());
  }
};

// The Debian packages the project builds and runs with (scripts/setup installs them).
const std::vector<std::string> kPackages = {
    "libfastrtps-dev", "libfastcdr-dev", "fastddsgen", "libeigen3-dev", "coinor-libipopt-dev", "liboctomap-dev",
    "libopencv-dev", "libspdlog-dev", "libyaml-cpp-dev", "libgtest-dev", "cyclonedds-dev", "cyclonedds-tools"};

bool package_installed(const std::string& name) {
  const std::string command = "dpkg-query -W -f='${Status}' " + name + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return false;
  char buffer[256] = {};
  const size_t length = fread(buffer, 1, sizeof(buffer) - 1, pipe);
  pclose(pipe);
  return std::string(buffer, length).find("install ok installed") != std::string::npos;
}

void check_packages(Report& report) {
  std::string missing;
  for (const auto& name : kPackages)
    if (!package_installed(name)) missing += " " + name;
  if (missing.empty()) {
    report.ok("Debian packages installed (" + std::to_string(kPackages.size()) + ")");
  } else {
    report.problem("missing packages:" + missing, "run scripts/setup (as root), or apt-get install" + missing);
  }
}

void check_config(Report& report) {
  const std::string path = runtime::config_dir() + "/runtime.yaml";
  try {
    runtime::Params params(runtime::runtime_schema());
    params.load_file(path);
    report.ok("configuration " + path);
  } catch (const runtime::ConfigError& error) {
    report.problem(std::string("configuration: ") + error.what(), "correct the file at the line given");
  }
}

// Every /dev/shm file that some process has mapped or open.
std::set<std::string> shm_files_in_use() {
  std::set<std::string> used;
  DIR* proc = opendir("/proc");
  if (!proc) return used;
  while (dirent* entry = readdir(proc)) {
    if (entry->d_name[0] < '0' || entry->d_name[0] > '9') continue;
    std::ifstream maps(std::string("/proc/") + entry->d_name + "/maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) used.insert(line.substr(at + 9, line.find(' ', at) - at - 9));
    }
    const std::string fd_dir = std::string("/proc/") + entry->d_name + "/fd";
    if (DIR* fds = opendir(fd_dir.c_str())) {
      while (dirent* fd = readdir(fds)) {
        char target[512];
        const ssize_t length = readlink((fd_dir + "/" + fd->d_name).c_str(), target, sizeof(target) - 1);
        if (length > 9 && std::string(target, 9) == "/dev/shm/")
          used.insert(std::string(target + 9, static_cast<size_t>(length - 9)));
      }
      closedir(fds);
    }
  }
  closedir(proc);
  return used;
}

void check_shared_memory(Report& report, bool fix) {
  DIR* dir = opendir("/dev/shm");
  if (!dir) {
    report.problem("/dev/shm is not readable", "mount a tmpfs on /dev/shm");
    return;
  }
  std::vector<std::string> dds_files;
  while (dirent* entry = readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.rfind("fastrtps_", 0) == 0 || name.rfind("fast_datasharing", 0) == 0 || name.rfind("sem.fastrtps_", 0) == 0)
      dds_files.push_back(name);
  }
  closedir(dir);
  const std::set<std::string> used = shm_files_in_use();
  std::vector<std::string> stale;
  for (const auto& name : dds_files) {
    // A lock file ("_el") belongs to its segment: stale when the segment is.
    std::string base = name;
    if (base.size() > 3 && base.compare(base.size() - 3, 3, "_el") == 0) base = base.substr(0, base.size() - 3);
    if (base.rfind("sem.", 0) == 0) {
      // A port's named mutex (sem.fastrtps_portN_mutex) is opened only while used: it
      // belongs to its port segment, stale when that is.
      base = base.substr(4);
      if (base.size() > 6 && base.compare(base.size() - 6, 6, "_mutex") == 0) base = base.substr(0, base.size() - 6);
    }
    if (!used.count(name) && !used.count(base)) stale.push_back(name);
  }
  if (stale.empty()) {
    report.ok("no leftover Fast DDS shared-memory files (" + std::to_string(dds_files.size()) + " in use)");
    return;
  }
  if (fix) {
    size_t removed = 0;
    for (const auto& name : stale) removed += unlink(("/dev/shm/" + name).c_str()) == 0;
    report.ok("removed " + std::to_string(removed) + " leftover shared-memory file(s) of dead participants");
    return;
  }
  report.problem(std::to_string(stale.size()) + " leftover shared-memory file(s) in /dev/shm no process uses (" +
                     stale.front() + (stale.size() > 1 ? ", ..." : "") + "), left by a killed participant",
                 "autotrans doctor --fix removes exactly those");
}

void check_loopback(Report& report) {
  // Ask the kernel (SIOCGIFFLAGS): /sys may show another network namespace.
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ifreq request{};
  std::strncpy(request.ifr_name, "lo", IFNAMSIZ - 1);
  const bool known = fd >= 0 && ioctl(fd, SIOCGIFFLAGS, &request) == 0;
  if (fd >= 0) close(fd);
  if (!known) {
    report.problem("no loopback interface", "ip link set lo up");
    return;
  }
  const unsigned flags = static_cast<unsigned>(request.ifr_flags);
  if (!(flags & IFF_UP)) report.problem("loopback interface is down", "ip link set lo up (as root)");
  if (!(flags & IFF_MULTICAST))
    report.problem("loopback has no MULTICAST flag: DDS discovery between local processes may fail",
                   "ip link set lo multicast on (as root)");
  if ((flags & IFF_UP) && (flags & IFF_MULTICAST)) report.ok("loopback up with multicast");
}

// Two participants over UDP only (no shared memory, no intra-process shortcut):
// discovery and a reliable round trip on a private topic.
void check_discovery(Report& report, const runtime::NodeOptions& base, double timeout_s) {
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(eprosima::fastrtps::LibrarySettingsAttributes{});
  auto settings = eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);

  const std::string ping_topic = "doctor/" + std::to_string(getpid()) + "/ping";
  const std::string pong_topic = "doctor/" + std::to_string(getpid()) + "/pong";
  for (const std::string transport : {"udp", "default"}) {
    runtime::NodeOptions a = base, b = base;
    a.name = "doctor-a";
    b.name = "doctor-b";
    a.transport = b.transport = transport;
    a.log_level = b.log_level = "warn";
    // The loopback check is of the transports; the doctor's own pair needs no identities.
    a.security = b.security = false;
    const auto start = std::chrono::steady_clock::now();
    // Before the nodes: their receive threads may still call back while this scope ends.
    std::mutex mutex;
    std::condition_variable cv;
    uint64_t echoed = 0;
    runtime::Node node_a(a);
    runtime::Node node_b(b);
    auto pong_publisher = node_b.publisher<msg::Goal>(pong_topic, runtime::QosProfile::Command);
    auto echo = node_b.subscribe<msg::Goal>(ping_topic, runtime::QosProfile::Command, [pong_publisher](const msg::Goal& goal) {
      msg::Goal copy = goal;
      pong_publisher->publish_as_is(copy);
    });
    auto ping_publisher = node_a.publisher<msg::Goal>(ping_topic, runtime::QosProfile::Command);
    auto replies = node_a.subscribe<msg::Goal>(pong_topic, runtime::QosProfile::Command, [&](const msg::Goal& goal) {
      std::lock_guard<std::mutex> lock(mutex);
      echoed = goal.header().seq();
      cv.notify_all();
    });
    const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
    const bool matched = ping_publisher->wait_for_matched(1, timeout) && pong_publisher->wait_for_matched(1, timeout);
    const double discovery_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const std::string label = transport == "udp" ? "UDP" : "shared memory + UDP";
    if (!matched) {
      report.problem("two participants did not discover each other over " + label + " within " +
                         std::to_string(timeout_s) + " s (domain " + std::to_string(base.domain_id) + ")",
                     "check the loopback line above; a firewall dropping UDP 7400-7500 on lo; "
                     "a different ROS_DISCOVERY_SERVER or FASTRTPS_DEFAULT_PROFILES_FILE in the environment");
      continue;
    }
    // A writer matches its reader before or after the reader matches the writer; a
    // volatile sample sent in between is not delivered (with data sharing it is never
    // repaired). So ping every 200 ms until one echo came back, then time one more.
    msg::Goal goal;
    goal.payload_position().x(1.0);
    const auto give_up = std::chrono::steady_clock::now() + timeout;
    bool primed = false;
    while (!primed && std::chrono::steady_clock::now() < give_up) {
      ping_publisher->publish(goal);
      std::unique_lock<std::mutex> lock(mutex);
      primed = cv.wait_for(lock, std::chrono::milliseconds(200), [&] { return echoed != 0; });
    }
    bool answered = false;
    double rtt_us = 0.0;
    if (primed) {
      const uint64_t expected = ping_publisher->last_seq() + 1;
      const auto sent = std::chrono::steady_clock::now();
      ping_publisher->publish(goal);
      std::unique_lock<std::mutex> lock(mutex);
      answered = cv.wait_for(lock, timeout, [&] { return echoed == expected; });
      rtt_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - sent).count();
    }
    char text[200];
    if (answered) {
      std::snprintf(text, sizeof(text), "discovery over %s in %.0f ms, one round trip %.0f us", label.c_str(),
                    discovery_ms, rtt_us);
      report.ok(text);
    } else {
      report.problem("participants matched over " + label + " but a sample did not come back",
                     "look for a full /dev/shm (df -h /dev/shm) or dropped packets on lo");
    }
  }
}

// Every writer and reader on the domain, for a pair that cannot match: a volatile or
// best-effort writer against a lockstep reader (reliable, transient local) finds the
// reader and never delivers a sample; both sides only log it.
void check_qos(Report& report, const runtime::NodeOptions& base, double listen_s) {
  runtime::NodeOptions options = base;
  options.name = "doctor-qos";
  options.log_level = "warn";
  DiscoveryListener listener;  // before the node: it calls back until the node is gone
  options.participant_listener = &listener;
  runtime::Node node(options);
  runtime::wait_for_shutdown(std::chrono::milliseconds(static_cast<int64_t>(listen_s * 1000)));
  const auto topics = listener.snapshot();
  const auto conflicts = qos_conflicts(topics, options.vehicle + "/" + options.name);
  size_t endpoints = 0;
  for (const auto& [name, topic] : topics) endpoints += topic.writers.size() + topic.readers.size();
  if (conflicts.empty()) {
    report.ok("no incompatible QoS among " + std::to_string(endpoints) + " endpoints on " +
              std::to_string(topics.size()) + " topics (domain " + std::to_string(base.domain_id) + ")");
    return;
  }
  constexpr size_t kShown = 8;
  for (size_t i = 0; i < conflicts.size() && i < kShown; ++i) {
    const QosConflict& c = conflicts[i];
    report.problem("incompatible QoS (" + c.policy + ") on '" + c.topic + "': the writer of " + describe(c.writer) +
                       " cannot reach the reader of " + describe(c.reader) + "; nothing flows between them",
                   "publish with the reader's QoS: lockstep readers are reliable and transient local "
                   "(docs/lockstep.md); run the writer with --lockstep, or use the topic's contract profile");
  }
  if (conflicts.size() > kShown)
    std::printf("        ... and %zu more incompatible pairs\n", conflicts.size() - kShown);
}

}  // namespace

int doctor_command(std::vector<std::string> args) {
  bool fix = false;
  std::vector<std::string> rest;
  for (const auto& arg : args) {
    if (arg == "--fix") {
      fix = true;
    } else {
      rest.push_back(arg);
    }
  }
  Report report;
  std::printf("autotrans doctor\n");
  check_packages(report);
  check_config(report);
  runtime::NodeOptions options;
  try {
    options = runtime::node_options_from_args("doctor", rest, "observer");
  } catch (const runtime::ConfigError& error) {
    report.problem(std::string("runtime options: ") + error.what(), "correct the flag or environment variable");
    return 1;
  }
  if (!rest.empty()) throw runtime::ConfigError("", 0, rest[0], "unexpected argument (usage: autotrans doctor [--fix])");
  check_shared_memory(report, fix);
  check_loopback(report);
  check_discovery(report, options, 5.0);
  check_qos(report, options, 2.0);
  std::printf(report.problems ? "%d problem(s) found\n" : "all checks passed\n", report.problems);
  return report.problems ? 1 : 0;
}

}  // namespace autotrans::cli
