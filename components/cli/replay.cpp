// `autotrans replay FILE`: publishes a recording (`autotrans record`, docs/formats.md)
// back on DDS, each sample on its contract topic with the contract's QoS and its header
// as recorded, at the recorded pace: a sample logged t seconds after the first goes out
// t / rate seconds after the first (--rate 0: as fast as possible).
//
// The whole file is checked first (every record, every CRC, every message decoded as
// its type), so that a bad file publishes nothing: it ends with the file and the offset
// at fault, exit 2.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <thread>

#include "autotrans/recording/mcap.hpp"
#include "autotrans/runtime/contract.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "cdr_decode.hpp"
#include "commands.hpp"
#include "options.hpp"

namespace autotrans::cli {

using recording::McapError;
using recording::McapReader;
using runtime::ConfigError;
using runtime::Node;

namespace {

// One recorded channel on its contract topic: decodes a message's CDR into the type and
// publishes the decoded sample. decode() reuses one sample and one buffer.
class ReplayChannel {
 public:
  virtual ~ReplayChannel() = default;
  virtual bool decode(const uint8_t* data, size_t size) = 0;
  virtual void open(Node& node) = 0;
  virtual bool publish() = 0;  // the last decoded sample, header untouched
  virtual size_t matched() const = 0;
  virtual bool flush(std::chrono::nanoseconds timeout) const = 0;
  std::string topic, type;
  uint64_t published = 0, failed = 0;
};

template <class T>
class TypedReplayChannel : public ReplayChannel {
 public:
  explicit TypedReplayChannel(runtime::QosProfile qos) : qos_(qos) {}
  bool decode(const uint8_t* data, size_t size) override { return decoder_.decode(data, size, sample_); }
  void open(Node& node) override { publisher_ = node.publisher<T>(topic, qos_); }
  bool publish() override { return publisher_->publish_as_is(sample_); }
  size_t matched() const override { return publisher_->matched(); }
  bool flush(std::chrono::nanoseconds timeout) const override { return publisher_->flush(timeout); }

 private:
  runtime::QosProfile qos_;
  CdrDecoder<T> decoder_;
  T sample_;
  std::shared_ptr<runtime::Publisher<T>> publisher_;
};

// The replayable channels of a recording, by channel id; a channel that is not a contract
// topic with its contract type in CDR is skipped with a warning (it may come from another tool).
class ChannelTable {
 public:
  ChannelTable(std::vector<std::string> excluded, std::string vehicle)
      : excluded_(std::move(excluded)), vehicle_(std::move(vehicle)) {}

  // nullptr for a skipped channel.
  ReplayChannel* get(const McapReader& reader, uint16_t id) {
    auto it = channels_.find(id);
    if (it != channels_.end()) return it->second.get();
    std::unique_ptr<ReplayChannel> made = make(reader, id);
    ReplayChannel* channel = made.get();
    channels_.emplace(id, std::move(made));
    return channel;
  }
  std::vector<ReplayChannel*> replayed() const {
    std::vector<ReplayChannel*> list;
    for (const auto& [id, channel] : channels_)
      if (channel) list.push_back(channel.get());
    return list;
  }

 private:
  std::unique_ptr<ReplayChannel> make(const McapReader& reader, uint16_t id) {
    const recording::Channel& channel = reader.channels().at(id);  // the reader checked it exists
    const auto skip = [&](const std::string& why) -> std::unique_ptr<ReplayChannel> {
      std::fprintf(stderr, "replay: skipping channel %u '%s': %s\n", id, channel.topic.c_str(), why.c_str());
      return nullptr;
    };
    if (std::find(excluded_.begin(), excluded_.end(), channel.topic) != excluded_.end()) return nullptr;
    std::string vehicle;
    const runtime::TopicInfo* topic = runtime::find_topic(channel.topic, vehicle_, &vehicle);
    if (!topic || runtime::topic_name(*topic, vehicle) != channel.topic) return skip("not a topic of the contract");
    if (channel.message_encoding != "cdr") return skip("message encoding '" + channel.message_encoding + "', not cdr");
    const auto schema = reader.schemas().find(channel.schema_id);
    const std::string expected = "autotrans::msg::" + topic->type;
    if (schema == reader.schemas().end() || schema->second.name != expected)
      return skip("its schema is not " + expected + ", the contract's type of the topic");
    std::unique_ptr<ReplayChannel> made;
    runtime::with_message_type(topic->type, [&](auto tag) {
      made = std::make_unique<TypedReplayChannel<typename decltype(tag)::type>>(topic->qos);
    });
    made->topic = channel.topic;
    made->type = topic->type;
    return made;
  }

