#include "autotrans/runtime/node.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <fnmatch.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "autotrans/runtime/shutdown.hpp"

namespace autotrans::runtime {

using namespace eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

// ---- options ----

ParamSchema runtime_schema() {
  ParamSchema schema;
  schema.text("vehicle", "uav0", {}, "topic namespace of this vehicle")
      .integer("domain_id", 0, 0, 232, "DDS domain id")
      .text("clock", "wall", {"wall", "sim"}, "wall: real time; sim: time from the simulator's clock topic")
      .boolean("lockstep", false, "answer every simulator step (needs clock: sim)")
      .number("lockstep_timeout_s", 10.0, 0.01, 3600.0, "wall time to wait for a step's inputs")
      .number("heartbeat_period_s", 1.0, 0.05, 60.0, "period of the health heartbeat")
      .number("watchdog_s", 5.0, 0.1, 3600.0,
              "the main loop counts as stalled (heartbeat: degraded) after this long without progress, s")
      .text("log_level", "info", {"trace", "debug", "info", "warn", "error", "off"}, "spdlog level")
      .text("transport", "default", {"default", "udp"}, "default: shared memory and UDP; udp: UDP only")
      .integer("injected_loss_percent", 0, 0, 100,
               "fault injection for tests: this share of the participant's outgoing data messages is dropped "
               "(Fast DDS's test UDPv4 transport; needs transport: udp); 0 in flight")
      .number("discovery_announcement_period_s", 0.5, 0.05, 10.0,
              "period of the participant announcements after the first ten (50 ms apart)")
      .boolean("security", false,
               "DDS-Security: authentication, access control and encryption (docs/security.md)")
      .text("security_dir", "", {},
            "with security: the directory scripts/security-setup made (relative: to the working directory)")
      .text("identity", "", {}, "with security: the identity to run as (empty: the participant's own)")
      .number("security_link_timeout_s", 4.0, 0.5, 600.0,
              "with security: a link to one of ours not authenticated this long after discovery is broken, and "
              "one of the pair restarts (docs/security.md)")
      .boolean("security_relink", true,
               "with security: of a broken link one side restarts (false: it is only reported; for measurements)");
  return schema;
}

std::string config_dir() {
  if (const char* dir = std::getenv("AUTOTRANS_CONFIG_DIR")) return dir;
  return std::string(AUTOTRANS_SOURCE_DIR) + "/config";
}

namespace {

void apply_env(Params& params, const char* variable, const char* key) {
  if (const char* value = std::getenv(variable)) params.set_value(key, value, std::string("env ") + variable, "", 0);
}

}  // namespace

// The files DDS-Security needs for `identity` in a directory made by
// scripts/security-setup; a missing one is a ConfigError naming it (and, for an unknown
// identity, the ones there are).
SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  SecurityFiles files;
  files.identity_ca = dir + "/ca.cert.pem";
  files.permissions_ca = dir + "/ca.cert.pem";
  files.governance = dir + "/governance.p7s";
  const std::string own = dir + "/identities/" + identity;
  files.certificate = own + "/cert.pem";
  files.private_key = own + "/key.pem";
  files.permissions = own + "/permissions.p7s";
  for (const std::string* file : {&files.identity_ca, &files.governance})
    if (!fs::is_regular_file(*file))
      throw ConfigError(*file, 0, "security_dir",
                        "missing: is '" + dir + "' a directory made by scripts/security-setup?");
  if (!fs::is_directory(own)) {
    std::string known;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(dir + "/identities", error))
      known += (known.empty() ? "" : ", ") + entry.path().filename().string();
    throw ConfigError(own, 0, "identity", "no identity '" + identity + "' in " + dir + " (there are: " +
                                              (known.empty() ? "none" : known) + ")");
  }
  for (const std::string* file : {&files.certificate, &files.private_key, &files.permissions})
    if (!fs::is_regular_file(*file)) throw ConfigError(*file, 0, "identity", "missing");
  return files;
}

void resolve_security(NodeOptions& options, const std::string& default_identity) {
  if (!options.security) return;
  if (options.security_dir.empty())
    throw ConfigError("", 0, "security_dir",
                      "security is on: name the directory scripts/security-setup made (security_dir: in "
                      "config/runtime.yaml, AUTOTRANS_SECURITY_DIR or --security-dir)");
  options.security_dir = std::filesystem::absolute(options.security_dir).lexically_normal().string();
  if (options.identity.empty()) options.identity = default_identity.empty() ? options.name : default_identity;
  security_files(options.security_dir, options.identity);  // fails now, naming what is missing
}

