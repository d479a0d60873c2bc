#include "robots/joh/brain.hpp"

#include <cmath>

#include "robots/abba/io/network_yaml.hpp"
#include "robots/joh/behaviours.hpp"

namespace joh {

Brain::Brain(const JohConfig& cfg, const std::string& network_path)
    : bb_(cfg), registry_(abba::Registry::with_builtins()) {
  register_joh_types(registry_, bb_);
  net_ = abba::io::load_network_file(network_path, registry_);
}

std::string Brain::active() const { return net_->active_name(); }

Command Brain::step(const Sensors& s) {
  bb_.s = s;
  bb_.per.on_odometry(s.utime, s.odo);
  bb_.per.update(s.t);
  bb_.remember_echoes();
  if (s.bump) {
    if (!bb_.was_pressed && s.t - bb_.last_bump_t > 1.0) ++bb_.bumps;  // presses 1 s apart: one bump
    bb_.last_bump_t = s.t;
    bb_.last_bump_angle = s.bump_angle;
  }
  bb_.was_pressed = s.bump;
  detect_stuck();
  detect_approach();
  bb_.cmd = Command{};
  net_->tick();
  // The active CM's turn is guarded unless it said otherwise (Command::guard_turn).
  if (bb_.cmd.guard_turn) {
    const auto g = turn_guard(s.sonar, bb_.cmd.v, bb_.cmd.w, bb_.cfg,
                              bb_.cfg.turn_echo_memory ? bb_.remembered_echoes() : std::vector<Point>{});
    bb_.cmd.v = g.v, bb_.cmd.w = g.w;
    bb_.turns_held += g.held;
  }
  if (bb_.cfg.reverse_clear_m > 0 && bb_.cmd.v < 0 && s.sonar.valid &&
      clearance(sonar_points(s.sonar), M_PI, bb_.cfg.turn_away_half_width) < bb_.cfg.reverse_clear_m) {
    bb_.cmd.v = 0;
    ++bb_.reverses_held;
  }
  if (!s.motors_ready) bb_.cmd.v = bb_.cmd.w = 0;
  return bb_.cmd;
}

void Brain::detect_approach() {
  auto& b = bb_;
  const auto& sc = b.s.sonar;
  if (!sc.valid || sc.utime == b.last_scan.utime) return;
  // Turning, a beam sweeps onto other things: its range jumps. Only while Joh holds its
  // heading is a closing echo something coming at it.
  const double turn = std::abs(wrap(b.s.odo.theta - scan_theta_));
  scan_theta_ = b.s.odo.theta;
  if (b.last_scan.valid && sc.range.size() == b.last_scan.range.size() && sc.utime > b.last_scan.utime &&
      turn < 0.03) {
    const double dt = static_cast<double>(sc.utime - b.last_scan.utime) * 1e-6;
    double best = 0, nearest = 1e9;
    for (std::size_t i = 0; i < sc.range.size(); ++i) {
      if (sc.range[i] > b.cfg.approach_range_m || b.last_scan.range[i] >= b.last_scan.max_range - 1e-3) continue;
      // Closing speed of the echo, less what Joh's own travel explains.
      const double closing = (b.last_scan.range[i] - sc.range[i]) / dt - b.v * std::cos(sc.angle[i]);
      if (closing > b.cfg.approach_speed && closing > best) best = closing, b.approach_angle = sc.angle[i];
      if (closing > b.cfg.approach_speed) nearest = std::min(nearest, static_cast<double>(sc.range[i]));
    }
    // Closing in dodge.scans scans running: one jump of a noisy echo, or a beam swept along
    // a face, is not someone walking; nearer than dodge.near_m, dodge.near_scans do (there is
    // no time for more).
    closing_scans_ = best > 0 ? closing_scans_ + 1 : 0;
    const int need = nearest < b.cfg.approach_near_m ? std::min(b.cfg.approach_near_scans, b.cfg.approach_scans) : b.cfg.approach_scans;
    if (closing_scans_ >= need) {
      if (b.s.t - b.last_approach_t > b.cfg.dodge_hold_s) ++b.dodges;
      b.last_approach_t = b.s.t;
    }
  } else {
    closing_scans_ = 0;
  }
  b.last_scan = sc;
}

void Brain::detect_stuck() {
  auto& b = bb_;
  const auto& s = b.s;
  if (have_last_ && s.t > last_t_) {
    b.v = (std::cos(last_odo_.theta) * (s.odo.x - last_odo_.x) + std::sin(last_odo_.theta) * (s.odo.y - last_odo_.y)) /
          (s.t - last_t_);
  }
  last_t_ = s.t;
  if (have_last_) {
    b.path += std::hypot(s.odo.x - last_odo_.x, s.odo.y - last_odo_.y);
    b.turned += std::abs(wrap(s.odo.theta - last_odo_.theta));
  }
  last_odo_ = s.odo;
  have_last_ = true;
  if (!s.sonar.valid || (!b.samples.empty() && s.t - b.samples.back().t < 0.5)) return;
  b.samples.push_back({s.t, b.path, b.turned, s.sonar.range});
  const double window = b.cfg.stuck_window_s;
  while (b.samples.size() > 2 && b.samples.front().t < s.t - window) b.samples.erase(b.samples.begin());
  const auto& a = b.samples.front();
  if (s.t - a.t < window - 0.6 || a.sonar.size() != s.sonar.range.size()) return;
  const bool moved = b.path - a.path > 0.25 || b.turned - a.turned > 1.0;
  double change = 0;
  for (std::size_t i = 0; i < a.sonar.size(); ++i) change = std::max(change, std::abs(a.sonar[i] - s.sonar.range[i]));
  if (moved && change < b.cfg.stuck_sonar_m && s.t - b.last_stuck_t > window) {
    b.last_stuck_t = s.t;
    ++b.stuck_events;
  }
}

std::optional<cleaning::vision_track_t> Brain::track_request() {
  const auto& p = bb_.per;
  const double now = bb_.s.t;
  const bool due = !requested_ || (p.vision_ok() && now - p.last_flo_msg() > bb_.cfg.track_resend_s &&
                                   now - last_track_request_ > bb_.cfg.track_resend_s);
  if (!due) return std::nullopt;
  requested_ = true;
  last_track_request_ = now;
  cleaning::vision_track_t r;
  r.utime = bb_.s.utime;
  r.client = "joh";
  r.on = true;
  // Look for Flo's marker anywhere in the view (all three NaN).
  r.x = r.y = r.heading = std::nan("");
  return r;
}

}  // namespace joh
