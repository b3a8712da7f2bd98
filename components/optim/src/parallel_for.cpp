#include "autotrans/optim/parallel_for.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace autotrans::optim {
namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace

ParallelFor::ParallelFor(int threads, double spin_microseconds) {
  if (threads < 1) {
    throw std::invalid_argument("ParallelFor: threads must be >= 1, got " + std::to_string(threads));
  }
  if (!(std::isfinite(spin_microseconds) && spin_microseconds >= 0.0)) {
    throw std::invalid_argument("ParallelFor: spin_microseconds must be finite and >= 0");
  }
  spin_nanoseconds_ = static_cast<long>(spin_microseconds * 1000.0);
  helpers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this] { helper_loop(); });
}

ParallelFor::~ParallelFor() {
  stopping_.store(true, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& helper : helpers_) helper.join();
}

void ParallelFor::dispatch(int count, Trampoline trampoline, void* body) {
  count_ = count;
  trampoline_ = trampoline;
  body_ = body;
  next_index_.store(0, std::memory_order_relaxed);
  busy_helpers_.store(static_cast<int>(helpers_.size()), std::memory_order_relaxed);
  // Release: a helper that sees the new generation also sees the job written above.
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  take_indices();
  // Acquire: every helper's writes are visible once it has checked out. A helper that is
  // not running (more threads than free cores) needs the core: yield after a while.
  for (long spins = 0; busy_helpers_.load(std::memory_order_acquire) != 0; ++spins) {
    if (spins < 4096) {
      cpu_relax();
    } else {
      std::this_thread::yield();
    }
  }
}

void ParallelFor::take_indices() {
  for (int i = next_index_.fetch_add(1, std::memory_order_relaxed); i < count_;
       i = next_index_.fetch_add(1, std::memory_order_relaxed)) {
    trampoline_(body_, i);
  }
}

void ParallelFor::helper_loop() {
  using Clock = std::chrono::steady_clock;
  std::uint64_t seen = 0;
  for (;;) {
    // Spin (a loop follows the last one within microseconds during an optimisation),
    // then sleep until the next generation.
    std::uint64_t current = generation_.load(std::memory_order_acquire);
    if (current == seen) {
      const Clock::time_point deadline = Clock::now() + std::chrono::nanoseconds(spin_nanoseconds_);
      while (current == seen && Clock::now() < deadline) {
        for (int k = 0; k < 32 && current == seen; ++k) {
          cpu_relax();
          current = generation_.load(std::memory_order_acquire);
        }
      }
      while (current == seen) {
        generation_.wait(seen, std::memory_order_acquire);
        current = generation_.load(std::memory_order_acquire);
      }
    }
    seen = current;
    if (stopping_.load(std::memory_order_relaxed)) return;
    take_indices();
    busy_helpers_.fetch_sub(1, std::memory_order_release);
  }
}

}  // namespace autotrans::optim
