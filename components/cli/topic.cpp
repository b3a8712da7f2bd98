// `autotrans topic list | echo | hz | pub`.
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "autotrans/runtime/contract.hpp"
#include "autotrans/runtime/message_yaml.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "commands.hpp"
#include "discovery.hpp"
#include "options.hpp"

namespace autotrans::cli {

using runtime::ConfigError;
using runtime::Node;
using runtime::TopicInfo;

namespace {

std::string known_topics(const std::string& vehicle) {
  std::string list;
  for (const auto& topic : runtime::contract_topics())
    list += "\n  " + runtime::topic_name(topic, vehicle) + "  (" + topic.type + ")";
  return list;
}

// Resolves TOPIC to a contract entry; unknown topics are bad input.
const TopicInfo& resolve(const std::string& name, const std::string& vehicle, std::string* full_name) {
  std::string topic_vehicle;
  const TopicInfo* topic = runtime::find_topic(name, vehicle, &topic_vehicle);
  if (!topic) throw ConfigError("", 0, name, "unknown topic; the contract's topics are:" + known_topics(vehicle));
  *full_name = runtime::topic_name(*topic, topic_vehicle);
  return *topic;
}

// Standard output of the commands that stream to it (echo, hz). A closed output (the
// reader of `autotrans topic echo X | head -1` is gone) ends the command with status 0,
// as the reader has what it wanted: at the next write, which fails with EPIPE (SIGPIPE is
// ignored, so that the process ends through its destructors and DDS removes its shared
// memory), or, between writes, when polling the output reports an error or a hang-up (a
// pipe's write end does once its reader is gone): the next sample of a quiet topic may be
// minutes away. Any other write error ends the command with status 1.
class Output {
 public:
  explicit Output(std::string command) : command_(std::move(command)) {}
  // Writes all of `text`; false once the output is closed or failed.
  bool write(const std::string& text) {
    if (ended()) return false;
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t written = ::write(STDOUT_FILENO, text.data() + done, text.size() - done);
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) {
        end(written < 0 ? errno : EIO);
        return false;
      }
      done += static_cast<size_t>(written);
    }
    return true;
  }
  // False once the output is closed or failed, found without writing.
  bool open() {
    if (ended()) return false;
    pollfd out{STDOUT_FILENO, 0, 0};
    if (poll(&out, 1, 0) == 1 && (out.revents & (POLLERR | POLLHUP))) end(EPIPE);
    return !ended();
  }
  bool ended() const { return error_.load() != 0; }
  int status() const { return error_.load() == 0 || error_.load() == EPIPE ? 0 : 1; }

 private:
  void end(int error) {
    int none = 0;
    if (error_.compare_exchange_strong(none, error) && error != EPIPE)
      std::fprintf(stderr, "autotrans %s: cannot write to standard output: %s\n", command_.c_str(),
                   std::strerror(error));
  }
  std::string command_;
  std::atomic<int> error_{0};
};

int topic_list(std::vector<std::string> args) {
  const bool contract = take_flag(args, "--contract");
  const bool markdown = take_flag(args, "--markdown");
  const bool endpoints = take_flag(args, "--endpoints");
  const double wait_s = take_number(args, "--wait", 2.0);
  auto options = runtime::node_options_from_args("topic-list", args, "observer");
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  if (markdown) {
    std::fputs(runtime::contract_markdown().c_str(), stdout);
    return 0;
  }
  if (contract) {
    std::printf("%-28s %-18s %-9s %s\n", "TOPIC", "TYPE", "QOS", "RATE");
    for (const auto& topic : runtime::contract_topics())
      std::printf("%-28s %-18s %-9s %s\n", runtime::topic_name(topic, options.vehicle).c_str(), topic.type.c_str(),
                  runtime::to_string(topic.qos), topic.rate.c_str());
    return 0;
  }
  DiscoveryListener listener;
  options.participant_listener = &listener;
  Node node(options);
  runtime::wait_for_shutdown(std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000)));
  const auto seen = listener.snapshot();
  std::printf("%-28s %-32s %7s %7s  %s\n", "TOPIC", "TYPE", "WRITERS", "READERS", "CONTRACT");
  for (const auto& [name, info] : seen) {
    if (info.writers.empty() && info.readers.empty()) continue;
    std::string vehicle;
    const TopicInfo* topic = runtime::find_topic(name, options.vehicle, &vehicle);
    const bool in_contract = topic && runtime::topic_name(*topic, vehicle) == name;
    std::printf("%-28s %-32s %7zu %7zu  %s\n", name.c_str(), info.type.c_str(), info.writers.size(),
                info.readers.size(), in_contract ? "yes" : "-");
    if (endpoints) {
      // Who writes and who reads it, by participant name: "  writers: uav0/sim; readers: uav0/nmpc".
      auto names = [](const std::map<std::string, Endpoint>& list) {
        std::string out;
        for (const auto& [guid, e] : list) out += (out.empty() ? "" : ", ") + e.participant;
        return out.empty() ? std::string("-") : out;
      };
      std::printf("  writers: %s; readers: %s\n", names(info.writers).c_str(), names(info.readers).c_str());
    }
  }
  if (seen.empty()) std::fprintf(stderr, "no topics discovered on domain %d within %.1f s\n", options.domain_id, wait_s);
  return 0;
}

