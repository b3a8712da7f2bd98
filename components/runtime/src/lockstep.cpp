#include "autotrans/runtime/lockstep.hpp"

#include <algorithm>

namespace autotrans::runtime {

namespace {

SubscriptionOptions housekeeping() {
  SubscriptionOptions options;
  options.tracked = false;
  return options;
}

}  // namespace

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
  clock_publisher_ = node_.housekeeping_publisher<msg::Clock>("clock", QosProfile::Clock);
  announce_subscription_ = node_.subscribe_sourced<msg::LockstepAnnounce>(
      "lockstep/announce", QosProfile::Latched,
      [this](const msg::LockstepAnnounce& a, const SampleSource& s) { on_announce(a, s); }, housekeeping());
  ack_subscription_ = node_.subscribe_sourced<msg::StepAck>(
      "lockstep/ack", QosProfile::Lockstep, [this](const msg::StepAck& a, const SampleSource& s) { on_ack(a, s); },
      housekeeping());
  // Volatile: only the latest heartbeats matter, and a transient-local reader (the
  // lockstep QoS) could never match the heartbeat writers of the participants outside
  // lockstep on the domain (launcher, tools), each of which would then log the mismatch.
  SubscriptionOptions heartbeats = housekeeping();
  heartbeats.history = false;
  heartbeat_subscription_ = node_.subscribe_sourced<msg::Heartbeat>(
      "health", QosProfile::Status, [this](const msg::Heartbeat& h, const SampleSource& s) { on_heartbeat(h, s); },
      heartbeats);
}

LockstepMaster::~LockstepMaster() {
  announce_subscription_->close();
  ack_subscription_->close();
  heartbeat_subscription_->close();
}

void LockstepMaster::note_determinism_lost(std::string why) {
  spdlog::warn("lockstep: {}; this run is not reproducible", why);
  determinism_lost_.push_back(std::move(why));
}

void LockstepMaster::on_heartbeat(const msg::Heartbeat& heartbeat, const SampleSource& source) {
  std::lock_guard<std::mutex> lock(mutex_);
  states_[heartbeat.vehicle() + "/" + heartbeat.participant()] = heartbeat.state();
  auto it = members_.find(heartbeat.vehicle() + "/" + heartbeat.participant());
  // Only the member's own process keeps it alive (not an old one, not a namesake).
  if (it != members_.end() && same_participant(it->second.participant, source.writer))
    it->second.last_heard = std::chrono::steady_clock::now();
}

std::vector<std::string> LockstepMaster::lost() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lost_;
}

std::vector<std::string> LockstepMaster::determinism_lost() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> reasons = determinism_lost_;
  if (incomplete_steps_ > 0) reasons.push_back(std::to_string(incomplete_steps_) + " steps timed out");
  return reasons;
}

std::string LockstepMaster::reproducibility() const {
  const std::vector<std::string> reasons = determinism_lost();
  if (reasons.empty()) return "reproducible";
  std::string text = "not reproducible:";
  for (size_t i = 0; i < reasons.size(); ++i) text += (i ? "; " : " ") + reasons[i];
  return text;
}

size_t LockstepMaster::external_admitted() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return external_admitted_;
}

