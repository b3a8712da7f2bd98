// A participant of the autotrans system: one Fast DDS DomainParticipant with typed
// publishers and subscriptions, periodic tasks on the node's clock, a heartbeat on
// `health`, and the lockstep protocol (docs/lockstep.md) when simulated time runs.
//
// Threads: subscription callbacks run on Fast DDS's receive threads; periodic tasks
// run on the thread that calls spin(). A participant whose results must be
// reproducible in lockstep does its work in periodic tasks and reads inputs with
// Subscription::latest(), never in callbacks.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <ctime>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "autotrans/runtime/secure_links.hpp"
#include "autotrans/runtime/params.hpp"
#include "autotrans/runtime/qos.hpp"
#include "autotrans/runtime/validation.hpp"
#include "autotrans_reflect.hpp"

namespace autotrans::runtime {

enum class ClockSource {
  Wall,    // stamps are UTC nanoseconds, tasks run on the steady clock
  Sim,     // time comes from `clock` samples of the simulator
  Master,  // this node publishes `clock` (the simulator bridge): set_time_ns()
};

struct NodeOptions {
  std::string name;                 // participant name, e.g. "nmpc"
  std::string vehicle = "uav0";     // topic namespace
  int domain_id = 0;
  ClockSource clock = ClockSource::Wall;
  bool lockstep = false;            // with Sim: answer every step (docs/lockstep.md)
  double lockstep_timeout_s = 10.0; // wall time to wait for a step's inputs before going on
  double heartbeat_period_s = 1.0;
  // The main loop (spin) counts as stalled when it made no progress for this long (wall
  // time): a task that never returns. The heartbeat then says PARTICIPANT_DEGRADED with
  // "main loop stalled for N s" until it moves again.
  double watchdog_s = 5.0;
  std::string log_level = "info";
  std::string transport = "default";  // "default": shared memory + UDP; "udp": UDP only
  int injected_loss_percent = 0;       // fault injection: share of outgoing data messages dropped (udp only)
  double discovery_announcement_period_s = 0.5;  // periodic participant announcements, s
  // DDS-Security (docs/security.md): authentication, access control and encryption with
  // the files scripts/security-setup made in security_dir, as `identity` (its
  // certificate, key and permissions).
  bool security = false;
  std::string security_dir;
  std::string identity;
  // With security: a link to one of ours that has not authenticated this long after its
  // discovery is broken, and of the pair one restarts (secure_links.hpp). The role is
  // Restartable under a launcher (AUTOTRANS_SUPERVISED=1), else Fixed; a bridge sets Bridge.
  double security_link_timeout_s = 4.0;
  bool security_relink = true;  // false: a broken link is only reported (to measure what the restarts buy)
  RelinkRole relink_role = RelinkRole::Fixed;
  // Optional: discovery callbacks (tools such as `autotrans topic list`). Not owned.
  eprosima::fastdds::dds::DomainParticipantListener* participant_listener = nullptr;
};

// The schema of config/runtime.yaml.
ParamSchema runtime_schema();
// Options for a participant called `name`: config/runtime.yaml (or the file after
// --runtime-config), then AUTOTRANS_VEHICLE / AUTOTRANS_DOMAIN / AUTOTRANS_CLOCK /
// AUTOTRANS_LOCKSTEP, then the flags --vehicle --domain --clock --lockstep
// --log-level --transport. Consumed flags are removed from args. Throws ConfigError.
// Under security the participant is `default_identity` (empty: `name`) unless the
// configuration names another (identity:, AUTOTRANS_IDENTITY, --identity).
NodeOptions node_options_from_args(const std::string& name, std::vector<std::string>& args,
                                   const std::string& default_identity = "");
// The DDS-Security files of `identity` in a directory made by scripts/security-setup
// (docs/security.md). Throws ConfigError naming a missing one.
struct SecurityFiles {
  std::string identity_ca, permissions_ca, governance, certificate, private_key, permissions;
};
SecurityFiles security_files(const std::string& dir, const std::string& identity);
// Whether a permissions document (the signed one's clear text will do) grants publishing
// (subscribing) `topic`: some <topic> pattern of a <publish> (<subscribe>) block matches
// it. Without deny rules (the documents scripts/security-setup makes have none) this is
// what access control decides. False for a file that cannot be read.
enum class GrantAction { Publish, Subscribe };
bool grants(const std::string& permissions_file, GrantAction action, const std::string& topic);
// Why DDS-Security would refuse these files at `now` (seconds since the epoch), read with
// OpenSSL the way the builtin plugins check them: the certificate's dates and its
// signature by the CA, the signatures of the permissions and the governance. A sentence
// naming the file; a generic one when each check passes (the key, say, does not match).
std::string security_problem(const SecurityFiles& files, std::time_t now);
// Days until the certificate's notAfter (negative: expired); nullopt when unreadable.
std::optional<double> certificate_days_left(const std::string& certificate_file, std::time_t now);
// With options.security: makes security_dir absolute, sets the identity (when empty:
// default_identity, else options.name) and checks its files. Throws ConfigError.
void resolve_security(NodeOptions& options, const std::string& default_identity);
// Where config/ is: $AUTOTRANS_CONFIG_DIR, else the source tree's config/.
std::string config_dir();

struct NodeCounters {
  std::atomic<uint64_t> received{0};
  std::atomic<uint64_t> rejected{0};
  std::atomic<uint64_t> published{0};
  std::atomic<uint64_t> deadlines_missed{0};
};

// At most one message per period; counts what it swallowed.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::nanoseconds period = std::chrono::seconds(1)) : period_(period) {}
  // Returns the number of suppressed events to report, or nullopt to stay silent.
  std::optional<uint64_t> allow();

