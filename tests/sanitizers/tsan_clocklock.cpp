/// @file pthread_mutex_clocklock for TSan runs (LD_PRELOAD of the `tsan` test preset).
///
/// Debian's Fast DDS 2.9 locks its std::timed_mutex through pthread_mutex_clocklock (glibc 2.30+,
/// libstdc++'s try_lock_until on the steady clock). GCC 12's TSan runtime has no interceptor for
/// it, so it never sees those locks: every unlock is then "unlock of an unlocked mutex" and the
/// happens-before the mutex gives is lost (false races). This definition comes first in symbol
/// lookup and forwards to pthread_mutex_timedlock, which TSan intercepts, with the deadline moved
/// to CLOCK_REALTIME. The conversion is exact but for a clock step during the wait (tests only).
#include <pthread.h>

#include <cerrno>
#include <ctime>

extern "C" __attribute__((visibility("default"))) int pthread_mutex_clocklock(
    pthread_mutex_t* mutex, clockid_t clock, const struct timespec* abstime) {
  if (abstime == nullptr || abstime->tv_nsec < 0 || abstime->tv_nsec >= 1000000000L) return EINVAL;
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(mutex, abstime);
  if (clock != CLOCK_MONOTONIC) return EINVAL;  // the only two clocks glibc accepts here
  timespec now_clock{};
  timespec now_real{};
  clock_gettime(CLOCK_MONOTONIC, &now_clock);
  clock_gettime(CLOCK_REALTIME, &now_real);
  long long ns = (static_cast<long long>(abstime->tv_sec) - now_clock.tv_sec) * 1000000000LL +
                 (abstime->tv_nsec - now_clock.tv_nsec);
  if (ns < 0) ns = 0;
  long long real_ns = static_cast<long long>(now_real.tv_sec) * 1000000000LL + now_real.tv_nsec + ns;
  const timespec deadline{static_cast<time_t>(real_ns / 1000000000LL),
                          static_cast<long>(real_ns % 1000000000LL)};
  return pthread_mutex_timedlock(mutex, &deadline);
}
