// The tick (spec "One tick"), selection with the threshold reset and 10% decay, and
// correlation learning at activations and deactivations.
#include <algorithm>
#include <cmath>

#include "robots/abba/core/network.hpp"

namespace abba {

CmContext Network::make_cm_context() { return CmContext{now_s_, current_tick(), active_ticks_, *this}; }

void Network::tick(const std::function<void(Network&)>& before_update) {
  now_s_ = static_cast<double>(ticks_) * params_.tick_s;
  if (before_update) before_update(*this);
  update_conditions(now_s_);
  for (int i = 0; i < params_.steps_per_tick; ++i) spread_step();
  select();
  iterate_active();
}

bool Network::set_fd_value(FdId fd, double confidence) {
  if (!fd_alive(fd)) return false;
  return fds_[fd].impl->set(confidence, fd_context());
}

void Network::update_conditions(double now_s) {
  now_s_ = now_s;
  ++ticks_;  // from here on, the tick in progress is ticks_ - 1
  const FdContext ctx = fd_context();
  for (FdId f = 0; f < fds_.size(); ++f) {
    if (!fds_[f].alive) continue;
    double v = fds_[f].impl->update(ctx);
    if (!(v >= 0.0)) v = 0.0;  // also NaN
    if (v > 1.0) v = 1.0;
    c_[f] = v;
    holds_fd_[f] = v > params_.T ? 1 : 0;
  }
  // Once-only goals that hold are achieved and dropped; permanent ones are reported when
  // they come to hold.
  for (std::size_t i = 0; i < goals_.size();) {
    const bool h = holds(goals_[i].lit);
    if (goals_[i].kind == GoalKind::Once && h) {
      const Goal g = goals_[i];
      goals_.erase(goals_.begin() + static_cast<std::ptrdiff_t>(i));
      goal_held_.erase(goal_held_.begin() + static_cast<std::ptrdiff_t>(i));
      dirty_ = true;
      for (Observer* o : observers_) o->on_goal_achieved(*this, g);
      continue;
    }
    if (goals_[i].kind == GoalKind::Permanent && h && goal_held_[i] == 0) {
      for (Observer* o : observers_) o->on_goal_achieved(*this, goals_[i]);
    }
    goal_held_[i] = h ? 1 : 0;
    ++i;
  }
}

bool Network::ready_now(CmId m) const {
  if (!cms_[m].alive || blocked_[m] != 0) return false;
  for (std::uint32_t i = pre_begin_[m]; i < pre_begin_[m + 1]; ++i) {
    if (!lit_holds(pre_[i].lit)) return false;
  }
  return true;
}

void Network::select() {
  ensure_derived();
  if (manual_cm_ != kNone) {
    if (now_s_ < manual_until_s_ && cm_alive(manual_cm_)) {
      if (active_ != manual_cm_) {
        if (active_ != kNone) deactivate(active_);
        activate(manual_cm_);
      }
      for (Observer* o : observers_) o->on_selection(*this);
      return;
    }
    manual_cm_ = kNone;
  }
  if (active_ != kNone && cms_[active_].finished) deactivate(active_);

  CmId winner = kNone;
  double best = theta_;
  // Readiness only for CMs above the best so far (most are below theta).
  for (CmId m = 0; m < cms_.size(); ++m) {
    if (a_[m] > best && ready_now(m)) {  // strict: ties keep the CM defined first
      winner = m;
      best = a_[m];
    }
  }
  if (winner != kNone) {
    if (winner != active_) {
      if (active_ != kNone) deactivate(active_);
      activate(winner);
      theta_ = params_.theta;
    }
  } else {
    theta_ *= 0.9;
    if (active_ != kNone && !ready_now(active_)) deactivate(active_);
  }
  for (Observer* o : observers_) o->on_selection(*this);
}

void Network::iterate_active() {
  if (active_ == kNone) return;
  ++active_ticks_;
  CmContext ctx = make_cm_context();
  if (cms_[active_].impl->iterate(ctx) == CmStatus::Finished) cms_[active_].finished = true;
}

void Network::manual_activate(CmId cm, double duration_s) {
  if (!cm_alive(cm)) return;
  manual_cm_ = cm;
  manual_until_s_ = now_s_ + duration_s;
  if (active_ != cm) {
    if (active_ != kNone) deactivate(active_);
    activate(cm);
  }
}

void Network::activate(CmId cm) {
  act_holds_.assign(holds_fd_.begin(), holds_fd_.end());
  act_fd_slots_ = fds_.size();
  active_ = cm;
  active_ticks_ = 0;
  cms_[cm].finished = false;
  CmContext ctx = make_cm_context();
  cms_[cm].impl->activate(ctx);
  for (Observer* o : observers_) o->on_activated(*this, cm);
}

void Network::deactivate(CmId cm) {
  CmContext ctx = make_cm_context();
  cms_[cm].impl->deactivate(ctx);
  learn(cm);
  active_ = kNone;
  active_ticks_ = 0;
  cms_[cm].finished = false;
  for (Observer* o : observers_) o->on_deactivated(*this, cm);
}

// One sample per FD that existed at the activation: the rows become dense over the FDs,
// merged in FD order.
void Network::learn(CmId cm) {
  CmSlot& slot = cms_[cm];
  std::vector<CorrEntry> merged;
  merged.reserve(std::max(slot.corr.size(), act_fd_slots_));
  std::size_t j = 0;
  for (FdId f = 0; f < act_fd_slots_; ++f) {
    while (j < slot.corr.size() && slot.corr[j].fd < f) merged.push_back(slot.corr[j++]);
    CorrEntry e;
    e.fd = f;
    if (j < slot.corr.size() && slot.corr[j].fd == f) e = slot.corr[j++];
    if (fds_[f].alive && !e.fixed) {
      add_sample(e.counts, classify(act_holds_[f] != 0, holds_fd_[f] != 0));
      e.w = correlation_of(e.counts);
    }
    if (fds_[f].alive || e.counts.total() > 0.0 || e.fixed) merged.push_back(e);
  }
  while (j < slot.corr.size()) merged.push_back(slot.corr[j++]);
  slot.corr = std::move(merged);
  dirty_ = true;
}

}  // namespace abba