bool grants(const std::string& permissions_file, GrantAction action, const std::string& topic) {
  std::ifstream in(permissions_file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string open_tag = action == GrantAction::Publish ? "<publish>" : "<subscribe>";
  const std::string close_tag = action == GrantAction::Publish ? "</publish>" : "</subscribe>";
  for (size_t block = text.find(open_tag); block != std::string::npos; block = text.find(open_tag, block + 1)) {
    const size_t end = text.find(close_tag, block);
    for (size_t open = text.find("<topic>", block); open != std::string::npos && open < end;
         open = text.find("<topic>", open + 1)) {
      const size_t close = text.find("</topic>", open);
      if (close == std::string::npos) break;
      const std::string pattern = text.substr(open + 7, close - open - 7);
      if (fnmatch(pattern.c_str(), topic.c_str(), 0) == 0) return true;
    }
  }
  return false;
}

NodeOptions node_options_from_args(const std::string& name, std::vector<std::string>& args,
                                   const std::string& default_identity) {
  Params params(runtime_schema());
  std::string file = config_dir() + "/runtime.yaml";
  std::vector<std::pair<std::string, std::string>> flags;
  std::vector<std::string> rest;
  static const std::map<std::string, std::string> flag_keys = {
      {"--vehicle", "vehicle"}, {"--domain", "domain_id"}, {"--clock", "clock"},
      {"--log-level", "log_level"}, {"--transport", "transport"}, {"--security-dir", "security_dir"},
      {"--identity", "identity"}};
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--runtime-config" || flag_keys.count(arg)) {
      if (i + 1 >= args.size()) throw ConfigError("", 0, arg, "needs a value");
      if (arg == "--runtime-config") {
        file = args[++i];
      } else {
        flags.emplace_back(flag_keys.at(arg), args[++i]);
      }
    } else if (arg == "--lockstep") {
      flags.emplace_back("lockstep", "true");
    } else if (arg == "--security") {
      flags.emplace_back("security", "true");
    } else {
      rest.push_back(arg);
    }
  }
  params.load_file(file);
  apply_env(params, "AUTOTRANS_VEHICLE", "vehicle");
  apply_env(params, "AUTOTRANS_DOMAIN", "domain_id");
  apply_env(params, "AUTOTRANS_CLOCK", "clock");
  apply_env(params, "AUTOTRANS_LOCKSTEP", "lockstep");
  apply_env(params, "AUTOTRANS_TRANSPORT", "transport");
  apply_env(params, "AUTOTRANS_INJECTED_LOSS_PERCENT", "injected_loss_percent");
  apply_env(params, "AUTOTRANS_SECURITY", "security");
  apply_env(params, "AUTOTRANS_SECURITY_DIR", "security_dir");
  apply_env(params, "AUTOTRANS_IDENTITY", "identity");
  apply_env(params, "AUTOTRANS_SECURITY_RELINK", "security_relink");
  for (const auto& [key, value] : flags) params.set_value(key, value, "command line", "", 0);
  args = rest;

  NodeOptions options;
  options.name = name;
  options.vehicle = params.text("vehicle");
  if (options.vehicle.empty() || options.vehicle.find('/') != std::string::npos)
    throw ConfigError(params.origin("vehicle"), 0, "vehicle", "must be a non-empty name without '/'");
  options.domain_id = static_cast<int>(params.integer("domain_id"));
  options.clock = params.text("clock") == "sim" ? ClockSource::Sim : ClockSource::Wall;
  options.lockstep = params.boolean("lockstep");
  if (options.lockstep && options.clock != ClockSource::Sim)
    throw ConfigError(params.origin("lockstep"), 0, "lockstep", "lockstep needs clock: sim");
  options.lockstep_timeout_s = params.number("lockstep_timeout_s");
  options.heartbeat_period_s = params.number("heartbeat_period_s");
  options.watchdog_s = params.number("watchdog_s");
  options.log_level = params.text("log_level");
  options.transport = params.text("transport");
  options.injected_loss_percent = static_cast<int>(params.integer("injected_loss_percent"));
  // Loss is injected on the UDP path; over shared memory the samples would bypass it.
  if (options.injected_loss_percent > 0 && options.transport != "udp")
    throw ConfigError(params.origin("injected_loss_percent"), 0, "injected_loss_percent",
                      "needs transport: udp (shared memory would carry the samples around the lossy transport)");
  options.discovery_announcement_period_s = params.number("discovery_announcement_period_s");
  // Kept when security is off too: a launch or mission file may turn it on.
  options.security = params.boolean("security");
  options.security_dir = params.text("security_dir");
  options.identity = params.text("identity");
  options.security_link_timeout_s = params.number("security_link_timeout_s");
  options.security_relink = params.boolean("security_relink");
  if (const char* supervised = std::getenv("AUTOTRANS_SUPERVISED"); supervised && std::string(supervised) == "1")
    options.relink_role = RelinkRole::Restartable;
  if (options.security && options.security_dir.empty())
    throw ConfigError(params.origin("security_dir"), 0, "security_dir",
                      "security is on (" + params.origin("security") +
                          "): name the directory scripts/security-setup made (security_dir:, "
                          "AUTOTRANS_SECURITY_DIR or --security-dir)");
  // Fast DDS 2.9 with DDS-Security loses reliable, transient-local samples between
  // some pairs of participants that match while others authenticate: lockstep members
  // waited the whole lockstep timeout on inputs that never came (1 step per 10 s) and
  // announcements never reached the master (docs/security.md, 2026-12-21).
  if (options.security && options.lockstep)
    throw ConfigError(params.origin("security"), 0, "security",
                      "lockstep is not supported with DDS-Security (Fast DDS 2.9 loses lockstep samples "
                      "between secured participants; docs/security.md): fly secured in real time");
  resolve_security(options, default_identity);
  return options;
}

// ---- logging ----

