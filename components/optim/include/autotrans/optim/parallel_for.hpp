#pragma once
// A fixed team of threads that runs one loop body over the indices [0, count) at a time,
// for loops whose whole run lasts tens of microseconds (one cost evaluation of the
// trajectory optimiser). Starting threads per call or waking them through the kernel
// costs as much as the work, so the helpers are started once and, after a loop, spin for
// a while (`spin_microseconds`) before they sleep on a futex (std::atomic::wait).
//
// Scheduling is dynamic: every thread, the caller included, takes the next index from
// one atomic counter, so a helper that is descheduled or still waking up only means the
// others take more indices. Which thread runs an index is not deterministic; results are
// when every index writes only its own outputs and the caller combines them in index
// order afterwards.
//
// run() allocates nothing and must not be called concurrently or from inside a body.
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace autotrans::optim {

class ParallelFor {
 public:
  // threads >= 1 in total, the caller included (threads - 1 helpers are started).
  // Throws std::invalid_argument otherwise.
  explicit ParallelFor(int threads, double spin_microseconds = 200.0);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

  // Calls body(i) exactly once for every i in [0, count) and returns when all are done.
  // With one thread (or count < 2) the calls run in order on the caller.
  template <class Body>
  void run(int count, Body& body) {
    if (helpers_.empty() || count < 2) {
      for (int i = 0; i < count; ++i) body(i);
      return;
    }
    dispatch(count, &call<Body>, &body);
  }

 private:
  using Trampoline = void (*)(void* body, int index);
  template <class Body>
  static void call(void* body, int index) {
    (*static_cast<Body*>(body))(index);
  }
  void dispatch(int count, Trampoline trampoline, void* body);
  void take_indices();
  void helper_loop();

  std::vector<std::thread> helpers_;
  long spin_nanoseconds_ = 0;
  // The job, written by the caller before generation_ is released.
  int count_ = 0;
  Trampoline trampoline_ = nullptr;
  void* body_ = nullptr;
  std::atomic<std::uint64_t> generation_{0};  // one per run(); helpers wait for a new one
  std::atomic<int> next_index_{0};
  std::atomic<int> busy_helpers_{0};           // helpers not yet done with this generation
  std::atomic<bool> stopping_{false};
};

}  // namespace autotrans::optim
