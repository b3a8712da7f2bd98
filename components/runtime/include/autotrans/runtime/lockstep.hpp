// The clock master's half of the lockstep protocol (docs/lockstep.md). The
// simulator bridge owns one: per step it publishes `clock`, then waits until every
// participant due at that step has acknowledged it and until the samples they
// published on topics the master reads have arrived. Without lockstep it only
// publishes `clock` and never waits, for real-time simulation.
#pragma once

#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "autotrans/runtime/node.hpp"

namespace autotrans::runtime {

class LockstepMaster {
 public:
  // node must use ClockSource::Master. required: participants ("<vehicle>/<name>")
  // that must have joined before the first step. member_timeout: a member whose
  // heartbeat (`health`, from its own thread, every heartbeat_period_s) has not been
  // seen for this long, wall time, is dead: it is dropped from the protocol within
  // that time of its last heartbeat instead of costing every step it is due the full
  // `timeout` (a process killed without announcing that it leaves).
  LockstepMaster(Node& node, std::chrono::nanoseconds step_period, bool lockstep,
                 std::vector<std::string> required, std::chrono::nanoseconds timeout,
                 std::chrono::nanoseconds member_timeout = std::chrono::seconds(3));
  // Stops the callbacks into this object before it goes (the node outlives it).
  ~LockstepMaster();

  // Blocks until every required participant announced itself and can hear the
  // clock. False on timeout or shutdown; missing() names who is absent.
  bool wait_for_participants(std::chrono::nanoseconds timeout);
  // Real time: until every required participant's heartbeat says it is past its start
  // (running or degraded), at most `timeout` (false). The names of those that are not.
  bool wait_until_started(std::chrono::nanoseconds timeout);
  std::vector<std::string> not_started() const;
  std::vector<std::string> missing() const;

  struct StepReport {
    bool complete = true;                 // every due participant answered in time
    std::vector<std::string> late;        // who did not
    std::vector<std::string> lost;        // members found dead, or required ones that left, at this step
    bool required_lost = false;           // one of them was required: the run cannot go on
    bool stopped = false;                 // the node stopped while waiting: do not take the step
  };
  // Sets the node's time to step * period, publishes Clock for it and, in lockstep,
  // waits for the step to be answered. Call after publishing the step's own samples
  // (they go into the clock's deliveries) and before reading the commands for it.
  StepReport step(uint64_t step);
  // In lockstep, steps at which no member is due send no clock, except every kClockEvery-th.
  static constexpr uint64_t kClockEvery = 10;

  // Participants currently in the protocol.
  std::vector<std::string> participants() const;
  // Members dropped because they died, in the order found.
  std::vector<std::string> lost() const;
  // Why this run may not repeat bit for bit, in the order found: members lost, gone or
  // rejoined (a restarted process) during the run, samples of writers outside lockstep
  // admitted after the first step (when they entered depended on timing), steps that
  // timed out. Empty: same configuration and seed give the same run.
  std::vector<std::string> determinism_lost() const;
  // For the run's summary: "reproducible", or "not reproducible: <reasons>".
  std::string reproducibility() const;
  // Samples of writers outside lockstep admitted so far.
  size_t external_admitted() const;
  int64_t period_ns() const { return period_ns_; }

 private:
  struct Member {
    int64_t period_ns = 0;
    int64_t offset_ns = 0;
    uint64_t acked_step = 0;
    bool acked_any = false;
    // Joined after the first step: due only from its first acknowledgement, so the run
    // does not wait for a newcomer that has not heard a clock yet.
    bool awaiting_first_ack = false;
    std::chrono::steady_clock::time_point last_heard{};  // joined, or its latest heartbeat
    WriterGuid participant{};  // the DDS participant (GUID prefix) of the process that announced
  };
  void on_announce(const msg::LockstepAnnounce& announce, const SampleSource& source);
  void on_ack(const msg::StepAck& ack, const SampleSource& source);
  void on_heartbeat(const msg::Heartbeat& heartbeat, const SampleSource& source);
  void note_determinism_lost(std::string why);  // holds mutex_
  // Adds the outsiders among the reported samples to pending_deliveries_. Holds mutex_.
  void admit_external(const SampleCounts& reported, uint64_t step);

  Node& node_;
  int64_t period_ns_;
  bool lockstep_;
  std::vector<std::string> required_;
  std::chrono::nanoseconds timeout_;
  std::chrono::nanoseconds member_timeout_;
  std::shared_ptr<Publisher<msg::Clock>> clock_publisher_;
  std::shared_ptr<Subscription<msg::Heartbeat>> heartbeat_subscription_;
  std::shared_ptr<Subscription<msg::LockstepAnnounce>> announce_subscription_;
  std::shared_ptr<Subscription<msg::StepAck>> ack_subscription_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, Member> members_;
  std::map<std::string, msg::ParticipantState> states_;  // by "<vehicle>/<name>": the latest heartbeat
  std::vector<std::string> lost_;
  uint64_t current_step_ = 0;  // the last step whose clock went out
  bool stepped_ = false;
  RateLimitedLog bogus_ack_log_;
  // What acknowledgements of the previous step reported, for the next clock.
  SampleCounts pending_deliveries_;
  // What acknowledgements reported as held but not yet named by a clock.
  SampleCounts reported_unannounced_;
  // Writers of members (from announcements and acknowledgements) and of this node.
  std::map<WriterKey, std::string> member_writers_;
  // Writers outside lockstep, with the last sequence number admitted.
  SampleCounts admitted_;
  size_t external_admitted_ = 0;
  std::set<std::string> departed_;  // members lost or gone during the run
  std::vector<std::string> pending_required_loss_;  // required members that left, for the next report
  std::vector<std::string> determinism_lost_;
  uint64_t incomplete_steps_ = 0;
};

}  // namespace autotrans::runtime
