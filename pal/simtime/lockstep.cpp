#include "pal/simtime/lockstep.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

namespace pal {

LockstepParticipant::LockstepParticipant(LcmNode& node, std::string name, bool lockstep, SimClock& clock)
    : node_(node), name_(std::move(name)), lockstep_(lockstep), clock_(clock) {
  node_.subscribe<cleaning::sim_clock_t>(kClockChannel,
      [this](const cleaning::sim_clock_t& m, const std::string&, int64_t) { handle(m); }, 1000);
}

void LockstepParticipant::keep_registered(int64_t wall_us) {
  if (!lockstep_ || started()) return;
  if (wall_us - last_register_us_ < 200000) return;
  last_register_us_ = wall_us;
  cleaning::lockstep_register_t r;
  r.utime = wall_us;
  r.name = name_;
  r.join = true;
  node_.publish(kRegisterChannel, r);
}

void LockstepParticipant::leave() {
  if (!lockstep_) return;
  cleaning::lockstep_register_t r;
  r.utime = 0;
  r.name = name_;
  r.join = false;
  node_.publish(kRegisterChannel, r);
}

void LockstepParticipant::ack(int64_t tick) {
  cleaning::lockstep_ack_t a;
  a.name = name_;
  a.tick = tick;
  node_.publish(kAckChannel, a);
}

void LockstepParticipant::release() {
  held_ = false;
  if (ack_pending_) {
    ack_pending_ = false;
    ack(last_tick_);
  }
}

void LockstepParticipant::handle(const cleaning::sim_clock_t& m) {
  if (m.tick <= last_tick_) {
    ++repeats_;
    if (lockstep_ && m.tick == last_tick_ && !ack_pending_) ack(m.tick);   // our ack was lost
    return;
  }
  if (last_tick_ >= 0 && m.tick > last_tick_ + 1) gaps_ += m.tick - last_tick_ - 1;
  last_tick_ = m.tick;
  stopping_ = m.stopping;
  clock_.set(m.sim_utime);
  if (tick_fn_) tick_fn_(m);
  if (lockstep_ && m.lockstep) {
    if (held_) ack_pending_ = true;
    else ack(m.tick);
  }
}

LockstepCoordinator::LockstepCoordinator(LcmNode& node, Options opt) : node_(node), opt_(std::move(opt)) {
  node_.subscribe<cleaning::lockstep_register_t>(kRegisterChannel,
      [this](const cleaning::lockstep_register_t& r, const std::string&, int64_t) {
        if (r.join) {
          if (participants_.insert(r.name).second) {
            acked_.emplace(r.name, -1);
            spdlog::info("lockstep: participant '{}' joined", r.name);
          }
        } else if (participants_.erase(r.name)) {
          acked_.erase(r.name);
          spdlog::info("lockstep: participant '{}' left", r.name);
        }
      }, 1000);
  node_.subscribe<cleaning::lockstep_ack_t>(kAckChannel,
      [this](const cleaning::lockstep_ack_t& a, const std::string&, int64_t) {
        auto it = acked_.find(a.name);
        if (it != acked_.end()) it->second = std::max(it->second, a.tick);
      }, 1000);
}

bool LockstepCoordinator::wait_for_participants(const std::function<bool()>& should_stop) {
  const int64_t t0 = monotonic_us();
  for (;;) {
    std::vector<std::string> missing;
    for (const auto& e : opt_.expected)
      if (!participants_.count(e)) missing.push_back(e);
    if (missing.empty()) return true;
    if (should_stop()) return false;
    if (monotonic_us() - t0 > static_cast<int64_t>(opt_.start_timeout_s * 1e6)) {
      std::string names;
      for (const auto& m : missing) names += (names.empty() ? "" : ", ") + m;
      throw Error("lockstep: after {} s still waiting for participants: {}", opt_.start_timeout_s, names);
    }
    node_.handle(50);
  }
}

std::string LockstepCoordinator::late_summary() const {
  std::vector<std::pair<std::string, int64_t>> v(late_.begin(), late_.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string s;
  for (const auto& [name, n] : v) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", name, n);
  return s;
}

bool LockstepCoordinator::tick(const cleaning::sim_clock_t& msg, const std::function<bool()>& should_stop) {
  node_.publish(kClockChannel, msg);
  if (!msg.lockstep) {
    node_.drain();
    return true;
  }
  // The clock is read only when a wait brought nothing or every few messages: in
  // user-mode Linux each reading is a system call, and acknowledgements come in bursts.
  int64_t sent_us = -1, wait_start = -1;
  int unchecked = 0;
  for (;;) {
    bool all = true;
    for (const auto& [name, t] : acked_)
      if (t < msg.tick) { all = false; break; }
    if (all) return true;
    if (should_stop()) return false;
    if (node_.handle(5) && ++unchecked < 8) continue;
    unchecked = 0;
    const int64_t now = monotonic_us();
    if (sent_us < 0) sent_us = wait_start = now;
    if (now - sent_us > static_cast<int64_t>(opt_.resend_after_s * 1e6)) {
      node_.publish(kClockChannel, msg);
      ++resends_;
      sent_us = now;
      std::string names;
      for (const auto& [name, t] : acked_)
        if (t < msg.tick) {
          ++late_[name];
          names += (names.empty() ? "" : ", ") + name;
        }
      // The first few and then every hundredth: enough to say who, not a line a tick.
      if (resends_ <= 5 || resends_ % 100 == 0)
        spdlog::warn("lockstep: tick {} not acknowledged within {} s by {}; published again (resend {}; so far {})",
                     msg.tick, opt_.resend_after_s, names, resends_, late_summary());
    }
    if (now - wait_start > static_cast<int64_t>(opt_.drop_after_s * 1e6)) {
      for (auto it = acked_.begin(); it != acked_.end();) {
        if (it->second < msg.tick) {
          spdlog::error("lockstep: participant '{}' has not acknowledged tick {} for {} s; dropped "
                        "(the run goes on without it and is no longer reproducible)",
                        it->first, msg.tick, opt_.drop_after_s);
          dropped_.push_back(it->first);
          participants_.erase(it->first);
          it = acked_.erase(it);
        } else {
          ++it;
        }
      }
    }
  }
}

}  // namespace pal
