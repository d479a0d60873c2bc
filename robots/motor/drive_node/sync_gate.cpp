#include "robots/motor/drive_node/sync_gate.hpp"

#include <algorithm>

namespace drive_node {

SyncGate::SyncGate(bool lockstep, Process process, Hook before, Hook after)
    : lockstep_(lockstep), process_(std::move(process)), before_(std::move(before)), after_(std::move(after)) {}

bool SyncGate::has_sync() const { return std::any_of(buffer_.begin(), buffer_.end(), is_sync); }

void SyncGate::on_frame(const pal::can::Frame& f) {
  if (!lockstep_) {
    syncs_ += is_sync(f);
    return process_(f);
  }
  buffer_.push_back(f);
  if (open_ && is_sync(f)) flush();
}

void SyncGate::open_tick() {
  open_ = true;
  if (has_sync()) flush();
}

void SyncGate::flush() {
  before_();
  for (;;) {
    const pal::can::Frame f = buffer_.front();
    buffer_.pop_front();
    process_(f);
    if (is_sync(f)) break;
  }
  ++syncs_;
  open_ = false;
  after_();
}

bool SyncGate::close_without_sync() {
  if (!open_) return false;
  open_ = false;
  return true;
}

}  // namespace drive_node