const char* qos_policy_name(int policy_id) {
  switch (policy_id) {
    case DURABILITY_QOS_POLICY_ID: return "durability";
    case DEADLINE_QOS_POLICY_ID: return "deadline";
    case LIVELINESS_QOS_POLICY_ID: return "liveliness";
    case RELIABILITY_QOS_POLICY_ID: return "reliability";
    case OWNERSHIP_QOS_POLICY_ID: return "ownership";
    case DESTINATIONORDER_QOS_POLICY_ID: return "destination order";
    case PRESENTATION_QOS_POLICY_ID: return "presentation";
    case LATENCYBUDGET_QOS_POLICY_ID: return "latency budget";
    case DATAREPRESENTATION_QOS_POLICY_ID: return "data representation";
    default: return "a QoS policy";
  }
}

void report_incompatible_qos(const std::string& topic, const char* side, int policy_id, uint64_t total,
                             RateLimitedLog& log) {
  if (auto suppressed = log.allow())
    spdlog::warn("'{}': this {} found a {} on the topic with incompatible QoS ({}); nothing flows between them "
                 "({} such matches so far; lockstep endpoints are reliable and transient local, docs/lockstep.md)",
                 topic, side, std::string(side) == "reader" ? "writer" : "reader", qos_policy_name(policy_id), total);
}

namespace {

}  // namespace

// The writer side of the same report, and the readers it matched: a listener per
// writer, kept by the node.
class WriterQosListener : public DataWriterListener {
 public:
  explicit WriterQosListener(std::string topic) : topic_(std::move(topic)) {}
  void on_offered_incompatible_qos(DataWriter*, const OfferedIncompatibleQosStatus& status) override {
    report_incompatible_qos(topic_, "writer", static_cast<int>(status.last_policy_id),
                            static_cast<uint64_t>(status.total_count), log_);
  }
  void on_publication_matched(DataWriter*, const PublicationMatchedStatus& status) override {
    WriterGuid reader{};
    for (size_t i = 0; i < reader.size(); ++i) reader[i] = status.last_subscription_handle.value[i];
    std::lock_guard<std::mutex> lock(mutex_);
    if (status.current_count_change > 0) {
      readers_.insert(reader);
    } else if (status.current_count_change < 0) {
      readers_.erase(reader);
    }
  }
  std::vector<WriterGuid> reader_participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<WriterGuid> participants;
    for (WriterGuid reader : readers_) {
      std::fill(reader.begin() + 12, reader.end(), 0);
      participants.push_back(reader);
    }
    return participants;
  }

 private:
  std::string topic_;
  RateLimitedLog log_;
  mutable std::mutex mutex_;
  std::set<WriterGuid> readers_;
};

std::vector<WriterGuid> matched_reader_participants(DataWriter* writer) {
  const auto* listener = dynamic_cast<const WriterQosListener*>(writer->get_listener());
  return listener ? listener->reader_participants() : std::vector<WriterGuid>{};
}

std::optional<uint64_t> RateLimitedLog::allow() {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (last_.time_since_epoch().count() != 0 && now - last_ < period_) {
    ++suppressed_;
    return std::nullopt;
  }
  last_ = now;
  const uint64_t suppressed = suppressed_;
  suppressed_ = 0;
  return suppressed;
}

// ---- node ----

namespace {

// The nodes alive in this process and the name of the default logger the first made.
std::mutex g_logger_mutex;
int g_nodes_alive = 0;
std::string g_logger_name;

}  // namespace

Node::LoggerLease::LoggerLease(const std::string& name, const std::string& level) {
  std::lock_guard<std::mutex> lock(g_logger_mutex);
  if (g_nodes_alive == 0) {
    auto logger = spdlog::stderr_color_mt(name);
    logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
    logger->set_level(spdlog::level::from_str(level));
    spdlog::set_default_logger(logger);
    g_logger_name = name;
  } else {
    // Only its level changes, to the newest node's as before: an atomic store, safe
    // under the other nodes' threads.
    spdlog::default_logger_raw()->set_level(spdlog::level::from_str(level));
  }
  ++g_nodes_alive;
}

Node::LoggerLease::~LoggerLease() {
  std::lock_guard<std::mutex> lock(g_logger_mutex);
  if (--g_nodes_alive == 0) spdlog::drop(g_logger_name);
}

