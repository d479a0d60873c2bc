#include "pal/posix/realtime.hpp"

#include <cerrno>
#include <cstring>
#include <sched.h>
#include <sys/mman.h>

#include <fmt/format.h>

namespace pal {

RealtimeResult enter_realtime(int priority) {
  RealtimeResult r;
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
    r.fifo = true;
  } else {
    r.message += fmt::format("SCHED_FIFO {} refused ({}); ", priority, std::strerror(errno));
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.locked = true;
  } else {
    r.message += fmt::format("mlockall refused ({}); ", std::strerror(errno));
  }
  if (r.fifo && r.locked) r.message = fmt::format("SCHED_FIFO priority {} with locked memory", priority);
  else r.message += "running with ordinary scheduling";
  return r;
}

}  // namespace pal
