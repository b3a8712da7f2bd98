// `autotrans record`: every sample of the contract's topics, for one vehicle or for every
// vehicle seen on the domain, into an MCAP file (docs/formats.md, "Recordings"). Each
// sample is stored as the CDR its writer sent (XCDR1, little endian, with the 4-byte
// encapsulation header), its log time the wall-clock time it was received (UTC ns), its
// publish time its header stamp; each channel names its type's self-contained OMG IDL.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "autotrans/recording/mcap.hpp"
#include "autotrans/runtime/contract.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "autotrans_contract_schemas.hpp"
#include "commands.hpp"
#include "discovery.hpp"
#include "options.hpp"

namespace autotrans::cli {

using recording::McapError;
using runtime::ConfigError;
using runtime::Node;
using runtime::TopicInfo;

namespace {

uint64_t wall_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

// One topic being recorded: its MCAP channel, its type's serializer, and the buffer its
// samples are serialized into (one at a time: a subscription's callbacks never overlap).
struct RecordedTopic {
  std::string name, type;
  uint16_t channel = 0;
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> serializer;
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  std::function<void()> close;                 // no callback runs after it returns
  std::function<uint64_t()> dropped_by_runtime;  // non-finite samples the runtime refused
  uint64_t written = 0;                        // under Recorder::mutex_
  uint64_t failed = 0;                         // samples that did not serialize
  // Per writer, the last header.seq seen: a jump counts the samples lost on the way
  // (a best-effort reader misses some when its host is busy; nothing can recover them).
  std::vector<std::pair<runtime::WriterGuid, uint64_t>> last_seq;
  uint64_t lost = 0;
};

class Recorder {
 public:
  explicit Recorder(const std::string& path) : writer_(path, recording::McapWriterOptions{"", "autotrans record"}) {}

  // Records `name` (a contract topic of type topic.type) from now on, unless it already is.
  void add(Node& node, const TopicInfo& topic, const std::string& name) {
    RecordedTopic* recorded = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (topics_.count(name)) return;
      const std::string full_type = "autotrans::msg::" + topic.type;
      const recording::ContractSchema* schema = recording::find_contract_schema(full_type);
      if (!schema) throw std::runtime_error("no schema for " + full_type + " (components/recording/contract_schemas.py)");
      auto [schema_it, added] = schemas_.emplace(topic.type, 0);
      if (added) schema_it->second = writer_.add_schema(full_type, "omgidl", std::string(schema->idl));
      auto entry = std::make_unique<RecordedTopic>();
      entry->name = name;
      entry->type = topic.type;
      entry->channel = writer_.add_channel(schema_it->second, name, "cdr", {{"qos", runtime::to_string(topic.qos)}});
      recorded = entry.get();
      topics_.emplace(name, std::move(entry));
    }
    runtime::with_message_type(topic.type, [&](auto tag) {
      using T = typename decltype(tag)::type;
      recorded->serializer = std::make_unique<typename reflect::PubSubTypeOf<T>::type>();
      // Out-of-range samples are recorded as they came (the runtime would drop them for
      // its participants; a recording shows what was on the wire); non-finite ones never
      // pass the runtime and are counted. Outside the lockstep bookkeeping: a recorder
      // is never waited for.
      auto subscription = node.subscribe_sourced<T>(
          name, topic.qos,
          [this, recorded](const T& sample, const runtime::SampleSource& source) {
            note_sequence(*recorded, source.writer, sample.header().seq());
            on_sample(*recorded, sample);
          },
          runtime::SubscriptionOptions{false, false, true});
      recorded->close = [subscription] { subscription->close(); };
      recorded->dropped_by_runtime = [subscription] { return subscription->rejected(); };
    });
  }

  // Stops every callback, then writes the end of the file. Throws McapError.
  void finish() {
    for (auto& [name, topic] : topics_)
      if (topic->close) topic->close();
    std::lock_guard<std::mutex> lock(mutex_);
    writer_.close();
  }

  // The write error that stopped the recording, or "".
  std::string write_error() {
    std::lock_guard<std::mutex> lock(mutex_);
    return write_error_;
  }

