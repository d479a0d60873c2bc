#include "robots/motor/drive_node/tick_closer.hpp"

#include <algorithm>

namespace drive_node {

void TickCloser::on_master_ack(int64_t tick) {
  present_ = true;
  acked_ = std::max(acked_, tick);
}

void TickCloser::on_open(int64_t tick, int64_t wall_us) {
  open_tick_ = tick;
  open_wall_us_ = wall_us;
}

TickCloser::Verdict TickCloser::check(int64_t wall_us) {
  if (acked_ >= open_tick_) return Verdict::MasterDone;
  const double waited_s = static_cast<double>(wall_us - open_wall_us_) * 1e-6;
  if (present_) {
    if (waited_s < opt_.master_absent_s) return Verdict::Wait;
    present_ = false;   // until it acknowledges a tick again
    return Verdict::Timeout;
  }
  return waited_s < opt_.timeout_s ? Verdict::Wait : Verdict::Timeout;
}

}  // namespace drive_node