void LockstepMaster::on_announce(const msg::LockstepAnnounce& announce, const SampleSource& source) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string& name = announce.participant();
    auto existing = members_.find(name);
    if (announce.leaving()) {
      // Only the process that joined can say it leaves.
      if (existing == members_.end() || !same_participant(existing->second.participant, source.writer)) return;
      members_.erase(existing);
      if (stepped_) {
        departed_.insert(name);
        if (std::find(required_.begin(), required_.end(), name) != required_.end()) {
          spdlog::error("lockstep step {}: required participant {} left; the run cannot go on", current_step_, name);
          lost_.push_back(name);
          pending_required_loss_.push_back(name);
        } else {
          // When it stops answering depended on when it was stopped.
          note_determinism_lost(name + " left at step " + std::to_string(current_step_));
        }
      }
    } else {
      if (announce.period_ns() % period_ns_ != 0 || announce.offset_ns() % period_ns_ != 0) {
        spdlog::error("lockstep: {} wants period {} ns, not a multiple of the step {} ns; ignored", name,
                      announce.period_ns(), period_ns_);
        return;
      }
      // The same process announcing again (a repeat of the latched sample) changes nothing;
      // another process under a known name is a restart: a new member.
      const bool same_process = existing != members_.end() && same_participant(existing->second.participant, source.writer);
      const bool restarted = existing != members_.end() && !same_process;
      if (stepped_ && (restarted || departed_.count(name)))
        note_determinism_lost(name + " rejoined at step " + std::to_string(current_step_) +
                              (restarted ? " (a new process under the same name)" : ""));
      Member& member = members_[name];
      if (!same_process) {
        member = Member{};
        member.awaiting_first_ack = stepped_;
        member.participant = source.writer;
      }
      member.last_heard = std::chrono::steady_clock::now();
      member.period_ns = announce.period_ns();
      member.offset_ns = announce.offset_ns();
      for (const auto& [key, sequence] : counts_of(announce.writers())) member_writers_[key] = name;
      if (!same_process) {
        if (stepped_)
          spdlog::info("lockstep: {} joined at step {} (every {} ms); due from its first acknowledgement", name,
                       current_step_, announce.period_ns() * 1e-6);
        else
          spdlog::info("lockstep: {} joined (every {} ms)", name, announce.period_ns() * 1e-6);
      }
    }
  }
  cv_.notify_all();
}

void LockstepMaster::on_ack(const msg::StepAck& ack, const SampleSource& source) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = members_.find(ack.participant());
    if (it == members_.end()) return;
    // Nobody can answer a step that has not been sent, and only the member's own
    // process answers for it: any other acknowledgement (a stranger's, a corrupt one,
    // an old process's) would mark steps answered and put bogus samples into the next
    // clocks. Ignored, and said.
    const bool impostor = !same_participant(it->second.participant, source.writer);
    if (impostor || !stepped_ || ack.step() > current_step_) {
      if (auto suppressed = bogus_ack_log_.allow())
        spdlog::warn("lockstep: ignored an acknowledgement of step {} for {} from {}; {} ({} more since)", ack.step(),
                     ack.participant(), guid_text(source.writer),
                     impostor ? std::string("not the member's process")
                              : "the current step is " + std::to_string(current_step_),
                     *suppressed);
      return;
    }
    if (!it->second.acked_any || ack.step() > it->second.acked_step) it->second.acked_step = ack.step();
    it->second.acked_any = true;
    it->second.awaiting_first_ack = false;
    for (const auto& [key, sequence] : counts_of(ack.published())) {
      auto& pending = pending_deliveries_[key];
      pending = std::max(pending, sequence);
      member_writers_[key] = ack.participant();
    }
    for (const auto& [key, sequence] : counts_of(ack.unannounced())) {
      auto& reported = reported_unannounced_[key];
      reported = std::max(reported, sequence);
    }
  }
  cv_.notify_all();
}

void LockstepMaster::admit_external(const SampleCounts& reported, uint64_t step) {
  for (const auto& [key, sequence] : reported) {
    if (member_writers_.count(key)) continue;  // a member's sample: its own acknowledgement names it
    auto& admitted = admitted_[key];
    if (sequence <= admitted) continue;
    admitted = sequence;
    ++external_admitted_;
    auto& pending = pending_deliveries_[key];
    pending = std::max(pending, sequence);
    // Present before the run, a sample is reported in the first acknowledgements and
    // admitted at step 1 in every run; later, its step depends on when it arrived.
    if (step > 1)
      note_determinism_lost("a sample on '" + key.topic + "' from " + guid_text(key.writer) +
                            ", a writer outside lockstep, entered at step " + std::to_string(step));
    else
      spdlog::info("lockstep: admitted the sample on '{}' from {} (outside lockstep) at step {}", key.topic,
                   guid_text(key.writer), step);
  }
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
    bool ready = true;
    {
      // Every required member has joined, and every member's own clock reader is
      // matched: a member reads the clock without history, so one whose reader matched
      // after the first step was sent would miss it (readers of others do not count).
      const std::vector<WriterGuid> hearing = clock_publisher_->matched_participants();
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& name : required_) ready = ready && members_.count(name);
      for (const auto& [name, member] : members_)
        ready = ready && std::any_of(hearing.begin(), hearing.end(), [&](const WriterGuid& reader) {
                  return same_participant(reader, member.participant);
                });
    }
    if (ready) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::vector<std::string> LockstepMaster::not_started() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& name : required_) {
    const auto it = states_.find(name);
    if (it == states_.end() || (it->second != msg::PARTICIPANT_RUNNING && it->second != msg::PARTICIPANT_DEGRADED))
      names.push_back(name);
  }
  return names;
}