 private:
  std::chrono::nanoseconds period_;
  std::chrono::steady_clock::time_point last_{};
  uint64_t suppressed_ = 0;
  std::mutex mutex_;
};

class Node;

// A DDS writer's GUID: participant prefix (12 octets), then entity id (4).
using WriterGuid = std::array<uint8_t, 16>;
WriterGuid guid_of(const eprosima::fastrtps::rtps::GUID_t& guid);
// "0f1e...:00000103": prefix and entity in hex, for logs.
std::string guid_text(const WriterGuid& guid);
inline bool same_participant(const WriterGuid& a, const WriterGuid& b) {
  return std::equal(a.begin(), a.begin() + 12, b.begin());
}

// The participants (GUID prefixes, entity id 0) of the readers matched with a writer the
// node created (Fast DDS 2.9 does not implement get_matched_subscriptions; the node's
// writer listener keeps them from the publication-matched events).
std::vector<WriterGuid> matched_reader_participants(eprosima::fastdds::dds::DataWriter* writer);

// Where a received sample came from, as the DDS layer says (not the sample's header,
// which anyone can fill in): the writer and that writer's RTPS sequence number.
struct SampleSource {
  WriterGuid writer{};
  uint64_t sequence = 0;
};

// The unit the lockstep protocol counts samples in: one writer on one topic. A restarted
// process is a new writer (a new GUID), so its sequence numbers starting again at 1 can
// never be mistaken for ones already delivered.
struct WriterKey {
  std::string topic;
  WriterGuid writer{};
  friend auto operator<=>(const WriterKey&, const WriterKey&) = default;
};
using SampleCounts = std::map<WriterKey, uint64_t>;  // writer -> RTPS sequence number
// PublishedSample lists of the lockstep messages, both ways.
SampleCounts counts_of(const std::vector<msg::PublishedSample>& samples);
std::vector<msg::PublishedSample> samples_of(const SampleCounts& counts);

// A writer or reader that found an endpoint of its topic with QoS it cannot match (a
// volatile or best-effort writer against a lockstep reader, which is reliable and
// transient local): nothing will ever flow between them, so it is said, naming the
// topic and the policy, at most once a second. `side`: "writer" or "reader".
void report_incompatible_qos(const std::string& topic, const char* side, int policy_id, uint64_t total,
                             RateLimitedLog& log);