Node::Node(NodeOptions options)
    : logger_lease_(options.vehicle + "/" + options.name, options.log_level), options_(std::move(options)) {
  install_shutdown_handlers();

  DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
  qos.name(options_.vehicle + "/" + options_.name);
  // Discovery: a participant that misses another's first announcements (several start at
  // once, or one is busy) learns of it at the next periodic announcement; Fast DDS's 3 s
  // default made a new `topic pub` wait up to 6 s for the first match.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(options_.discovery_announcement_period_s);
  discovery.initial_announcements.count = 10;
  discovery.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 50000000);
  if (options_.transport == "udp" && options_.injected_loss_percent > 0) {
    // Fast DDS's test transport drops the stated share of DATA and DATA_FRAG submessages
    // at random as it sends them (to every destination independently); heartbeats,
    // acknowledgements and discovery pass, so reliable topics repair what is lost.
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    lossy->dropDataMessagesPercentage = static_cast<uint8_t>(options_.injected_loss_percent);
    lossy->dropDataFragMessagesPercentage = static_cast<uint8_t>(options_.injected_loss_percent);
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(lossy);
    spdlog::warn("fault injection: {} % of outgoing data messages are dropped", options_.injected_loss_percent);
  } else if (options_.transport == "udp") {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  if (options_.security) {
    const SecurityFiles checked = security_files(options_.security_dir, options_.identity);
    if (const auto days = certificate_days_left(checked.certificate, std::time(nullptr)); days && *days >= 0 && *days < 7)
      spdlog::warn("identity '{}': its certificate ({}) expires in {:.1f} days; make new identities with "
                   "scripts/security-setup",
                   options_.identity, checked.certificate, *days);
    // DDS-Security's builtin plugins (DDS-Security 1.1, sections 9.3-9.5): PKI-DH
    // authentication against the identity CA, access control by the signed governance
    // and this identity's signed permissions, AES-GCM-GMAC for what the governance
    // protects. Fast DDS checks the certificate and permissions here and refuses the
    // participant (create_participant fails) when they do not verify.
    const SecurityFiles files = security_files(options_.security_dir, options_.identity);
    auto& properties = qos.properties().properties();
    const auto set = [&](const std::string& key, const std::string& value) { properties.emplace_back(key, value); };
    set("dds.sec.auth.plugin", "builtin.PKI-DH");
    set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + files.identity_ca);
    set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + files.certificate);
    set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + files.private_key);
    set("dds.sec.access.plugin", "builtin.Access-Permissions");
    set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + files.permissions_ca);
    set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + files.governance);
    set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + files.permissions);
    set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    // Announced (propagated in discovery) so that both sides of a broken link agree on
    // which of them restarts (secure_links.hpp).
    properties.emplace_back(kRelinkProperty, std::to_string(static_cast<int>(options_.relink_role)), true);
    properties.emplace_back(kIdentityProperty, options_.identity, true);
    peer_links_ = std::make_unique<PeerLinks>(options_.participant_listener);
    // A tool (Fixed) says what it set at once: it may never call spin().
    links_settled_ = options_.relink_role == RelinkRole::Fixed;
  }
  // The listener is for discovery: without data_on_readers in its mask, since a
  // participant listener that takes that status keeps every reader's on_data_available
  // from being called (DDS hands "data on readers" to the highest listener that asks),
  // and the node's subscriptions would never see a sample (`record --all`).
  // Fast DDS's own log (errors only by default) for diagnosing discovery and security:
  // AUTOTRANS_DDS_LOG=warning shows its warnings too.
  if (const char* level = std::getenv("AUTOTRANS_DDS_LOG"); level && std::string(level) == "warning")
    eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Warning);
  participant_ = DomainParticipantFactory::get_instance()->create_participant(
      options_.domain_id, qos,
      peer_links_ ? static_cast<DomainParticipantListener*>(peer_links_.get()) : options_.participant_listener,
      StatusMask::all() >> StatusMask::data_on_readers());
  if (!participant_) {
    if (options_.security)
      throw std::runtime_error("DDS-Security refused identity '" + options_.identity + "' (" + options_.security_dir +
                               "): " + security_problem(security_files(options_.security_dir, options_.identity),
                                                        std::time(nullptr)));
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(options_.domain_id));
  }
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create DDS publisher/subscriber");

  // An identity without the right to write `health` (the observer writes nothing) runs
  // without a heartbeat rather than not at all; asked first, so that Fast DDS does not
  // log the refused writer as an error.
  if (!options_.security ||
      grants(security_files(options_.security_dir, options_.identity).permissions, GrantAction::Publish, "health")) {
    heartbeat_publisher_ = housekeeping_publisher<msg::Heartbeat>("health", QosProfile::Status);
  } else {
    spdlog::info("identity '{}' may not write 'health': no heartbeat", options_.identity);
  }
  if (options_.clock == ClockSource::Sim) {
    // Volatile: a participant that joins a running simulation starts at the current
    // step instead of replaying the last 256 (the master's writer keeps them). At the
    // start nothing is missed: the master sends the first step only once its clock
    // writer has matched every member's reader.
    SubscriptionOptions clock_options;
    clock_options.history = false;
    clock_options.tracked = false;
    clock_subscription_ = subscribe<msg::Clock>(
        "clock", QosProfile::Clock,
        [this](const msg::Clock& clock) {
          {
            std::lock_guard<std::mutex> lock(clock_mutex_);
            clock_queue_.push_back(clock);
          }
          clock_cv_.notify_all();
        },
        clock_options);
    if (options_.lockstep) {
      ack_publisher_ = housekeeping_publisher<msg::StepAck>("lockstep/ack", QosProfile::Lockstep);
      announce_publisher_ = housekeeping_publisher<msg::LockstepAnnounce>("lockstep/announce", QosProfile::Latched);
    }
  }
  heartbeat_thread_ = std::thread([this] { heartbeat_loop(); });
}

Node::~Node() {
  stop_requested_ = true;
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
  if (announce_publisher_) {
    msg::LockstepAnnounce leave;
    leave.participant(options_.vehicle + "/" + options_.name);
    leave.period_ns(1);
    leave.leaving(true);
    announce_publisher_->publish(leave);
    announce_publisher_->flush(std::chrono::milliseconds(500));
  }
  // Readers first, so no listener runs while its subscription object goes away.
  if (participant_) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

Topic* Node::topic_for(const std::string& name, TypeSupport type) {
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw std::runtime_error("topic '" + name + "' is already used with type " + it->second->get_type_name());
    return it->second;
  }
  if (type.register_type(participant_) != ReturnCode::RETCODE_OK &&
      participant_->find_type(type.get_type_name()).empty())
    throw std::runtime_error("cannot register type " + type.get_type_name());
  Topic* topic = participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create topic '" + name + "'");
  topics_[name] = topic;
  return topic;
}

