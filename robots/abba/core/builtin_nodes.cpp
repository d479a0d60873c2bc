#include "robots/abba/core/builtin_nodes.hpp"

#include "robots/abba/core/network.hpp"

namespace abba {

double TimerFd::update(const FdContext& ctx) {
  if (!started_) {
    start_s_ = ctx.now_s;
    started_ = true;
  }
  if (expired_) return 1.0;
  // A small tolerance so that a period that is a whole number of ticks expires on that
  // tick despite the rounding of tick * tick_s.
  return ctx.now_s - start_s_ >= period_s_ - 1e-9 ? 1.0 : 0.0;
}

bool TimerFd::set(double confidence, const FdContext& ctx) {
  if (confidence > 0.5) {
    expired_ = true;
  } else {
    expired_ = false;
    started_ = true;
    start_s_ = ctx.now_s;
  }
  return true;
}

CmStatus ScriptedCm::iterate(CmContext& ctx) {
  if (ctx.ticks_active == static_cast<std::uint64_t>(duration_)) {
    for (const auto& [fd, value] : effects_) ctx.net.set_fd_value(fd, value);
    if (finish_) return CmStatus::Finished;
  } else if (finish_ && ctx.ticks_active > static_cast<std::uint64_t>(duration_)) {
    return CmStatus::Finished;
  }
  return CmStatus::Running;
}

}  // namespace abba