const char* qos_policy_name(int policy_id);

template <class T>
class Publisher {
 public:
  // tracked: counted in the heartbeat and reported to lockstep (false for the
  // node's own housekeeping topics).
  Publisher(Node& node, std::string topic, eprosima::fastdds::dds::DataWriter* writer, bool tracked = true)
      : node_(node), topic_(std::move(topic)), writer_(writer), guid_(guid_of(writer->guid())), tracked_(tracked) {}

  // Stamps header.seq (and header.stamp_ns from the node's clock when it is 0, and
  // frame_id "world" when empty), refuses samples with non-finite fields, writes.
  bool publish(T& sample);
  // Writes the sample as it is, header included (tools that replay or relay);
  // still refuses non-finite fields.
  bool publish_as_is(const T& sample);

  size_t matched() const;
  bool wait_for_matched(size_t count, std::chrono::nanoseconds timeout) const;
  // Waits until every matched reliable reader acknowledged what was written.
  bool flush(std::chrono::nanoseconds timeout) const;
  const std::string& topic() const { return topic_; }
  uint64_t last_seq() const { return seq_; }
  const WriterGuid& guid() const { return guid_; }
  // The participants (GUID prefixes, as WriterGuid with entity 0) of the matched readers.
  std::vector<WriterGuid> matched_participants() const;

 private:
  // Writes and tells lockstep the sample's RTPS sequence number. Holds mutex_.
  bool write_locked(T& sample);

  Node& node_;
  std::string topic_;
  eprosima::fastdds::dds::DataWriter* writer_;
  WriterGuid guid_;
  bool tracked_;
  std::mutex mutex_;
  uint64_t seq_ = 0;
  RateLimitedLog refused_log_;
};

struct SubscriptionOptions {
  bool check_ranges = true;  // non-finite samples are always dropped
  // false: the node's housekeeping (clock, lockstep, health): outside the lockstep
  // bookkeeping, never waited for, never reported.
  bool tracked = true;
  // false: no samples written before this reader matched, even where the profile (or
  // lockstep) keeps them for late joiners; a late-joining lockstep participant must not
  // replay the clock steps it missed.
  bool history = true;
};

template <class T>
class Subscription : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&)>;
  using SourcedCallback = std::function<void(const T&, const SampleSource&)>;
  Subscription(Node& node, std::string topic, SourcedCallback callback, SubscriptionOptions options)
      : node_(node), topic_(std::move(topic)), callback_(std::move(callback)), options_(options) {}

  // The newest valid sample, if any arrived. In lockstep, the newest one the current
  // step may see: only samples a clock has named are visible (docs/lockstep.md); among
  // several writers of the topic, the one whose samples were named last (ties: the later
  // header stamp, then the larger GUID), never the one that happened to arrive last.
  std::optional<T> latest() const;
  uint64_t count() const { return count_.load(); }
  uint64_t rejected() const { return rejected_.load(); }
  const std::string& topic() const { return topic_; }
  size_t matched() const;
  // No callback runs after close() returns, and none will: for an owner of the
  // callback's captures that dies before the node does (LockstepMaster).
  void close();

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader*,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override {
    report_incompatible_qos(topic_, "reader", static_cast<int>(status.last_policy_id),
                            static_cast<uint64_t>(status.total_count), incompatible_log_);
  }

  eprosima::fastdds::dds::DataReader* reader = nullptr;

 private:
  Node& node_;
  std::string topic_;
  SourcedCallback callback_;
  std::mutex callback_mutex_;  // held while the callback runs; close() takes it
  bool closed_ = false;
  SubscriptionOptions options_;
  mutable std::mutex mutex_;
  std::optional<T> latest_;
  // Lockstep only: per writer, its last samples with their sequence numbers, newest
  // last, for the step's visibility cut. Per writer, so that a flood from one writer
  // cannot push another's visible sample out; at most kWriters writers are kept (the
  // one heard of longest ago goes first).
  struct Entry {
    uint64_t sequence;
    T sample;
  };
  struct WriterHistory {
    WriterGuid writer;
    std::deque<Entry> entries;
    uint64_t last_arrival = 0;
  };
  std::vector<WriterHistory> history_;
  uint64_t arrivals_ = 0;
  static constexpr size_t kHistory = 32;
  static constexpr size_t kWriters = 8;
  std::atomic<uint64_t> count_{0};
  std::atomic<uint64_t> rejected_{0};
  RateLimitedLog rejected_log_;
  RateLimitedLog incompatible_log_;
};