  // One line per topic: "  TOPIC TYPE SAMPLES LOST" (LOST: gaps in the writers' header.seq),
  // then the samples that arrived but could not be recorded; returns the number of those.
  uint64_t report(const std::string& out, double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::printf("recorded %llu samples on %zu topics in %.1f s to %s\n",
                static_cast<unsigned long long>(writer_.statistics().message_count), topics_.size(), seconds,
                out.c_str());
    std::printf("  %-28s %-18s %9s %9s\n", "TOPIC", "TYPE", "SAMPLES", "LOST");
    uint64_t unrecorded = 0;
    for (const auto& [name, topic] : topics_) {
      std::printf("  %-28s %-18s %9llu %9llu\n", name.c_str(), topic->type.c_str(),
                  static_cast<unsigned long long>(topic->written), static_cast<unsigned long long>(topic->lost));
      const uint64_t dropped = topic->dropped_by_runtime ? topic->dropped_by_runtime() : 0;
      if (topic->failed)
        std::fprintf(stderr, "record: %llu samples of %s could not be serialized and are not in the file\n",
                     static_cast<unsigned long long>(topic->failed), name.c_str());
      if (dropped)
        std::fprintf(stderr, "record: %llu samples of %s had non-finite fields; the runtime dropped them\n",
                     static_cast<unsigned long long>(dropped), name.c_str());
      unrecorded += topic->failed;
    }
    return unrecorded;
  }

 private:
  // Called from the topic's callbacks only (never two at once).
  static void note_sequence(RecordedTopic& topic, const runtime::WriterGuid& writer, uint64_t seq) {
    auto it = std::find_if(topic.last_seq.begin(), topic.last_seq.end(), [&](const auto& w) { return w.first == writer; });
    if (it == topic.last_seq.end()) {
      topic.last_seq.emplace_back(writer, seq);
      return;
    }
    if (seq > it->second + 1) topic.lost += seq - it->second - 1;
    it->second = std::max(it->second, seq);
  }

  template <class T>
  void on_sample(RecordedTopic& topic, const T& sample) {
    void* data = const_cast<T*>(&sample);  // the serializer's interface is not const; it only reads
    topic.payload.reserve(topic.serializer->getSerializedSizeProvider(data)());
    const bool serialized = topic.serializer->serialize(data, &topic.payload);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!write_error_.empty() || writer_.closed()) return;
    if (!serialized) {
      // The file stays valid: the sample is left out, counted and reported.
      if (topic.failed++ == 0)
        spdlog::error("record: a sample of {} ({}) did not serialize; leaving it out (counted in the summary)",
                      topic.name, topic.type);
      return;
    }
    // Taken under the lock, so that log times never go back in the file.
    const uint64_t log_time = wall_ns();
    const int64_t stamp = sample.header().stamp_ns();
    try {
      writer_.write_message(topic.channel, static_cast<uint32_t>(sample.header().seq()), log_time,
                            stamp > 0 ? static_cast<uint64_t>(stamp) : log_time, topic.payload.data,
                            topic.payload.length);
      ++topic.written;
    } catch (const McapError& error) {
      write_error_ = error.what();
      runtime::request_shutdown();
    }
  }

  std::mutex mutex_;  // the writer and the counts
  recording::McapWriter writer_;
  std::map<std::string, uint16_t> schemas_;  // by short type name
  std::map<std::string, std::unique_ptr<RecordedTopic>> topics_;
  std::string write_error_;
};

// The vehicles whose namespaced contract topics appear on the domain (writers or readers).
std::set<std::string> vehicles_seen(DiscoveryListener& listener, const std::string& default_vehicle) {
  std::set<std::string> vehicles;
  for (const auto& [name, endpoints] : listener.snapshot()) {
    if (endpoints.writers.empty() && endpoints.readers.empty()) continue;
    std::string vehicle;
    const TopicInfo* topic = runtime::find_topic(name, default_vehicle, &vehicle);
    if (topic && topic->namespaced && runtime::topic_name(*topic, vehicle) == name) vehicles.insert(vehicle);
  }
  return vehicles;
}

}  // namespace