bool LockstepMaster::wait_until_started(std::chrono::nanoseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!node_.stopping()) {
    if (not_started().empty()) return true;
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

  StepReport report;
  std::vector<std::string> due;
  SampleCounts admitted_now;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_step_ = step;
    stepped_ = true;
    for (const auto& name : pending_required_loss_) report.lost.push_back(name);
    report.required_lost = !pending_required_loss_.empty();
    pending_required_loss_.clear();
    // Deliveries: what participants published answering the previous steps, what this
    // node published for this one, and what outsiders wrote that someone now holds.
    for (const auto& [key, sequence] : node_.take_published()) {
      auto& pending = pending_deliveries_[key];
      pending = std::max(pending, sequence);
      member_writers_[key] = node_.vehicle() + "/" + node_.name();
    }
    for (const auto& [key, sequence] : node_.unannounced()) {
      auto& reported = reported_unannounced_[key];
      reported = std::max(reported, sequence);
    }
    const size_t before = external_admitted_;
    if (lockstep_) admit_external(reported_unannounced_, step);  // in real time nobody waits: nothing to admit
    reported_unannounced_.clear();
    if (external_admitted_ != before)
      for (const auto& [key, sequence] : admitted_) admitted_now[key] = sequence;
    bool anyone_due = false;  // a member still awaiting its first acknowledgement included
    for (auto& [name, member] : members_) {
      if ((t - member.offset_ns) % member.period_ns != 0) continue;
      anyone_due = true;
      if (!member.awaiting_first_ack) due.push_back(name);
    }
    // In lockstep a clock is sent only at steps where a member is due (and every
    // kClockEvery steps for those that merely follow the time): a member acts only at
    // its due steps, and what the skipped clocks would have named, this one names, so
    // every member sees the same samples at the same steps as with a clock every step.
    // On a 1 kHz physics grid with INDI at 500 Hz, half the clocks and the wakeups of
    // every member at them are saved (docs/lockstep.md).
    if (lockstep_ && !anyone_due && step % kClockEvery != 0 && external_admitted_ == before) return report;
    clock.deliveries(samples_of(pending_deliveries_));
    node_.note_announced(pending_deliveries_);
    pending_deliveries_.clear();
  }
  clock_publisher_->publish(clock);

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
      departed_.insert(name);
      report.lost.push_back(name);
      const bool required = std::find(required_.begin(), required_.end(), name) != required_.end();
      report.required_lost = report.required_lost || required;
      note_determinism_lost(name + " was lost at step " + std::to_string(step));
      spdlog::error("lockstep step {}: {} is gone (no heartbeat for {:.1f} s){}", step, name,
                    1e-9 * static_cast<double>(member_timeout_.count()),
                    required ? "; it is required, the run cannot go on" : "; dropped from the run");
    }
    if (now >= end) break;
    cv_.wait_for(lock, std::chrono::milliseconds(20));
  }
  // Stopped while waiting (a signal, the end of the run): the step is not taken, so it
  // is neither late nor a loss of reproducibility.
  if (node_.stopping()) {
    report.stopped = true;
    return report;
  }
  for (const auto& name : due)
    if (!answered(name)) report.late.push_back(name);
  // The samples those participants published on topics this node reads must be here
  // before the caller reads them; so must outsiders' samples admitted at this step.
  SampleCounts needed = pending_deliveries_;
  lock.unlock();
  for (const auto& [key, sequence] : admitted_now) {
    auto& n = needed[key];
    n = std::max(n, sequence);
  }
  const bool arrived = node_.wait_received(needed, timeout_);
  node_.set_visible(needed, step);
  report.complete = report.late.empty() && report.lost.empty() && arrived;
  if (!report.complete) {
    node_.counters().deadlines_missed++;
    {
      std::lock_guard<std::mutex> count_lock(mutex_);
      ++incomplete_steps_;
    }
    std::string names;
    for (const auto& name : report.late) names += (names.empty() ? "" : ", ") + name;
    spdlog::warn("lockstep step {}: {}", step,
                 names.empty() ? std::string("published samples did not arrive in time") : "no answer from " + names);
  }
  return report;
}

}  // namespace autotrans::runtime