class Node {
 public:
  explicit Node(NodeOptions options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const NodeOptions& options() const { return options_; }
  const std::string& name() const { return options_.name; }
  const std::string& vehicle() const { return options_.vehicle; }
  // "<vehicle>/<suffix>": a topic in this node's namespace.
  std::string ns(const std::string& suffix) const { return options_.vehicle + "/" + suffix; }

  template <class T>
  std::shared_ptr<Publisher<T>> publisher(const std::string& topic, QosProfile profile) {
    auto* writer = create_writer(topic, make_type<T>(), profile);
    auto publisher = std::make_shared<Publisher<T>>(*this, topic, writer);
    note_writer(WriterKey{topic, publisher->guid()});
    return publisher;
  }

  // A publisher of the node's housekeeping (heartbeats, lockstep messages): not
  // counted in the heartbeat, not reported in step acknowledgements.
  template <class T>
  std::shared_ptr<Publisher<T>> housekeeping_publisher(const std::string& topic, QosProfile profile) {
    auto* writer = create_writer(topic, make_type<T>(), profile);
    return std::make_shared<Publisher<T>>(*this, topic, writer, false);
  }

  template <class T>
  std::shared_ptr<Subscription<T>> subscribe(const std::string& topic, QosProfile profile,
                                             typename Subscription<T>::Callback callback = {},
                                             SubscriptionOptions subscription_options = {}) {
    typename Subscription<T>::SourcedCallback sourced;
    if (callback) sourced = [callback = std::move(callback)](const T& sample, const SampleSource&) { callback(sample); };
    return subscribe_sourced<T>(topic, profile, std::move(sourced), subscription_options);
  }
  // The same, with the sample's writer and sequence number passed to the callback.
  template <class T>
  std::shared_ptr<Subscription<T>> subscribe_sourced(const std::string& topic, QosProfile profile,
                                                     typename Subscription<T>::SourcedCallback callback,
                                                     SubscriptionOptions subscription_options = {}) {
    auto subscription = std::make_shared<Subscription<T>>(*this, topic, std::move(callback), subscription_options);
    subscription->reader = create_reader(topic, make_type<T>(), profile, subscription.get(), subscription_options.history,
                                         subscription_options.tracked);
    keep_alive_.push_back(subscription);
    return subscription;
  }

  // Runs `task` every `period` of the node's clock, from spin(). Register before spin().
  void every(std::chrono::nanoseconds period, std::function<void()> task);
  // Runs tasks until shutdown is requested (signal or stop()).
  void spin();
  void stop() { stop_requested_ = true; }
  bool stopping() const;

  // The node's time: UTC ns (Wall) or simulated ns (Sim, Master).
  int64_t now_ns() const;
  void set_time_ns(int64_t time_ns);  // Master only

  NodeCounters& counters() { return counters_; }
  // What the heartbeat reports. A change of state is published at once (by the heartbeat
  // thread, with its detail), not only at the next period: a state shorter than the period
  // (a 0.5 s sensor dropout under the 1 s heartbeat, or nearly any state of a lockstep run
  // faster than real time) would otherwise never be seen. A new detail in the same state
  // goes out with the next periodic heartbeat.
  void set_state(msg::ParticipantState state, const std::string& detail);

  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }

  // Lockstep bookkeeping (docs/lockstep.md), used by Publisher, Subscription and
  // LockstepMaster. Samples are counted per writer by their RTPS sequence numbers.
  void note_writer(const WriterKey& key);
  void note_published(const WriterKey& key, uint64_t sequence);
  // Every sample received on a tracked subscription, valid or not: a dropped sample
  // is delivered too (a bad sample cannot stall a step), and since the number comes
  // from DDS, not from the sample, a bad header cannot claim more than it is.
  void note_received(const WriterKey& key, uint64_t sequence);
  // This node's tracked writers, with the last sequence number each wrote.
  SampleCounts writers() const;
  // Per writer, the last sequence published since the previous call.
  SampleCounts take_published();
  // Per writer, what this node holds beyond what the clocks named so far (writers
  // outside lockstep, or peers' samples of the current step): for the acknowledgement.
  SampleCounts unannounced() const;
  // Adds a clock's deliveries to what this node must hold before its next due step.
  void note_announced(const SampleCounts& deliveries);
  // Waits until every sample announced so far on a topic this node subscribes to has
  // arrived. On timeout gives up what did not come (the bar drops to what arrived, so
  // one bogus number costs one timeout) and returns false.
  bool wait_announced(std::chrono::nanoseconds timeout);
  // Waits until every listed sample on a topic this node subscribes to has arrived.
  // With security, before a participant's first output (spin() calls it; a bridge that
  // runs its own loop, before its first step): waits for the links to the peers started
  // with it (all discovered within a second) to authenticate. Of a link that does not
  // within security_link_timeout_s and carries something between the two (their
  // permissions), one side ends for a restart (secure_links.hpp): false when this one
  // does (request_exit(kRelinkExitCode) is made) or shutdown was asked. True at once
  // without security.
  bool await_secure_links();
  bool wait_received(const SampleCounts& required, std::chrono::nanoseconds timeout);
  // Lockstep: may the current step read this sample? Only what a clock named.
  bool visible(const WriterKey& key, uint64_t sequence, uint64_t* named_at_step = nullptr) const;
  // Makes the listed samples (and everything before them of the same writer) visible,
  // as named at `step`. Participants: all announced samples; the master: the ones it read.
  void set_visible(const SampleCounts& cuts, uint64_t step);
  void set_visible_announced(uint64_t step);

 private:
  template <class T>
  static eprosima::fastdds::dds::TypeSupport make_type() {
    return eprosima::fastdds::dds::TypeSupport(new typename reflect::PubSubTypeOf<T>::type());
  }
  eprosima::fastdds::dds::Topic* topic_for(const std::string& name, eprosima::fastdds::dds::TypeSupport type);
  bool data_sharing_allowed() const;
  std::string refusal_reason(const char* action) const;
  eprosima::fastdds::dds::DataWriter* create_writer(const std::string& topic, eprosima::fastdds::dds::TypeSupport type,
                                                    QosProfile profile);
  eprosima::fastdds::dds::DataReader* create_reader(const std::string& topic, eprosima::fastdds::dds::TypeSupport type,
                                                    QosProfile profile,
                                                    eprosima::fastdds::dds::DataReaderListener* listener,
                                                    bool history, bool tracked);
  void spin_wall();
  void spin_sim();
  void heartbeat_loop();
  void publish_heartbeat(msg::ParticipantState state, const std::string& detail);

  struct Task {
    std::chrono::nanoseconds period;
    std::function<void()> run;
    std::chrono::steady_clock::time_point next_wall{};
    int64_t next_sim_ns = 0;
  };

  // The process's spdlog default logger, through which every node of the process logs
  // (from its main loop, heartbeat thread and receive threads): made by the first node
  // alive in the process and named after it, kept while any node lives (a later node
  // sets only its level), dropped with the last. A node that replaced it, or dropped it
  // while another node lived, pulled it from under that node's threads (a use after
  // free, or a null default logger; tests/tsan/README.md). First: the last member to go.
  struct LoggerLease {
    LoggerLease(const std::string& name, const std::string& level);
    ~LoggerLease();
    LoggerLease(const LoggerLease&) = delete;
    LoggerLease& operator=(const LoggerLease&) = delete;
  };
  LoggerLease logger_lease_;
  NodeOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::vector<std::shared_ptr<void>> keep_alive_;
  std::vector<Task> tasks_;
  NodeCounters counters_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<int64_t> sim_time_ns_{0};
  // Watchdog: steady-clock time of the main loop's last progress, 0 while not spinning.
  std::atomic<int64_t> loop_progress_ns_{0};
  void note_progress();
  bool watchdog_reported_ = false;  // heartbeat thread only