int record_command(std::vector<std::string> args) {
  const bool all = take_flag(args, "--all");
  if (all && std::find(args.begin(), args.end(), "--vehicle") != args.end())
    throw ConfigError("", 0, "--all", "records every vehicle on the domain; it does not go with --vehicle");
  const double duration = take_number(args, "--duration", 0);
  const std::string out = take_option(args, "--out");
  // Topic suffixes (e.g. depth_points) or names left out: a recording of a flight's
  // decisions need not carry its camera frames.
  const std::vector<std::string> excluded = take_all(args, "--exclude");
  auto options = runtime::node_options_from_args("record", args, "observer");
  reject_leftovers(args, "record");
  if (out.empty())
    throw ConfigError("", 0, "--out",
                      "usage: autotrans record [--vehicle V | --all] [--duration S] [--exclude TOPIC ...] --out FILE.mcap");
  for (const auto& name : excluded)
    if (!runtime::find_topic(name, options.vehicle, nullptr))
      throw ConfigError("", 0, "--exclude", "'" + name + "' is not a topic of the contract (autotrans topic list --contract)");
  const auto is_excluded = [&](const TopicInfo& topic, const std::string& name) {
    return std::find(excluded.begin(), excluded.end(), topic.suffix) != excluded.end() ||
           std::find(excluded.begin(), excluded.end(), name) != excluded.end();
  };
  if (duration < 0) throw ConfigError("", 0, "--duration", "must not be negative");

  // Written as FILE.part and renamed when complete: FILE is never a half-written recording.
  const std::string part = out + ".part";
  std::unique_ptr<Recorder> recorder;
  try {
    recorder = std::make_unique<Recorder>(part);
  } catch (const McapError& error) {
    throw ConfigError(out, 0, "--out", error.what());
  }
  DiscoveryListener listener;  // before the node, which calls it until destroyed
  if (all) options.participant_listener = &listener;
  Node node(options);
  std::set<std::string> vehicles;
  auto add_vehicle = [&](const std::string& vehicle) {
    if (!vehicles.insert(vehicle).second) return;
    for (const auto& topic : runtime::contract_topics())
      if (topic.namespaced && !is_excluded(topic, runtime::topic_name(topic, vehicle)))
        recorder->add(node, topic, runtime::topic_name(topic, vehicle));
    if (all) std::fprintf(stderr, "record: recording vehicle %s\n", vehicle.c_str());
  };
  for (const auto& topic : runtime::contract_topics())
    if (!topic.namespaced && !is_excluded(topic, topic.suffix)) recorder->add(node, topic, topic.suffix);
  if (!all) add_vehicle(options.vehicle);
  node.set_state(msg::PARTICIPANT_RUNNING, "recording to " + out);
  std::fprintf(stderr, "record: recording %s to %s%s\n", all ? "every vehicle" : options.vehicle.c_str(), out.c_str(),
               duration > 0 ? "" : " until Ctrl-C");

  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (!runtime::wait_for_shutdown(std::chrono::milliseconds(100))) {
    if (duration > 0 && elapsed() >= duration) break;
    if (all)
      for (const auto& vehicle : vehicles_seen(listener, options.vehicle)) add_vehicle(vehicle);
  }
  const double seconds = elapsed();
  const std::string write_error = recorder->write_error();
  try {
    recorder->finish();
  } catch (const McapError& error) {
    std::fprintf(stderr, "record: %s; the incomplete recording stays in %s\n", error.what(), part.c_str());
    return 1;
  }
  if (!write_error.empty()) {
    std::fprintf(stderr, "record: stopped: %s; what was recorded before is in %s\n", write_error.c_str(), part.c_str());
    return 1;
  }
  if (std::rename(part.c_str(), out.c_str()) != 0) {
    std::fprintf(stderr, "record: cannot rename %s to %s: %s\n", part.c_str(), out.c_str(), std::strerror(errno));
    return 1;
  }
  return recorder->report(out, seconds) == 0 ? 0 : 1;
}

}  // namespace autotrans::cli
