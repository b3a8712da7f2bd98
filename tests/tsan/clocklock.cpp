// pthread_mutex_clocklock for the programs the ThreadSanitizer run starts (only those:
// tests/tsan/CMakeLists.txt adds this file to them in build-tsan).
//
// GCC 12's ThreadSanitizer intercepts pthread_mutex_lock and pthread_mutex_timedlock but
// not pthread_mutex_clocklock (glibc 2.30), which libstdc++'s std::timed_mutex and
// std::recursive_timed_mutex use for try_lock_for / try_lock_until on the steady clock.
// Fast DDS 2.9 takes most of its locks that way (its TimedMutex, RecursiveTimedMutex), so
// TSan saw each of those unlocks without the lock before it ("unlock of an unlocked
// mutex" in StatelessWriter::send_nts at the first write of the first test), and missed
// the ordering every such lock gives. Defined in the executable, this function is the
// one the dynamic linker binds Fast DDS's calls to; it turns the deadline into one on
// the realtime clock and calls pthread_mutex_timedlock, which TSan sees. The realtime
// deadline moves if the clock is set meanwhile: acceptable in a test, not in flight.
#include <pthread.h>
#include <time.h>

#include <cerrno>
#include <cstdint>

namespace {

constexpr int64_t kNanosecondsPerSecond = 1000000000;

int64_t nanoseconds(const timespec& t) { return static_cast<int64_t>(t.tv_sec) * kNanosecondsPerSecond + t.tv_nsec; }

}  // namespace

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock, const timespec* deadline) {
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(mutex, deadline);
  if (clock != CLOCK_MONOTONIC) return EINVAL;
  timespec now_on_clock{}, now_realtime{};
  clock_gettime(CLOCK_MONOTONIC, &now_on_clock);
  clock_gettime(CLOCK_REALTIME, &now_realtime);
  int64_t remaining = nanoseconds(*deadline) - nanoseconds(now_on_clock);
  if (remaining < 0) remaining = 0;  // past: timedlock still takes a free mutex
  const int64_t realtime_deadline = nanoseconds(now_realtime) + remaining;
  timespec converted{};
  converted.tv_sec = static_cast<time_t>(realtime_deadline / kNanosecondsPerSecond);
  converted.tv_nsec = static_cast<long>(realtime_deadline % kNanosecondsPerSecond);
  return pthread_mutex_timedlock(mutex, &converted);
}