int topic_echo(std::vector<std::string> args) {
  const double count = take_number(args, "-n", 0);
  auto options = runtime::node_options_from_args("topic-echo", args, "observer");
  if (args.size() != 1) throw ConfigError("", 0, "TOPIC", "usage: autotrans topic echo TOPIC [-n N]");
  std::string name;
  const TopicInfo& topic = resolve(args[0], options.vehicle, &name);
  // Before the node: its receive threads may still call back while this function returns.
  std::atomic<uint64_t> printed{0};
  std::mutex print_mutex;
  Output output("topic echo");
  Node node(options);
  std::shared_ptr<void> subscription;
  runtime::with_message_type(topic.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    // Out-of-range samples are shown (an operator wants to see them); non-finite
    // ones never pass the runtime.
    subscription = node.subscribe<T>(
        name, topic.qos,
        [&](const T& sample) {
          std::lock_guard<std::mutex> lock(print_mutex);
          if (count > 0 && printed.load() >= static_cast<uint64_t>(count)) return;
          if (output.write("---\n" + runtime::to_yaml(sample))) printed++;
        },
        runtime::SubscriptionOptions{false});
  });
  node.set_state(msg::PARTICIPANT_RUNNING, "echoing " + name);
  while (!runtime::shutdown_requested() && output.open() &&
         (count <= 0 || printed.load() < static_cast<uint64_t>(count)))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return output.status();
}

int topic_hz(std::vector<std::string> args) {
  const double window = take_number(args, "--window", 1000);
  const double duration = take_number(args, "--duration", 0);
  auto options = runtime::node_options_from_args("topic-hz", args, "observer");
  if (args.size() != 1) throw ConfigError("", 0, "TOPIC", "usage: autotrans topic hz TOPIC [--window N] [--duration S]");
  if (window < 2) throw ConfigError("", 0, "--window", "needs at least 2 samples");
  std::string name;
  const TopicInfo& topic = resolve(args[0], options.vehicle, &name);
  std::mutex mutex;  // these two before the node, which may call back until destroyed
  std::deque<std::chrono::steady_clock::time_point> arrivals;
  Node node(options);
  std::shared_ptr<void> subscription;
  runtime::with_message_type(topic.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    subscription = node.subscribe<T>(name, topic.qos, [&](const T&) {
      std::lock_guard<std::mutex> lock(mutex);
      arrivals.push_back(std::chrono::steady_clock::now());
      while (arrivals.size() > static_cast<size_t>(window)) arrivals.pop_front();
    }, runtime::SubscriptionOptions{false});
  });
  node.set_state(msg::PARTICIPANT_RUNNING, "measuring " + name);
  Output output("topic hz");
  const auto start = std::chrono::steady_clock::now();
  while (!runtime::wait_for_shutdown(std::chrono::seconds(1)) && output.open()) {
    std::vector<double> periods;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (size_t i = 1; i < arrivals.size(); ++i)
        periods.push_back(std::chrono::duration<double>(arrivals[i] - arrivals[i - 1]).count());
    }
    char line[256];
    if (periods.empty()) {
      std::snprintf(line, sizeof(line), "%s: no new samples\n", name.c_str());
    } else {
      double sum = 0, min = periods[0], max = periods[0];
      for (double p : periods) {
        sum += p;
        min = std::min(min, p);
        max = std::max(max, p);
      }
      const double mean = sum / static_cast<double>(periods.size());
      double variance = 0;
      for (double p : periods) variance += (p - mean) * (p - mean);
      variance /= static_cast<double>(periods.size());
      std::snprintf(line, sizeof(line),
                    "%s: average rate %.3f Hz  min %.3f ms  max %.3f ms  std dev %.3f ms  window %zu\n", name.c_str(),
                    1.0 / mean, min * 1e3, max * 1e3, std::sqrt(variance) * 1e3, periods.size() + 1);
    }
    if (!output.write(line)) break;
    if (duration > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration)) break;
  }
  return output.status();
}