  std::vector<std::string> excluded_;
  std::string vehicle_;
  std::map<uint16_t, std::unique_ptr<ReplayChannel>> channels_;
};

struct Checked {
  uint64_t messages = 0;   // replayable ones
  uint64_t first_log = 0, last_log = 0;
};

// Reads the whole file, decoding every replayable message. Throws McapError.
Checked check_file(const std::string& path, ChannelTable& table) {
  McapReader reader(path);
  Checked checked;
  while (const recording::MessageView* message = reader.next()) {
    ReplayChannel* channel = table.get(reader, message->channel_id);
    if (!channel) continue;
    if (!channel->decode(message->data, message->size))
      throw McapError(path, message->offset,
                      "the message on '" + channel->topic + "' is not the CDR of a " + channel->type);
    if (checked.messages++ == 0) checked.first_log = message->log_time;
    checked.last_log = std::max(checked.last_log, message->log_time);
  }
  return checked;
}

}  // namespace

int replay_command(std::vector<std::string> args) {
  const double rate = take_number(args, "--rate", 1.0);
  const bool loop = take_flag(args, "--loop");
  const double wait_s = take_number(args, "--wait", 2.0);
  const std::vector<std::string> excluded = take_all(args, "--exclude");
  auto options = runtime::node_options_from_args("replay", args, "observer");
  if (args.size() != 1 || args[0].rfind("--", 0) == 0)
    throw ConfigError("", 0, args.empty() ? "FILE" : args[0],
                      "usage: autotrans replay FILE.mcap [--rate R] [--loop] [--exclude TOPIC]... [--wait S]");
  if (rate < 0) throw ConfigError("", 0, "--rate", "must not be negative (0: as fast as possible)");
  const std::string path = args[0];

  ChannelTable table(excluded, options.vehicle);
  Checked checked;
  try {
    checked = check_file(path, table);
  } catch (const McapError& error) {
    std::fprintf(stderr, "autotrans replay: %s\n", error.what());
    return 2;
  }
  const auto channels = table.replayed();
  if (checked.messages == 0) {
    std::fprintf(stderr, "autotrans replay: %s: no message to replay\n", path.c_str());
    return 2;
  }

  Node node(options);
  for (ReplayChannel* channel : channels) channel->open(node);
  node.set_state(msg::PARTICIPANT_RUNNING, "replaying " + path);
  // Volatile samples reach only readers already matched: give them the time to match.
  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  const auto any_matched = [&] {
    return std::any_of(channels.begin(), channels.end(), [](ReplayChannel* c) { return c->matched() > 0; });
  };
  while (!any_matched() && std::chrono::steady_clock::now() < wait_end && !runtime::shutdown_requested())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (any_matched()) std::this_thread::sleep_for(std::chrono::milliseconds(250));  // the readers' side of the match
  std::fprintf(stderr, "replay: %llu samples on %zu topics over %.1f s of recording, rate %g%s\n",
               static_cast<unsigned long long>(checked.messages), channels.size(),
               static_cast<double>(checked.last_log - checked.first_log) * 1e-9, rate, loop ? ", looping" : "");

  const auto start = std::chrono::steady_clock::now();
  uint64_t published = 0;
  do {
    McapReader reader(path);  // checked above; a file changed since then still fails cleanly
    const auto pass_start = std::chrono::steady_clock::now();
    bool first = true;
    uint64_t first_log = 0;
    try {
      while (const recording::MessageView* message = reader.next()) {
        if (runtime::shutdown_requested()) break;
        ReplayChannel* channel = table.get(reader, message->channel_id);
        if (!channel) continue;
        if (first) first_log = message->log_time;
        first = false;
        if (rate > 0 && message->log_time > first_log) {
          const auto due = pass_start + std::chrono::nanoseconds(static_cast<int64_t>(
                                            static_cast<double>(message->log_time - first_log) / rate));
          while (std::chrono::steady_clock::now() < due && !runtime::shutdown_requested())
            std::this_thread::sleep_until(std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
        }
        if (!channel->decode(message->data, message->size))
          throw McapError(path, message->offset, "the message on '" + channel->topic + "' is not the CDR of a " + channel->type);
        if (channel->publish()) {
          ++channel->published;
          ++published;
        } else {
          ++channel->failed;
        }
      }
    } catch (const McapError& error) {
      std::fprintf(stderr, "autotrans replay: %s\n", error.what());
      return 2;
    }
  } while (loop && !runtime::shutdown_requested());

  // Reliable readers get what was written before the writers go away.
  uint64_t failed = 0;
  for (ReplayChannel* channel : channels) {
    if (!channel->flush(std::chrono::seconds(5)))
      std::fprintf(stderr, "replay: not every reader of %s acknowledged within 5 s\n", channel->topic.c_str());
    failed += channel->failed;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("replayed %llu samples on %zu topics in %.1f s from %s\n", static_cast<unsigned long long>(published),
              channels.size(), seconds, path.c_str());
  std::printf("  %-28s %-18s %s\n", "TOPIC", "TYPE", "SAMPLES");
  for (ReplayChannel* channel : channels)
    std::printf("  %-28s %-18s %llu\n", channel->topic.c_str(), channel->type.c_str(),
                static_cast<unsigned long long>(channel->published));
  if (failed) std::fprintf(stderr, "replay: %llu samples were refused by their writer\n", static_cast<unsigned long long>(failed));
  return failed == 0 ? 0 : 1;
}

}  // namespace autotrans::cli