// Data sharing hands samples over in shared memory past the RTPS layer, where DDS-Security
// signs and encrypts; a secured participant sends everything through it.
bool Node::data_sharing_allowed() const { return options_.transport != "udp" && !options_.security; }

// Under access control a refused endpoint is almost always one the identity's
// permissions do not grant; said so, with where they are.
std::string Node::refusal_reason(const char* action) const {
  if (!options_.security) return "";
  return ": identity '" + options_.identity + "' may not " + action + " it (its permissions: " +
         options_.security_dir + "/identities/" + options_.identity + "/permissions.xml; config/security.yaml)";
}

DataWriter* Node::create_writer(const std::string& topic, TypeSupport type, QosProfile profile) {
  const DataWriterQos qos = writer_qos(profile, options_.lockstep, data_sharing_allowed());
  auto listener = std::make_shared<WriterQosListener>(topic);
  DataWriter* writer = publisher_->create_datawriter(topic_for(topic, type), qos, listener.get(),
                                                     StatusMask::offered_incompatible_qos() <<
                                                         StatusMask::publication_matched());
  keep_alive_.push_back(listener);
  if (!writer) throw std::runtime_error("cannot create a writer for '" + topic + "'" + refusal_reason("publish"));
  return writer;
}

DataReader* Node::create_reader(const std::string& topic, TypeSupport type, QosProfile profile,
                                DataReaderListener* listener, bool history, bool tracked) {
  if (tracked) {
    std::lock_guard<std::mutex> lock(lockstep_mutex_);
    subscribed_topics_[topic]++;
  }
  DataReaderQos qos = reader_qos(profile, options_.lockstep, data_sharing_allowed());
  if (!history) qos.durability().kind = VOLATILE_DURABILITY_QOS;
  DataReader* reader = subscriber_->create_datareader(topic_for(topic, type), qos, listener,
                                                     StatusMask::data_available() << StatusMask::requested_incompatible_qos());
  if (!reader) throw std::runtime_error("cannot create a reader for '" + topic + "'" + refusal_reason("subscribe"));
  return reader;
}

bool Node::stopping() const { return stop_requested_.load() || shutdown_requested(); }

int64_t Node::now_ns() const {
  if (options_.clock == ClockSource::Wall)
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  return sim_time_ns_.load();
}

void Node::set_time_ns(int64_t time_ns) {
  if (options_.clock != ClockSource::Master) throw std::logic_error("set_time_ns: only the clock master sets time");
  sim_time_ns_ = time_ns;
}

void Node::set_state(msg::ParticipantState state, const std::string& detail) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    const bool changed = state != state_;
    state_ = state;
    state_detail_ = detail;
    // A new detail alone (a counter, a timing) waits for the periodic heartbeat: a
    // participant may update it at every frame, and heartbeats must not flood the bus.
    if (!changed) return;
    if (state_changes_.size() >= kMaxQueuedStateChanges) state_changes_.pop_front();
    state_changes_.emplace_back(state, detail);
  }
  state_cv_.notify_one();
}

void Node::every(std::chrono::nanoseconds period, std::function<void()> task) {
  if (period.count() <= 0) throw std::invalid_argument("every: period must be positive");
  tasks_.push_back(Task{period, std::move(task)});
}

WriterGuid guid_of(const eprosima::fastrtps::rtps::GUID_t& guid) {
  WriterGuid out{};
  std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, out.begin());
  std::copy(guid.entityId.value, guid.entityId.value + 4, out.begin() + 12);
  return out;
}

std::string guid_text(const WriterGuid& guid) {
  static const char* digits = "0123456789abcdef";
  std::string text;
  for (size_t i = 0; i < guid.size(); ++i) {
    if (i == 12) text += ':';
    text += digits[guid[i] >> 4];
    text += digits[guid[i] & 15];
  }
  return text;
}

SampleCounts counts_of(const std::vector<msg::PublishedSample>& samples) {
  SampleCounts counts;
  for (const auto& sample : samples) {
    WriterKey key{sample.topic(), {}};
    std::copy(sample.writer().begin(), sample.writer().end(), key.writer.begin());
    auto& sequence = counts[key];
    sequence = std::max(sequence, sample.seq());
  }
  return counts;
}

std::vector<msg::PublishedSample> samples_of(const SampleCounts& counts) {
  std::vector<msg::PublishedSample> samples;
  samples.reserve(counts.size());
  for (const auto& [key, sequence] : counts) {
    msg::PublishedSample sample;
    sample.topic(key.topic);
    std::copy(key.writer.begin(), key.writer.end(), sample.writer().begin());
    sample.seq(sequence);
    samples.push_back(std::move(sample));
  }
  return samples;
}

void Node::note_writer(const WriterKey& key) {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  writers_.emplace(key, 0);
}

void Node::note_published(const WriterKey& key, uint64_t sequence) {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  published_since_ack_[key] = sequence;
  writers_[key] = sequence;
}

