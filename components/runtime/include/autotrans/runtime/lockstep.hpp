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
  std::vector<std::string> missing() const;

  struct StepReport {
    bool complete = true;                 // every due participant answered in time
    std::vector<std::string> late;        // who did not
    std::vector<std::string> lost;        // members found dead at this step (dropped)
    bool required_lost = false;           // one of them was required: the run cannot go on
  };
  // Sets the node's time to step * period, publishes Clock for it and, in lockstep,
  // waits for the step to be answered. Call after publishing the step's own samples
  // (they go into the clock's deliveries) and before reading the commands for it.
  StepReport step(uint64_t step);

  // Participants currently in the protocol.
  std::vector<std::string> participants() const;
  // Members dropped because they died, in the order found.
  std::vector<std::string> lost() const;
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
  };
  void on_announce(const msg::LockstepAnnounce& announce);
  void on_ack(const msg::StepAck& ack);
  void on_heartbeat(const msg::Heartbeat& heartbeat);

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
  std::vector<std::string> lost_;
  uint64_t current_step_ = 0;  // the last step whose clock went out
  bool stepped_ = false;
  RateLimitedLog bogus_ack_log_;
  // What acknowledgements of the previous step reported, for the next clock.
  std::map<std::string, uint64_t> pending_deliveries_;
};

}  // namespace autotrans::runtime
