#pragma once
// Lockstep for the drive side of a CAN bus. The drives act once per sim tick, when the
// master's SYNC of that tick arrives: they run their timers (heartbeats) and take every
// frame up to and including the SYNC, in bus order; frames after it wait for the next
// tick. So everything the drives send in a tick answers the master's batch of that tick,
// and the split is by the SYNC's place in the bus's FIFO, not by when a frame happens to
// arrive: every run processes the same frames in the same tick. Outside lockstep, frames
// pass straight through.
#include <cstdint>
#include <deque>
#include <functional>

#include "pal/can/frame.hpp"

namespace drive_node {

class SyncGate {
 public:
  using Process = std::function<void(const pal::can::Frame&)>;
  using Hook = std::function<void()>;
  // `before` runs when a tick's SYNC is about to be handled (advance the drives to the
  // tick's time), `after` when it has been (apply, publish, acknowledge the tick).
  SyncGate(bool lockstep, Process process, Hook before, Hook after);

  void on_frame(const pal::can::Frame& f);
  // Tick N has begun (its clock is known): handle its SYNC as soon as it is here.
  void open_tick();
  // Ends the open tick without a SYNC (the master is silent); returns true if one was open.
  bool close_without_sync();
  bool tick_open() const { return open_; }
  size_t buffered() const { return buffer_.size(); }
  int64_t syncs() const { return syncs_; }

  static bool is_sync(const pal::can::Frame& f) { return f.id == 0x080 && !f.extended && !f.remote && !f.error; }

 private:
  bool has_sync() const;
  void flush();

  bool lockstep_;
  Process process_;
  Hook before_, after_;
  bool open_ = false;
  std::deque<pal::can::Frame> buffer_;
  int64_t syncs_ = 0;
};

}  // namespace drive_node
