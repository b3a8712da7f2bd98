#include "autotrans/runtime/lockstep.hpp"

#include <algorithm>

namespace autotrans::runtime {

LockstepMaster::LockstepMaster(Node& node, std::chrono::nanoseconds step_period, bool lockstep,
                               std::vector<std::string> required, std::chrono::nanoseconds timeout,
                               std::chrono::nanoseconds member_timeout)
    : node_(node),
      period_ns_(step_period.count()),
      lockstep_(lockstep),
      required_(std::move(required)),
      timeout_(timeout),
      member_timeout_(member_timeout) {
  if (node.options().clock != ClockSource::Master)
    throw std::logic_error("LockstepMaster needs a node with ClockSource::Master");
  if (period_ns_ <= 0) throw std::invalid_argument("LockstepMaster: step period must be positive");
  clock_publisher_ = node_.housekeeping_publisher<msg::Clock>("clock", QosProfile::Lockstep);
  announce_subscription_ = node_.subscribe<msg::LockstepAnnounce>(
      "lockstep/announce", QosProfile::Latched, [this](const msg::LockstepAnnounce& a) { on_announce(a); });
  ack_subscription_ =
      node_.subscribe<msg::StepAck>("lockstep/ack", QosProfile::Lockstep, [this](const msg::StepAck& a) { on_ack(a); });
  heartbeat_subscription_ = node_.subscribe<msg::Heartbeat>(
      "health", QosProfile::Status, [this](const msg::Heartbeat& h) { on_heartbeat(h); });
}

LockstepMaster::~LockstepMaster() {
  announce_subscription_->close();
  ack_subscription_->close();
  heartbeat_subscription_->close();
}

void LockstepMaster::on_heartbeat(const msg::Heartbeat& heartbeat) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = members_.find(heartbeat.vehicle() + "/" + heartbeat.participant());
  if (it != members_.end()) it->second.last_heard = std::chrono::steady_clock::now();
}

std::vector<std::string> LockstepMaster::lost() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lost_;
}

void LockstepMaster::on_announce(const msg::LockstepAnnounce& announce) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (announce.leaving()) {
      members_.erase(announce.participant());
    } else {
      if (announce.period_ns() % period_ns_ != 0 || announce.offset_ns() % period_ns_ != 0) {
        spdlog::error("lockstep: {} wants period {} ns, not a multiple of the step {} ns; ignored",
                      announce.participant(), announce.period_ns(), period_ns_);
        return;
      }
      const bool rejoin = members_.count(announce.participant()) != 0;
      Member& member = members_[announce.participant()];
      member.last_heard = std::chrono::steady_clock::now();
      if (!rejoin) member.awaiting_first_ack = stepped_;
      member.period_ns = announce.period_ns();
      member.offset_ns = announce.offset_ns();
      if (stepped_)
        spdlog::info("lockstep: {} joined at step {} (every {} ms); due from its first acknowledgement",
                     announce.participant(), current_step_, announce.period_ns() * 1e-6);
      else
        spdlog::info("lockstep: {} joined (every {} ms)", announce.participant(), announce.period_ns() * 1e-6);
    }
  }
  cv_.notify_all();
}

void LockstepMaster::on_ack(const msg::StepAck& ack) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = members_.find(ack.participant());
    if (it == members_.end()) return;
    // Nobody can answer a step that has not been sent: such an acknowledgement (a
    // stranger's, or a corrupt one) would mark steps answered ahead and put bogus
    // sequence numbers into every later clock. Ignored, and said.
    if (!stepped_ || ack.step() > current_step_) {
      if (auto suppressed = bogus_ack_log_.allow())
        spdlog::warn("lockstep: ignored an acknowledgement of step {} from {}; the current step is {} ({} more since)",
                     ack.step(), ack.participant(), current_step_, *suppressed);
      return;
    }
    if (!it->second.acked_any || ack.step() > it->second.acked_step) it->second.acked_step = ack.step();
    it->second.acked_any = true;
    it->second.awaiting_first_ack = false;
    for (const auto& sample : ack.published()) {
      auto& seq = pending_deliveries_[sample.topic()];
      seq = std::max(seq, sample.seq());
    }
  }
  cv_.notify_all();
}