  // Lockstep state.
  mutable std::mutex lockstep_mutex_;
  std::condition_variable received_cv_;
  SampleCounts received_;
  SampleCounts published_since_ack_;
  SampleCounts writers_;
  SampleCounts announced_;  // every delivery the clocks named so far
  std::map<std::string, int> subscribed_topics_;  // tracked subscriptions only
  struct Cut {
    uint64_t sequence = 0;
    uint64_t step = 0;
  };
  std::map<WriterKey, Cut> visible_;
  std::mutex clock_mutex_;
  std::condition_variable clock_cv_;
  std::deque<msg::Clock> clock_queue_;
  std::shared_ptr<Subscription<msg::Clock>> clock_subscription_;
  std::shared_ptr<Publisher<msg::StepAck>> ack_publisher_;
  std::shared_ptr<Publisher<msg::LockstepAnnounce>> announce_publisher_;

  // Health.
  std::mutex state_mutex_;
  std::condition_variable state_cv_;
  msg::ParticipantState state_ = msg::PARTICIPANT_STARTING;
  std::string state_detail_;
  // Changes not yet published. Bounded: a participant that changes state faster than
  // heartbeats go out loses the oldest of them, never the current state.
  static constexpr size_t kMaxQueuedStateChanges = 16;
  std::deque<std::pair<msg::ParticipantState, std::string>> state_changes_;
  std::shared_ptr<Publisher<msg::Heartbeat>> heartbeat_publisher_;  // none for an identity that may not write health
  std::thread heartbeat_thread_;

  // DDS-Security links (secure_links.hpp): the participant's listener when secured.
  std::unique_ptr<PeerLinks> peer_links_;
  std::set<std::string> links_reported_;  // heartbeat thread only
  std::chrono::steady_clock::time_point created_at_ = std::chrono::steady_clock::now();
  // A secured participant's heartbeat says "starting" until await_secure_links is done.
  std::atomic<bool> links_settled_{true};
  bool settle_done_ = false;
  bool settle_links();
  bool link_matters(const PeerLinks::Peer& peer) const;
  void check_links();
};

// ---- template implementations ----

template <class T>
bool Publisher<T>::publish(T& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sample.header().stamp_ns() == 0) sample.header().stamp_ns(node_.now_ns());
  if (sample.header().frame_id().size() == 0) sample.header().frame_id("world");
  sample.header().seq(seq_ + 1);
  if (!write_locked(sample)) return false;
  ++seq_;
  return true;
}

template <class T>
bool Publisher<T>::publish_as_is(const T& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!write_locked(const_cast<T&>(sample))) return false;
  seq_ = sample.header().seq();
  return true;
}

template <class T>
bool Publisher<T>::write_locked(T& sample) {
  if (auto error = finite_error(sample)) {
    node_.counters().rejected++;
    if (auto suppressed = refused_log_.allow())
      spdlog::error("refusing to publish on '{}': non-finite {} ({} more refused)", topic_, *error, *suppressed);
    return false;
  }
  eprosima::fastrtps::rtps::WriteParams params;
  if (!writer_->write(&sample, params)) {
    spdlog::error("write on '{}' failed", topic_);
    return false;
  }
  if (tracked_) {
    node_.counters().published++;
    node_.note_published(WriterKey{topic_, guid_},
                         static_cast<uint64_t>(params.sample_identity().sequence_number().to64long()));
  }
  return true;
}

template <class T>
std::vector<WriterGuid> Publisher<T>::matched_participants() const {
  return matched_reader_participants(writer_);
}

template <class T>
size_t Publisher<T>::matched() const {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return static_cast<size_t>(status.current_count);
}

