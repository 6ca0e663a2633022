#include "zmpctl/host/realtime_clock.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace zmpctl {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

RealtimeSetup enter_realtime(int priority) {
  RealtimeSetup r;
  r.priority = priority;
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc == 0) {
    r.sched_fifo = true;
  } else {
    r.note += std::string("SCHED_FIFO not permitted (") + std::strerror(rc) +
              "), running with normal scheduling; grant CAP_SYS_NICE or an rtprio limit for real-time priority. ";
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.memory_locked = true;
  } else {
    r.note += std::string("mlockall failed (") + std::strerror(errno) + "), memory may page. ";
  }
  return r;
}

void leave_realtime(const RealtimeSetup& setup) noexcept {
  if (setup.sched_fifo) {
    sched_param sp{};
    sp.sched_priority = 0;
    (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  }
  if (setup.memory_locked) (void)munlockall();
}

}  // namespace zmpctl
