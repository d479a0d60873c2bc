#include "robots/motor/master/motor_master.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/emcy.hpp"
#include "robots/motor/canopen/heartbeat.hpp"
#include "robots/motor/canopen/sync.hpp"

namespace motor::master {

MotorMaster::MotorMaster(MasterConfig config, Send send)
    : config_(std::move(config)),
      send_(std::move(send)),
      odom_(config_.wheel_base, config_.odometry_variance_per_metre) {
  validate(config_, "MotorMaster");
  for (const auto& spec : config_.nodes) drives_.push_back(std::make_unique<RemoteDrive>(spec, config_, send_));
  refresh_health();
}

RemoteDrive* MotorMaster::drive(Role r) {
  for (auto& d : drives_)
    if (d->spec().role == r) return d.get();
  return nullptr;
}
const RemoteDrive* MotorMaster::drive(Role r) const {
  for (const auto& d : drives_)
    if (d->spec().role == r) return d.get();
  return nullptr;
}
RemoteDrive* MotorMaster::by_id(canopen::NodeId id) {
  for (auto& d : drives_)
    if (d->spec().id == id) return d.get();
  return nullptr;
}

void MotorMaster::start(Time now) {
  started_ = true;
  for (auto& d : drives_) d->begin(now, "bringing up");
  next_sync_ = now;
  next_heartbeat_ = now;
  refresh_health();
}

void MotorMaster::malformed(const std::string& why) {
  ++health_.malformed;
  health_.last_malformed = why;
}

void MotorMaster::on_frame(const pal::can::Frame& f, Time now) {
  ++health_.frames_in;
  if (!started_) return;  // bring-up starts with our reset, not with whatever came before
  if (f.error || f.extended) {
    ++health_.unknown_cob;
    return;
  }
  const canopen::CobInfo c = canopen::classify(f.id);
  RemoteDrive* d = c.node ? by_id(c.node) : nullptr;
  switch (c.service) {
    case canopen::Service::Heartbeat: {
      if (c.node == config_.master_id) return;  // our own, looped back by the bus
      if (!d) break;
      auto m = canopen::decode_heartbeat(f);
      if (!m) return malformed(m.error());
      d->on_heartbeat(m->state, now);
      refresh_health();
      return;
    }
    case canopen::Service::Emcy: {
      if (!d) break;
      auto m = canopen::decode_emcy(f);
      if (!m) return malformed(m.error());
      ++health_.emcys;
      d->on_emcy(*m, now);
      refresh_health();
      return;
    }
    case canopen::Service::SdoResponse:
      if (!d) break;
      d->on_sdo_response(f, now);
      refresh_health();
      return;
    case canopen::Service::Tpdo:
      if (!d) break;
      if (!d->expects_tpdos()) return;  // a PDO from before our reset: ignore
      if (auto err = d->on_tpdo(c.pdo, f, now)) return malformed(*err);
      track_odometry();
      check_cycle_complete(now);
      refresh_health();
      return;
    case canopen::Service::Nmt:
    case canopen::Service::Sync:
    case canopen::Service::Rpdo:
    case canopen::Service::SdoRequest:
      // Our own traffic seen again on a looped-back bus, or another master: not ours to act on.
      if (c.service == canopen::Service::Sync || c.service == canopen::Service::Nmt || by_id(c.node)) return;
      break;
    case canopen::Service::Unknown: break;
  }
  ++health_.unknown_cob;
}

void MotorMaster::update(Time now) {
  if (!started_) return;
  for (auto& d : drives_) d->update(now);
  if (now >= next_heartbeat_) {
    send_(canopen::encode_heartbeat(config_.master_id, canopen::NmtState::Operational));
    next_heartbeat_ += std::chrono::milliseconds(config_.heartbeat_ms);
    if (next_heartbeat_ <= now) next_heartbeat_ = now + std::chrono::milliseconds(config_.heartbeat_ms);
  }
  refresh_health();
  if (now >= next_sync_) {
    run_cycle(now);
    next_sync_ += Time{config_.sync_period_us};
    if (next_sync_ <= now) next_sync_ = now + Time{config_.sync_period_us};
  }
}

std::string MotorMaster::unsettled_reason() const {
  for (size_t i = 0; i < drives_.size(); ++i) {
    const auto& d = *drives_[i];
    if (i < owed_replies_.size() && owed_replies_[i] && d.replies() < owed_replies_[i])
      return fmt::format("node {}: a reply ({})", d.spec().id, phase_name(d.health().phase));
    // TPDOs are owed only by a drive whose heartbeat says it is operational: one that was
    // started in this very cycle answers too, but after the tick (the next cycle sees it).
    if (d.expects_tpdos() && d.health().nmt == canopen::NmtState::Operational && !d.cycle_complete())
      return fmt::format("node {}: TPDOs ({})", d.spec().id, phase_name(d.health().phase));
  }
  return "";
}

void MotorMaster::run_cycle(Time now) {
  // Travel reported by only one wheel in the last cycle still counts.
  if (track_[0].fresh || track_[1].fresh) {
    track_[0].fresh = track_[1].fresh = true;
    track_odometry();
  }
  const bool go = health_.ready;
  if (!go) cmd_left_ = cmd_right_ = cmd_tool_ = 0.0;
  for (auto& d : drives_) {
    double cmd = 0.0;
    switch (d->spec().role) {
      case Role::LeftWheel: cmd = cmd_left_; break;
      case Role::RightWheel: cmd = cmd_right_; break;
      case Role::Tool: cmd = cmd_tool_; break;
    }
    const auto target = static_cast<int32_t>(std::lround(cmd * d->counts_per_rad()));
    if (auto f = d->rpdo(go ? target : 0, now)) send_(*f);
    d->new_cycle();
  }
  owed_replies_.assign(drives_.size(), 0);
  for (size_t i = 0; i < drives_.size(); ++i)
    if (drives_[i]->awaiting_reply()) owed_replies_[i] = drives_[i]->replies() + 1;
  send_(canopen::encode_sync());
  ++health_.syncs_sent;
  ++cycle_.cycle;
  cycle_.sync_sent = now;
  cycle_.all_tpdos.reset();
  cycle_reported_ = false;
}

void MotorMaster::check_cycle_complete(Time now) {
  if (cycle_reported_) return;
  bool any = false;
  for (const auto& d : drives_) {
    if (!d->expects_tpdos()) continue;
    any = true;
    if (!d->cycle_complete()) return;
  }
  if (!any) return;
  cycle_.all_tpdos = now;
  cycle_reported_ = true;
  if (cycle_observer_) cycle_observer_(cycle_);
}

void MotorMaster::track_odometry() {
  const RemoteDrive* wheels[2] = {drive(Role::LeftWheel), drive(Role::RightWheel)};
  for (int i = 0; i < 2; ++i) {
    WheelTrack& t = track_[i];
    const RemoteDrive& d = *wheels[i];
    if (t.epoch != d.epoch()) {  // brought up again: by our Reset Communication, or it restarted
      t.epoch = d.epoch();
      t.resumed = true;
    }
    if (d.position_samples() == t.samples || !d.position()) continue;
    t.samples = d.position_samples();
    const int32_t p = *d.position();
    if (t.last) {
      // Wrap-safe difference of two 32-bit counters.
      const int32_t step = static_cast<int32_t>(static_cast<uint32_t>(p) - static_cast<uint32_t>(*t.last));
      // After a Reset Communication the drive's counter goes on (CiA 301), and what the wheel
      // rolled while it was lost is in it; a drive that restarted counts afresh from zero, so
      // a first count nearer zero than its step from the last one is a new count, not travel.
      const bool restarted = t.resumed && std::abs(static_cast<int64_t>(p)) < std::abs(static_cast<int64_t>(step));
      if (!restarted) t.pending += step;
    }
    t.resumed = false;
    t.last = p;
    t.fresh = true;
  }
  if (!(track_[0].fresh && track_[1].fresh)) return;
  auto metres = [this](int64_t counts, const RemoteDrive& d) {
    return static_cast<double>(counts) / d.counts_per_rad() * config_.wheel_radius;
  };
  odom_.update(metres(track_[0].pending, *wheels[0]), metres(track_[1].pending, *wheels[1]));
  for (auto& t : track_) {
    t.pending = 0;
    t.fresh = false;
  }
}

void MotorMaster::command_wheels(double left, double right) {
  if (!health_.ready) return;
  const double m = config_.max_wheel_velocity;
  cmd_left_ = std::clamp(left, -m, m);
  cmd_right_ = std::clamp(right, -m, m);
}

void MotorMaster::command_tool(double velocity) {
  if (!health_.ready) return;
  cmd_tool_ = std::clamp(velocity, -config_.max_tool_velocity, config_.max_tool_velocity);
}

WheelFeedback MotorMaster::wheel(Role side) const {
  const RemoteDrive* d = drive(side);
  WheelFeedback w;
  if (!d || !d->position()) return w;
  w.valid = d->ok();
  w.position = *d->position() / d->counts_per_rad();
  w.velocity = d->velocity() / d->counts_per_rad();
  return w;
}

OdometryEstimate MotorMaster::odometry() const {
  return {odom_.pose(), odom_.covariance(), odom_.distance()};
}

void MotorMaster::reset_odometry(const Pose2& pose) { odom_.reset(pose); }

void MotorMaster::refresh_health() {
  health_.drives.clear();
  health_.reason.clear();
  bool ready = started_;
  uint64_t timeouts = 0;
  for (const auto& d : drives_) {
    health_.drives.push_back(d->health());
    timeouts += d->sdo_timeouts();
    if (!d->spec().required || d->ok()) continue;
    if (ready) {
      const auto& h = d->health();
      health_.reason = fmt::format("node {} ({}): {}{}", h.node, h.name, phase_name(h.phase),
                                   h.reason.empty() ? "" : ": " + h.reason);
    }
    ready = false;
  }
  if (!started_) health_.reason = "not started";
  health_.sdo_timeouts = timeouts;
  health_.ready = ready;
  health_.stopped = !ready;
}

}  // namespace motor::master