void Node::note_received(const WriterKey& key, uint64_t sequence) {
  {
    std::lock_guard<std::mutex> lock(lockstep_mutex_);
    auto& last = received_[key];
    last = std::max(last, sequence);
  }
  received_cv_.notify_all();
}

SampleCounts Node::writers() const {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  return writers_;
}

SampleCounts Node::take_published() {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  SampleCounts published;
  published.swap(published_since_ack_);
  return published;
}

SampleCounts Node::unannounced() const {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  SampleCounts beyond;
  for (const auto& [key, sequence] : received_) {
    const auto it = announced_.find(key);
    if (it == announced_.end() || it->second < sequence) beyond[key] = sequence;
  }
  return beyond;
}

void Node::note_announced(const SampleCounts& deliveries) {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  for (const auto& [key, sequence] : deliveries) {
    auto& announced = announced_[key];
    announced = std::max(announced, sequence);
  }
}

bool Node::wait_announced(std::chrono::nanoseconds timeout) {
  SampleCounts required;
  {
    std::lock_guard<std::mutex> lock(lockstep_mutex_);
    required = announced_;
  }
  if (wait_received(required, timeout)) return true;
  // What did not come is given up, not kept as the bar for every later step.
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  for (auto& [key, sequence] : announced_) {
    if (!subscribed_topics_.count(key.topic)) continue;
    const auto it = received_.find(key);
    sequence = std::min(sequence, it == received_.end() ? uint64_t{0} : it->second);
  }
  return false;
}

bool Node::visible(const WriterKey& key, uint64_t sequence, uint64_t* named_at_step) const {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  const auto it = visible_.find(key);
  if (it == visible_.end() || sequence > it->second.sequence) return false;
  if (named_at_step) *named_at_step = it->second.step;
  return true;
}

void Node::set_visible(const SampleCounts& cuts, uint64_t step) {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  for (const auto& [key, sequence] : cuts) {
    Cut& cut = visible_[key];
    if (sequence > cut.sequence) cut = Cut{sequence, step};
  }
}

void Node::set_visible_announced(uint64_t step) {
  std::lock_guard<std::mutex> lock(lockstep_mutex_);
  for (const auto& [key, sequence] : announced_) {
    Cut& cut = visible_[key];
    if (sequence > cut.sequence) cut = Cut{sequence, step};
  }
}

bool Node::wait_received(const SampleCounts& required, std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(lockstep_mutex_);
  auto satisfied = [&] {
    for (const auto& [key, sequence] : required) {
      if (sequence == 0 || !subscribed_topics_.count(key.topic)) continue;  // 0: given up, nothing came
      auto it = received_.find(key);
      if (it == received_.end() || it->second < sequence) return false;
    }
    return true;
  };
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!satisfied()) {
    if (stopping()) return false;
    note_progress();  // waiting for inputs is progress: the loop is alive
    if (received_cv_.wait_until(lock, std::min(end, std::chrono::steady_clock::now() + std::chrono::milliseconds(50))) ==
            std::cv_status::timeout &&
        std::chrono::steady_clock::now() >= end)
      return satisfied();
  }
  return true;
}

void Node::note_progress() {
  loop_progress_ns_ = std::max<int64_t>(1, std::chrono::duration_cast<std::chrono::nanoseconds>(
                                               std::chrono::steady_clock::now().time_since_epoch())
                                               .count());
}

void Node::spin() {
  if (!await_secure_links()) return;
  set_state(msg::PARTICIPANT_RUNNING, "");
  note_progress();
  if (options_.clock == ClockSource::Sim) {
    spin_sim();
  } else {
    spin_wall();
  }
  loop_progress_ns_ = 0;
  set_state(msg::PARTICIPANT_STOPPING, "");
}

void Node::spin_wall() {
  const auto start = std::chrono::steady_clock::now();
  for (auto& task : tasks_) task.next_wall = start;
  while (!stopping()) {
    auto next = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    for (auto& task : tasks_) next = std::min(next, task.next_wall);
    std::this_thread::sleep_until(next);
    note_progress();
    const auto now = std::chrono::steady_clock::now();
    for (auto& task : tasks_) {
      if (now < task.next_wall || stopping()) continue;
      task.run();
      note_progress();
      task.next_wall += task.period;
      if (std::chrono::steady_clock::now() >= task.next_wall + task.period) {
        // More than a whole period late: count it and start afresh instead of bursting.
        counters_.deadlines_missed++;
        task.next_wall = std::chrono::steady_clock::now() + task.period;
      }
    }
  }
}

