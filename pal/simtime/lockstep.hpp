#pragma once
// Lockstep over LCM. The sim (coordinator) publishes SIM_CLOCK for tick N and waits
// until every registered participant has acknowledged N on LOCKSTEP_ACK before it
// publishes N+1. Participants register on LOCKSTEP_REGISTER (and say when they leave).
// UDP can lose a datagram: the coordinator re-publishes a tick it waits on, and a
// participant re-acknowledges a tick it has already done, so a loss costs time, not a hang.
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cleaning/lockstep_ack_t.hpp"
#include "cleaning/lockstep_register_t.hpp"
#include "cleaning/sim_clock_t.hpp"
#include "pal/lcm/node.hpp"
#include "pal/simtime/sim_clock.hpp"

namespace pal {

inline constexpr const char* kClockChannel = "SIM_CLOCK";
inline constexpr const char* kRegisterChannel = "LOCKSTEP_REGISTER";
inline constexpr const char* kAckChannel = "LOCKSTEP_ACK";

// A process that follows the sim's clock; in lockstep it acknowledges each tick.
class LockstepParticipant {
 public:
  using TickFn = std::function<void(const cleaning::sim_clock_t&)>;
  LockstepParticipant(LcmNode& node, std::string name, bool lockstep, SimClock& clock);

  // Called once per new tick (not for a repeated one), before the acknowledgement.
  void on_tick(TickFn fn) { tick_fn_ = std::move(fn); }
  // Re-sends the registration until the first tick arrives; call from the loop.
  void keep_registered(int64_t wall_us);
  void leave();

  // A tick handler that must wait for something else (a CAN reply, say) before its
  // tick is done calls hold(); the tick is acknowledged at release(), not before.
  void hold() { held_ = true; }
  void release();
  bool held() const { return held_; }

  bool started() const { return last_tick_ >= 0; }
  bool stopping() const { return stopping_; }
  int64_t last_tick() const { return last_tick_; }
  int64_t repeated_ticks() const { return repeats_; }
  int64_t gaps() const { return gaps_; }   // ticks that never arrived (not lockstep)

 private:
  void handle(const cleaning::sim_clock_t& m);
  void ack(int64_t tick);

  LcmNode& node_;
  std::string name_;
  bool lockstep_;
  SimClock& clock_;
  TickFn tick_fn_;
  int64_t last_tick_ = -1;
  int64_t last_register_us_ = -1000000000;
  int64_t repeats_ = 0;
  int64_t gaps_ = 0;
  bool stopping_ = false;
  bool held_ = false;
  bool ack_pending_ = false;
};

// The sim's side.
class LockstepCoordinator {
 public:
  struct Options {
    std::vector<std::string> expected;   // wait for these before tick 0
    double resend_after_s = 0.2;         // re-publish a tick not acknowledged in time
    double drop_after_s = 10.0;          // a participant silent this long is dropped
    double start_timeout_s = 30.0;       // waiting for the expected participants
  };
  LockstepCoordinator(LcmNode& node, Options opt);

  // Waits (handling LCM) until every expected participant has registered.
  // Throws pal::Error naming the missing ones after start_timeout_s, or returns
  // false when `should_stop` says so.
  bool wait_for_participants(const std::function<bool()>& should_stop);
  // Publishes the tick and, in lockstep, waits for every participant's ack. Returns
  // false when `should_stop` interrupted the wait.
  bool tick(const cleaning::sim_clock_t& msg, const std::function<bool()>& should_stop);

  const std::set<std::string>& participants() const { return participants_; }
  const std::vector<std::string>& dropped() const { return dropped_; }
  int64_t resends() const { return resends_; }
  // For each participant, how many resends it was one of those that had not acknowledged:
  // who holds a slow run back (in user-mode Linux a lost or late message costs a resend).
  const std::map<std::string, int64_t>& late() const { return late_; }
  // "joh 12, recorder 3" (most first), or "" when no tick was published again.
  std::string late_summary() const;

 private:
  LcmNode& node_;
  Options opt_;
  std::set<std::string> participants_;
  std::map<std::string, int64_t> acked_;      // name -> last tick acked
  std::vector<std::string> dropped_;
  int64_t resends_ = 0;
  std::map<std::string, int64_t> late_;
};

}  // namespace pal
