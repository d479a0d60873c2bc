#pragma once
// The real-time flavour: SCHED_FIFO and locked memory where the kernel and the
// privileges allow; otherwise a warning and ordinary scheduling.
#include <string>

namespace pal {

struct RealtimeResult {
  bool fifo = false;
  bool locked = false;
  std::string message;   // what was done, or why not
};

RealtimeResult enter_realtime(int priority);

}  // namespace pal