std::vector<std::string> LockstepMaster::missing() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> absent;
  for (const auto& name : required_)
    if (!members_.count(name)) absent.push_back(name);
  return absent;
}

std::vector<std::string> LockstepMaster::participants() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [name, member] : members_) names.push_back(name);
  return names;
}

bool LockstepMaster::wait_for_participants(std::chrono::nanoseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!node_.stopping()) {
    size_t joined = 0;
    bool all_required = true;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      joined = members_.size();
      for (const auto& name : required_) all_required = all_required && members_.count(name);
    }
    // Every member must hear the clock before the first step is sent.
    if (all_required && clock_publisher_->matched() >= joined) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

LockstepMaster::StepReport LockstepMaster::step(uint64_t step) {
  const int64_t t = static_cast<int64_t>(step) * period_ns_;
  node_.set_time_ns(t);
  msg::Clock clock;
  clock.header().stamp_ns(t);
  clock.time_ns(t);
  clock.step(step);
  clock.step_period_ns(period_ns_);
  clock.lockstep(lockstep_);

  std::vector<std::string> due;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_step_ = step;
    stepped_ = true;
    // Deliveries: what participants published answering the previous steps, and
    // what this node published for this one.
    for (const auto& [topic, seq] : node_.take_published()) {
      auto& pending = pending_deliveries_[topic];
      pending = std::max(pending, seq);
    }
    for (const auto& [topic, seq] : pending_deliveries_) {
      msg::PublishedSample sample;
      sample.topic(topic);
      sample.seq(seq);
      clock.deliveries().push_back(sample);
    }
    pending_deliveries_.clear();
    for (auto& [name, member] : members_)
      if (!member.awaiting_first_ack && (t - member.offset_ns) % member.period_ns == 0) due.push_back(name);
  }
  clock_publisher_->publish(clock);

  StepReport report;
  if (!lockstep_) return report;
  // Wait for every due participant's acknowledgement of this step.
  std::unique_lock<std::mutex> lock(mutex_);
  const auto end = std::chrono::steady_clock::now() + timeout_;
  auto answered = [&](const std::string& name) {
    auto it = members_.find(name);
    return it == members_.end() || (it->second.acked_any && it->second.acked_step >= step);
  };
  while (!node_.stopping()) {
    if (std::all_of(due.begin(), due.end(), answered)) break;
    const auto now = std::chrono::steady_clock::now();
    // A due member not heard of for member_timeout is dead: drop it now rather than
    // wait out the step's timeout at every step it is due.
    for (const auto& name : due) {
      auto it = members_.find(name);
      if (it == members_.end() || answered(name) || now - it->second.last_heard < member_timeout_) continue;
      members_.erase(it);
      lost_.push_back(name);
      report.lost.push_back(name);
      const bool required = std::find(required_.begin(), required_.end(), name) != required_.end();
      report.required_lost = report.required_lost || required;
      spdlog::error("lockstep step {}: {} is gone (no heartbeat for {:.1f} s){}", step, name,
                    1e-9 * static_cast<double>(member_timeout_.count()),
                    required ? "; it is required, the run cannot go on" : "; dropped from the run");
    }
    if (now >= end) break;
    cv_.wait_for(lock, std::chrono::milliseconds(20));
  }
  for (const auto& name : due)
    if (!answered(name)) report.late.push_back(name);
  // The samples those participants published on topics this node reads must be here
  // before the caller reads them.
  std::vector<std::pair<std::string, uint64_t>> needed(pending_deliveries_.begin(), pending_deliveries_.end());
  lock.unlock();
  const bool arrived = node_.wait_received(needed, timeout_);
  node_.set_visible(needed);
  report.complete = report.late.empty() && report.lost.empty() && arrived;
  if (!report.complete) {
    node_.counters().deadlines_missed++;
    std::string names;
    for (const auto& name : report.late) names += (names.empty() ? "" : ", ") + name;
    spdlog::warn("lockstep step {}: {}", step,
                 names.empty() ? std::string("published samples did not arrive in time") : "no answer from " + names);
  }
  return report;
}

}  // namespace autotrans::runtime