void Node::spin_sim() {
  // The step grid this node answers on: the gcd of its task periods.
  int64_t grid_ns = 0;
  for (const auto& task : tasks_) grid_ns = std::gcd(grid_ns, static_cast<int64_t>(task.period.count()));
  const std::string me = options_.vehicle + "/" + options_.name;
  if (options_.lockstep) {
    if (grid_ns == 0) throw std::logic_error("a lockstep participant needs at least one periodic task");
    msg::LockstepAnnounce announce;
    announce.participant(me);
    announce.period_ns(grid_ns);
    announce.offset_ns(0);
    announce.writers(samples_of(writers()));
    announce_publisher_->publish(announce);
    // Act on clocks only once the master has the announcement: before, it would ignore
    // this node's acknowledgements and take its samples for an outsider's. (A process
    // that replaces a killed one can take seconds to be discovered.)
    bool announced = false;
    while (!stopping() && !announced) {
      note_progress();
      announced = announce_publisher_->wait_for_matched(1, std::chrono::milliseconds(100)) &&
                  announce_publisher_->flush(std::chrono::milliseconds(100));
    }
  }
  bool first = true;
  const auto timeout = std::chrono::nanoseconds(static_cast<int64_t>(options_.lockstep_timeout_s * 1e9));
  while (!stopping()) {
    note_progress();
    msg::Clock clock;
    {
      std::unique_lock<std::mutex> lock(clock_mutex_);
      if (!clock_cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return !clock_queue_.empty(); })) continue;
      if (options_.lockstep) {
        clock = std::move(clock_queue_.front());
        clock_queue_.pop_front();
      } else {
        // Real time on the simulator's clock: only the newest time matters. After a stall
        // (the process starved or stopped) the backlog is skipped: working through it ran
        // the tasks on past times and stamped their outputs with them, and INDI found every
        // NMPC command stale for the 3 s of conformance_cpu_starvation.
        clock = std::move(clock_queue_.back());
        clock_queue_.clear();
      }
    }
    const int64_t t = clock.time_ns();
    sim_time_ns_ = t;
    if (options_.lockstep && clock.lockstep()) {
      note_announced(counts_of(clock.deliveries()));
      if (grid_ns == 0 || t % grid_ns != 0) continue;
      if (!wait_announced(timeout)) {
        if (stopping()) break;
        counters_.deadlines_missed++;
        spdlog::warn("step {}: inputs did not arrive within {} s; going on without them", clock.step(),
                     options_.lockstep_timeout_s);
      }
      set_visible_announced(clock.step());
      for (auto& task : tasks_)
        if (t % task.period.count() == 0) {
          task.run();
          note_progress();
        }
      msg::StepAck ack;
      ack.participant(me);
      ack.step(clock.step());
      ack.published(samples_of(take_published()));
      ack.unannounced(samples_of(unannounced()));
      ack_publisher_->publish(ack);
      continue;
    }
    // Simulated time without lockstep: run whatever is due, never wait. A task found a
    // whole period or more past its due time (the process was starved, or stopped) counts
    // a missed deadline, as in wall time, and runs once on the newest samples.
    for (auto& task : tasks_) {
      if (first) task.next_sim_ns = t;
      if (t >= task.next_sim_ns) {
        const int64_t period = task.period.count();
        if (t >= task.next_sim_ns + period) counters_.deadlines_missed++;
        task.run();
        note_progress();
        task.next_sim_ns = (t / period + 1) * period;
      }
    }
    first = false;
  }
}

void Node::heartbeat_loop() {
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(options_.heartbeat_period_s * 1e9));
  auto next = std::chrono::steady_clock::now();
  auto next_link_check = next;
  std::unique_lock<std::mutex> lock(state_mutex_);
  while (!stop_requested_.load()) {
    // Every change in the order it was made, then the periodic heartbeat when due.
    std::optional<std::pair<msg::ParticipantState, std::string>> report;
    if (!state_changes_.empty()) {
      report = std::move(state_changes_.front());
      state_changes_.pop_front();
    } else if (std::chrono::steady_clock::now() >= next) {
      report.emplace(state_, state_detail_);
      next += period;
    }
    if (peer_links_ && std::chrono::steady_clock::now() >= next_link_check) {
      next_link_check = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
      lock.unlock();
      check_links();
      lock.lock();
    }
    if (report) {
      lock.unlock();
      publish_heartbeat(report->first, report->second);
      lock.lock();
      continue;
    }
    // At most 20 ms: stop_requested_ is set without notifying.
    state_cv_.wait_until(lock, std::min(next, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)));
  }
  lock.unlock();
  set_state(msg::PARTICIPANT_STOPPING, "");
  publish_heartbeat(msg::PARTICIPANT_STOPPING, "");
}

bool Node::link_matters(const PeerLinks::Peer& peer) const {
  // What the peer's permissions let flow between us: some topic this node reads that the
  // peer may write, or writes that the peer may read. A peer whose permissions are not
  // here (another machine's identity) counts as mattering.
  const std::string file = options_.security_dir + "/identities/" + peer.identity + "/permissions.p7s";
  if (peer.identity.empty() || !std::filesystem::is_regular_file(file)) return true;
  std::vector<DataReader*> readers;
  subscriber_->get_datareaders(readers);
  for (DataReader* reader : readers)
    if (grants(file, GrantAction::Publish, reader->get_topicdescription()->get_name())) return true;
  std::vector<DataWriter*> writers;
  publisher_->get_datawriters(writers);
  for (DataWriter* writer : writers)
    if (grants(file, GrantAction::Subscribe, writer->get_topic()->get_name())) return true;
  return false;
}

bool Node::await_secure_links() {
  if (!peer_links_ || settle_done_) return true;
  const bool settled = settle_links();
  settle_done_ = settled;
  if (settled) {
    links_settled_ = true;
    // The state it set meanwhile goes out now, not with the next periodic heartbeat.
    std::unique_lock<std::mutex> lock(state_mutex_);
    state_changes_.emplace_back(state_, state_detail_);
    lock.unlock();
    state_cv_.notify_one();
  }
  return settled;
}