std::string read_yaml_argument(const std::string& argument, std::string* origin) {
  if (argument.empty() || argument[0] != '@') {
    *origin = "command line";
    return argument;
  }
  *origin = argument.substr(1);
  std::ifstream file(*origin);
  if (!file) throw ConfigError(*origin, 0, "", "cannot open the file");
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

int topic_pub(std::vector<std::string> args) {
  const double rate = take_number(args, "--rate", 0);
  const double count = take_number(args, "--count", rate > 0 ? 0 : 1);
  const double wait_s = take_number(args, "--wait", 3.0);
  auto options = runtime::node_options_from_args("topic-pub", args, "operator");
  if (args.size() != 2)
    throw ConfigError("", 0, "TOPIC", "usage: autotrans topic pub TOPIC YAML|@FILE [--rate HZ] [--count N] [--wait S]");
  if (rate < 0) throw ConfigError("", 0, "--rate", "must not be negative");
  std::string name;
  const TopicInfo& topic = resolve(args[0], options.vehicle, &name);
  std::string origin;
  const std::string text = read_yaml_argument(args[1], &origin);
  int status = 0;
  runtime::with_message_type(topic.type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    T sample;
    runtime::from_yaml(text, origin, sample);  // throws before anything starts
    if (auto error = runtime::validation_error(sample))
      throw ConfigError(origin, 0, "", std::string("the sample would be dropped by every reader: ") + *error);
    Node node(options);
    auto publisher = node.publisher<T>(name, topic.qos);
    // A stream starts at once; a fixed count waits for a reader so it is not lost.
    if (rate <= 0 &&
        !publisher->wait_for_matched(1, std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000))))
      std::fprintf(stderr, "no reader of %s appeared within %.1f s; publishing anyway\n", name.c_str(), wait_s);
    else if (rate <= 0)
      // Our writer has matched the reader; the reader's side of the match usually follows
      // within milliseconds, and a volatile sample sent before it would be lost.
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    node.set_state(msg::PARTICIPANT_RUNNING, "publishing " + name);
    const bool keep_stamp = sample.header().stamp_ns() != 0;
    uint64_t sent = 0;
    auto next = std::chrono::steady_clock::now();
    while (!runtime::shutdown_requested() && (count <= 0 || sent < static_cast<uint64_t>(count))) {
      T copy = sample;
      if (!keep_stamp) copy.header().stamp_ns(0);  // stamped now by the publisher
      if (!publisher->publish(copy)) {
        status = 1;
        break;
      }
      ++sent;
      if (rate <= 0) {
        if (count > 0 && sent >= static_cast<uint64_t>(count)) break;
        continue;
      }
      next += std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate));
      std::this_thread::sleep_until(next);
    }
    // Reliable readers must have it before the writer goes away: a reader whose side of the
    // discovery is still under way acknowledges only once it matched us.
    if (!publisher->flush(std::chrono::seconds(10)))
      std::fprintf(stderr, "not every reader of %s acknowledged within 10 s\n", name.c_str());
    std::fprintf(stderr, "published %llu sample(s) on %s\n", static_cast<unsigned long long>(sent), name.c_str());
  });
  return status;
}

}  // namespace

int topic_command(std::vector<std::string> args) {
  if (args.empty()) throw ConfigError("", 0, "topic", "expected list, echo, hz or pub");
  const std::string verb = args[0];
  args.erase(args.begin());
  if (verb == "list") return topic_list(args);
  if (verb == "echo") return topic_echo(args);
  if (verb == "hz") return topic_hz(args);
  if (verb == "pub") return topic_pub(args);
  throw ConfigError("", 0, verb, "unknown topic command; expected list, echo, hz or pub");
}

}  // namespace autotrans::cli