template <class T>
bool Publisher<T>::wait_for_matched(size_t count, std::chrono::nanoseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (matched() < count) {
    if (std::chrono::steady_clock::now() >= end || node_.stopping()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

template <class T>
bool Publisher<T>::flush(std::chrono::nanoseconds timeout) const {
  const eprosima::fastrtps::Duration_t wait(static_cast<double>(timeout.count()) * 1e-9);
  return writer_->wait_for_acknowledgments(wait) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

template <class T>
std::optional<T> Subscription<T>::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!node_.options().lockstep || !options_.tracked) return latest_;
  // Per writer the newest sample a clock named; across writers, the one named last.
  const T* best = nullptr;
  uint64_t best_step = 0;
  const WriterGuid* best_writer = nullptr;
  for (const auto& writer : history_) {
    for (auto it = writer.entries.rbegin(); it != writer.entries.rend(); ++it) {
      uint64_t step = 0;
      if (!node_.visible(WriterKey{topic_, writer.writer}, it->sequence, &step)) continue;
      const bool better = !best || step > best_step ||
                          (step == best_step && (it->sample.header().stamp_ns() > best->header().stamp_ns() ||
                                                 (it->sample.header().stamp_ns() == best->header().stamp_ns() &&
                                                  writer.writer > *best_writer)));
      if (better) {
        best = &it->sample;
        best_step = step;
        best_writer = &writer.writer;
      }
      break;
    }
  }
  if (!best) return std::nullopt;
  return *best;
}

template <class T>
size_t Subscription<T>::matched() const {
  eprosima::fastdds::dds::SubscriptionMatchedStatus status;
  reader->get_subscription_matched_status(status);
  return static_cast<size_t>(status.current_count);
}

template <class T>
void Subscription<T>::close() {
  std::lock_guard<std::mutex> lock(callback_mutex_);
  closed_ = true;
  callback_ = {};
}

template <class T>
void Subscription<T>::on_data_available(eprosima::fastdds::dds::DataReader* data_reader) {
  std::lock_guard<std::mutex> callback_lock(callback_mutex_);
  if (closed_) return;
  T sample;
  eprosima::fastdds::dds::SampleInfo info;
  while (data_reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const SampleSource source{guid_of(info.sample_identity.writer_guid()),
                              static_cast<uint64_t>(info.sample_identity.sequence_number().to64long())};
    node_.counters().received++;
    std::optional<std::string> error = validation_error(sample);
    if (error && !options_.check_ranges) {
      error = finite_error(sample);
      if (error) *error = "non-finite " + *error;
    }
    if (error) {
      rejected_++;
      node_.counters().rejected++;
      if (auto suppressed = rejected_log_.allow())
        spdlog::warn("dropped a sample on '{}': {} ({} more dropped since the last report)", topic_, *error,
                     *suppressed);
      if (options_.tracked) node_.note_received(WriterKey{topic_, source.writer}, source.sequence);
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = sample;
      if (node_.options().lockstep && options_.tracked) {
        auto it = std::find_if(history_.begin(), history_.end(),
                               [&](const WriterHistory& h) { return h.writer == source.writer; });
        if (it == history_.end()) {
          if (history_.size() >= kWriters) {
            auto oldest = std::min_element(history_.begin(), history_.end(), [](const auto& a, const auto& b) {
              return a.last_arrival < b.last_arrival;
            });
            spdlog::warn("'{}': more than {} writers; forgetting the samples of {}", topic_, kWriters,
                         guid_text(oldest->writer));
            history_.erase(oldest);
          }
          history_.push_back(WriterHistory{source.writer, {}, 0});
          it = std::prev(history_.end());
        }
        it->entries.push_back(Entry{source.sequence, sample});
        if (it->entries.size() > kHistory) it->entries.pop_front();
        it->last_arrival = ++arrivals_;
      }
    }
    count_++;
    if (callback_) callback_(sample, source);
    // After the callback: a lockstep step waiting for this sample sees its effects.
    if (options_.tracked) node_.note_received(WriterKey{topic_, source.writer}, source.sequence);
  }
}

}  // namespace autotrans::runtime