bool Node::settle_links() {
  // Peers started with this one are all discovered within the first second; wait that
  // long, then until each has authenticated or its link is found broken.
  using Clock = std::chrono::steady_clock;
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options_.security_link_timeout_s));
  const auto settle_until = created_at_ + std::chrono::seconds(1);
  const auto give_up = Clock::now() + 8 * timeout;
  std::ostringstream own;
  own << participant_->guid().guidPrefix;
  std::set<std::string> ignored;
  while (!stopping()) {
    const auto now = Clock::now();
    bool waiting = now < settle_until;
    for (const auto& peer : peer_links_->unlinked(now, std::chrono::nanoseconds(0))) {
      const auto age = now - peer.discovered_at;
      if (ignored.count(peer.prefix)) continue;
      if (age < timeout) {
        waiting = true;
        continue;
      }
      if (!link_matters(peer)) {
        ignored.insert(peer.prefix);
        spdlog::info("DDS-Security: the link to {} has not authenticated, but nothing flows between us", peer.name);
        continue;
      }
      // Of the pair, one restarts (secure_links.hpp); if the other one should and has
      // not within another timeout (it is past its own start), this one does.
      const bool mine = restarts_for_link(options_.relink_role, own.str(), peer.role, peer.prefix);
      if (options_.security_relink && options_.relink_role != RelinkRole::Fixed && (mine || age >= 2 * timeout)) {
        spdlog::error("DDS-Security: the link to {} ({}) has not authenticated {:.1f} s after its discovery (Fast "
                      "DDS 2.9 leaves some handshakes unfinished; docs/security.md): ending so that the launcher "
                      "starts this participant again (exit {})",
                      peer.name, peer.prefix, std::chrono::duration<double>(age).count(), kRelinkExitCode);
        request_exit(kRelinkExitCode);
        return false;
      }
      if (age >= 2 * timeout) {
        ignored.insert(peer.prefix);  // a tool, and the peer did not restart: check_links reports it
        continue;
      }
      waiting = true;  // the peer restarts for it
    }
    if (!waiting) {
      const auto [count, slowest] = peer_links_->authorized();
      spdlog::info("DDS-Security: {} links authenticated, the slowest in {:.2f} s", count,
                   std::chrono::duration<double>(slowest).count());
      return true;
    }
    if (now >= give_up) {
      spdlog::warn("DDS-Security: links still not authenticated after {:g} s; starting anyway",
                   8 * options_.security_link_timeout_s);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

void Node::check_links() {
  // After the start: reported, never acted on (a restart in flight would do more harm
  // than the link's absence; a participant that joins later settles its own links).
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options_.security_link_timeout_s));
  for (const auto& peer : peer_links_->unlinked(std::chrono::steady_clock::now(), 2 * timeout))
    if (links_reported_.insert(peer.prefix).second && link_matters(peer))
      spdlog::warn("DDS-Security: the link to {} ({}) has not authenticated {:g} s after its discovery; nothing "
                   "flows between us (docs/security.md)",
                   peer.name, peer.prefix, 2 * options_.security_link_timeout_s);
}

void Node::publish_heartbeat(msg::ParticipantState state, const std::string& detail) {
  msg::Heartbeat heartbeat;
  heartbeat.state(state);
  heartbeat.detail(detail);
  // Not started while its secured links are not settled, whatever it set: a bridge
  // holds the vehicle until its participants have started (await_secure_links).
  if (!links_settled_.load() && (state == msg::PARTICIPANT_RUNNING || state == msg::PARTICIPANT_DEGRADED)) {
    heartbeat.state(msg::PARTICIPANT_STARTING);
    heartbeat.detail("authenticating DDS-Security links");
  }
  // The watchdog: this thread's own liveness says nothing about the main loop's.
  if (const int64_t progress = loop_progress_ns_.load(); progress != 0) {
    const double stalled_s =
        1e-9 * static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       std::chrono::steady_clock::now().time_since_epoch())
                                       .count() -
                                   progress);
    if (stalled_s > options_.watchdog_s) {
      char line[96];
      std::snprintf(line, sizeof line, "main loop stalled for %.1f s (watchdog %.1f s)", stalled_s, options_.watchdog_s);
      if (!watchdog_reported_) spdlog::error("{}", line);
      watchdog_reported_ = true;
      heartbeat.state(msg::PARTICIPANT_DEGRADED);
      heartbeat.detail(std::string(line) + (heartbeat.detail().empty() ? "" : "; " + heartbeat.detail()));
    } else if (watchdog_reported_) {
      spdlog::info("main loop moving again");
      watchdog_reported_ = false;
    }
  }
  heartbeat.participant(options_.name);
  heartbeat.vehicle(options_.vehicle);
  heartbeat.samples_received(counters_.received.load());
  heartbeat.samples_rejected(counters_.rejected.load());
  heartbeat.samples_published(counters_.published.load());
  heartbeat.deadlines_missed(counters_.deadlines_missed.load());
  heartbeat.pid(static_cast<uint32_t>(getpid()));
  // Heartbeats carry wall time even in simulation: they are about the process.
  heartbeat.header().stamp_ns(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  if (heartbeat_publisher_) heartbeat_publisher_->publish(heartbeat);
}

}  // namespace autotrans::runtime
