#include "robots/joh/behaviours.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "robots/abba/core/network.hpp"

namespace joh {

namespace {

using abba::CmContext;
using abba::CmStatus;
using abba::FdContext;

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// PID on the bearing error to the litter (derivative of the error, anti-windup by clamp).
class BearingPid {
 public:
  explicit BearingPid(const PidGains& g) : g_(g) {}
  void reset() { i_ = 0, last_ = 0, first_ = true; }
  double update(double e, double dt) {
    i_ = std::clamp(i_ + e * dt, -g_.i_limit, g_.i_limit);
    const double d = first_ ? 0.0 : (e - last_) / dt;
    first_ = false;
    last_ = e;
    return std::clamp(g_.kp * e + g_.ki * i_ + g_.kd * d, -g_.out_limit, g_.out_limit);
  }

 private:
  PidGains g_;
  double i_ = 0, last_ = 0;
  bool first_ = true;
};

class FnFd final : public abba::FeatureDetector {
 public:
  using Fn = std::function<double()>;
  explicit FnFd(Fn f) : f_(std::move(f)) {}
  double update(const FdContext&) override { return clamp01(f_()); }

 private:
  Fn f_;
};

// Wander: drive where the floor is free (paper 2.2, Figure 4a), vacuum on, so that litter
// on open floor is picked up on the way, and look for litter where the camera has not
// looked lately (the look map): every look.replan_s, of the open headings the one whose
// corridor holds the most floor not seen for look.stale_s, less a cost for turning, becomes
// the heading to keep (in odometry, so that it holds while Joh turns to it). With nothing
// stale in reach, the preferred heading drifts slowly from side to side.
class WanderCm final : public abba::CompetenceModule {
 public:
  WanderCm(Blackboard& bb, bool sonar_only) : bb_(bb), sonar_only_(sonar_only) {}
  void activate(CmContext&) override { next_plan_ = 0; }
  CmStatus iterate(CmContext&) override {
    const auto& c = bb_.cfg;
    bb_.cmd.tool = c.vacuum_rad_s;
    const auto obs = bb_.obstacles();
    const Pose& pose = bb_.per.pose();
    const bool look = c.look_on && !sonar_only_ && bb_.per.vision_ok();
    if (look && bb_.s.t >= next_plan_) {
      next_plan_ = bb_.s.t + c.look_replan_s;
      have_aim_ = false;
      double best = -1e9, best_gain = 0, best_phi = 0;
      // Headings within look.max_turn_rad only: the camera sees about +-0.5 rad, so floor
      // abeam always looks stale, and chasing it made Joh drive in circles.
      const int kmax = std::min(15, static_cast<int>(c.look_max_turn / 0.1 + 1e-9));
      for (int k = -kmax; k <= kmax; ++k) {
        const double phi = 0.1 * k;
        const double far = std::min(clearance(obs, phi, c.half_width) - 0.2, c.look_range_m);
        if (far <= c.look_near_m) continue;
        const double gain = bb_.per.look_map().stale_along(pose, phi, c.look_near_m, far, c.look_half_width_m, bb_.s.t,
                                                           c.look_stale_s);
        const double score = gain - c.look_turn_cost * std::abs(phi);
        if (score > best) best = score, best_gain = gain, best_phi = phi;
      }
      if (best_gain >= c.look_min_gain) have_aim_ = true, aim_ = wrap(pose.theta + best_phi);
    }
    double desired = 0.6 * std::sin(bb_.s.t / 23.0) * std::sin(bb_.s.t / 7.1);
    JohConfig sc = c;
    if (look && c.patrol_on && patrol(pose)) {
      // The patrol's goal, the floor seen longest ago, before the corridor ahead: that
      // alone kept Joh in one part of the lab, where floor seen two minutes ago was stale
      // again, and it never came to the piles by the far walls.
      desired = wrap(std::atan2(goal_.y - pose.y, goal_.x - pose.x) - pose.theta);
      sc.wander_turn_bias = c.look_turn_bias;
    } else if (look && have_aim_) {
      desired = wrap(aim_ - pose.theta);
      sc.wander_turn_bias = c.look_turn_bias;  // hold to it more firmly than to the drift
    }
    const Steer st = steer(obs, desired, sonar_only_ ? 0.6 * c.speed : c.speed, sc);
    bb_.cmd.v = st.v;
    bb_.cmd.w = st.w;
    if (st.blocked) {
      // Keep turning the same way until open, so it does not dither between sides.
      if (turn_dir_ == 0) turn_dir_ = st.w >= 0 ? 1 : -1;
      bb_.cmd.w = turn_dir_ * c.max_turn;
      next_plan_ = 0;  // open again: choose afresh
    } else {
      turn_dir_ = 0;
    }
    return CmStatus::Running;
  }

 private:
  // Keeps a patrol goal: a new one once the last was seen again, reached or timed out.
  bool patrol(const Pose& pose) {
    const auto& c = bb_.cfg;
    const double now = bb_.s.t;
    auto& map = bb_.per.look_map();
    const bool done = have_goal_ && (map.last_seen(goal_) > goal_t_ || distance(goal_, {pose.x, pose.y}) < c.patrol_reach_m ||
                                     now - goal_t_ > c.patrol_timeout_s);
    if (done) map.tried(goal_, c.patrol_tried_m, now), have_goal_ = false, ++bb_.patrol_goals;
    if (!have_goal_ && now >= next_goal_) {
      next_goal_ = now + c.look_replan_s;
      if (const auto g = map.oldest_seen({pose.x, pose.y}, now, c.look_stale_s, c.patrol_per_m, c.patrol_max_age_s,
                                            c.patrol_clear_m))
        goal_ = *g, goal_t_ = now, have_goal_ = true;
    }
    return have_goal_;
  }

  Blackboard& bb_;
  bool sonar_only_;
  int turn_dir_ = 0;
  double next_plan_ = 0, aim_ = 0;
  bool have_aim_ = false;
  Point goal_{};
  double goal_t_ = 0, next_goal_ = 0;
  bool have_goal_ = false;
};

// Litter at b (Joh's frame) this near and nearly in line with the nozzle (at the centre) is
// driven straight over: a bearing this near swings past +-90 deg as the litter passes under
// the box, and the servo turned on the spot on top of a pile (team seed 7, 417-437 s: a blind
// pass stopped 9 cm short of a pile's centre and turned for 20 s, 44 of its 75 particles taken,
// the rest beyond the nozzle's reach).
bool drive_straight_over(const Point& b, const JohConfig& c) {
  return c.vacuum_straight_m > 0 && std::hypot(b.x, b.y) < c.vacuum_straight_m && std::abs(b.y) < c.vacuum_straight_lateral_m;
}

// Vacuum: servo on the interest operator's litter (its image position to the floor, kept
// in odometry once it leaves the view under the robot) with the PID on the bearing, vacuum
// on, until it has driven over it.
class VacuumCm final : public abba::CompetenceModule {
 public:
  explicit VacuumCm(Blackboard& bb) : bb_(bb), pid_(bb.cfg.pid) {}
  void activate(CmContext&) override {
    pid_.reset();
    ahead_id_ = -1;
  }
  CmStatus iterate(CmContext&) override {
    // Its servo turns to litter by walls and furniture, where the guard held it off the litter
    // (the team vacuumed 0.29 of the lab's litter on seeds 1-3 with it, 0.39 without); but
    // not into someone who has just walked up.
    bb_.cmd.guard_turn = bb_.person_lately();
    const auto& c = bb_.cfg;
    bb_.cmd.tool = c.vacuum_rad_s;
    const LitterTarget* t = bb_.per.target();
    if (!t) return CmStatus::Finished;
    const Point b = to_local(bb_.per.pose(), t->p);
    if (b.x > 0.0) ahead_id_ = t->id;
    // Behind or beside is "driven over" only for a target this servo has had ahead: after a
    // dodge beside a pile it is still there (team seed 7, 219 s: a pile of 49 seen made,
    // 0.2 m off when a person came, taken for done, vacuumed by chance 257 s later).
    if (ahead_id_ == t->id && (b.x < -c.vacuum_pass_m || (b.x < 0.0 && std::abs(b.y) > 0.3))) {
      // Driven over it (or past it): done. Near an announced pile, that pile is done; once the
      // camera has placed the pile (sighted), only the litter there is it (seed 7: a particle
      // 0.7 m off, driven over, ended the look for a pile of 76 beside it).
      if (PileEstimate* p = bb_.per.pile(); p && distance(p->p, t->p) < c.pile_done_m + (p->sighted ? 0.0 : 0.5)) {
        // Litter that far from an estimate the camera has not placed may be a particle beside
        // the pile (team seed 7, 225 s: one 0.31 m off ended the look for a pile of 51, never
        // vacuumed): the pile is looked at again from where the camera sees it, no blind pass.
        const bool beside = c.pile_done_near_m > 0 && !p->sighted && !p->look_back && !p->place &&
                            distance(p->p, t->p) > c.pile_done_near_m;
        if (beside) bb_.per.pile_recheck(p->id);
        else bb_.per.pile_finished(p->id, true);
      }
      if (c.look_back_hits > 0 && t->hits >= c.look_back_hits) bb_.per.look_back_at(t->p);
      if (t->max_hits >= c.places.min_hits) bb_.per.pile_taken(t->p);
      bb_.per.target_done(t->id);
      return CmStatus::Finished;
    }
    const double e = std::atan2(b.y, b.x);
    if (drive_straight_over(b, c)) {
      bb_.cmd.w = 0;
      bb_.cmd.v = c.vacuum_speed;
    } else {
      bb_.cmd.w = pid_.update(e, bb_.s.t > 0 ? c.control_dt : 0.01);
      const double slow = std::abs(e) > 0.6 ? 0.0 : std::cos(e);
      bb_.cmd.v = c.vacuum_speed * slow;
    }
    // Something solid right in front (not the litter, which the sonar does not see): stop.
    const auto sp = sonar_points(bb_.s.sonar);
    if (clearance(sp, 0.0, c.half_width) < 0.25) bb_.cmd.v = 0;
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
  BearingPid pid_;
  int ahead_id_ = -1;  // the target this activation has had ahead of Joh
};

// Bump: the reflex when servoing picked an obstacle (the book): back off, turn away, and
// do not take that spot for litter again for a while.
class BumpReflexCm final : public abba::CompetenceModule {
 public:
  explicit BumpReflexCm(Blackboard& bb) : bb_(bb) {}
  void activate(CmContext&) override {
    start_ = bb_.s.t;
    const double a = bb_.last_bump_angle;
    const Point hit = compose(bb_.per.pose(), Point{0.25 * std::cos(a), 0.25 * std::sin(a)});
    if (const LitterTarget* t = bb_.per.target(); t && distance(t->p, hit) < 0.8) bb_.per.blacklist_near(t->p);
    bb_.per.blacklist_near(hit);
    dir_ = a > 0 ? -1.0 : 1.0;  // turn away from the contact
  }
  CmStatus iterate(CmContext&) override {
    // A reflex on a contact already made: it turns as it must, but not into someone who has
    // just walked up (it moves straight away from them first).
    bb_.cmd.guard_turn = bb_.person_lately() || (bb_.cfg.bump_guard_behind && bb_.echo_behind_corners());
    const auto& c = bb_.cfg;
    const double dt = bb_.s.t - start_;
    bb_.cmd.tool = 0;
    // Back off, then turn away. Still pressed after that (wedged on a leg, or pinned by a
    // person), the same again the other way, backing off in an arc: turning on the spot
    // one way alone kept Joh against a desk leg for minutes.
    const double cycle = c.bump_reverse_s + c.bump_turn_s;
    const int n = static_cast<int>(dt / cycle);
    const double u = dt - n * cycle, dir = n % 2 == 0 ? dir_ : -dir_;
    if (u < c.bump_reverse_s) {
      bb_.cmd.v = -c.bump_reverse_speed;
      bb_.cmd.w = n == 0 ? 0.0 : dir * 0.8 * c.bump_turn_rate;
    } else {
      bb_.cmd.v = 0;
      bb_.cmd.w = dir * c.bump_turn_rate;
    }
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
  double start_ = 0, dir_ = 1;
};

// Unstick: high-centred (on a cable): back off straight, then turn, alternating sides.
class UnstickCm final : public abba::CompetenceModule {
 public:
  explicit UnstickCm(Blackboard& bb) : bb_(bb) {}
  void activate(CmContext&) override { start_ = bb_.s.t, dir_ = -dir_; }
  CmStatus iterate(CmContext&) override {
    // Stuck wheels: it turns as it must to get free.
    bb_.cmd.guard_turn = false;
    bb_.cmd.tool = 0;
    if (bb_.s.t - start_ < 0.5 * bb_.cfg.stuck_hold_s) {
      bb_.cmd.v = -0.15;
    } else {
      bb_.cmd.v = 0;
      bb_.cmd.w = dir_ * bb_.cfg.max_turn;
    }
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
  double start_ = 0, dir_ = 1;
};

// Dodge: someone walks at Joh (people do not avoid it): move out of the way, away from
// the side it comes from, as fast as the way ahead (or behind) allows.
class DodgeCm final : public abba::CompetenceModule {
 public:
  explicit DodgeCm(Blackboard& bb) : bb_(bb) {}
  CmStatus iterate(CmContext&) override {
    const auto& c = bb_.cfg;
    const double a = bb_.approach_angle;
    const auto obs = bb_.obstacles();
    const double away = wrap(a + M_PI);   // the heading away from it
    if (std::abs(away) <= M_PI / 2) {
      const Steer st = steer(obs, away, c.speed, c);
      bb_.cmd.v = st.blocked ? 0.0 : std::max(st.v, 0.5 * c.speed * (clearance(obs, 0.0, c.half_width) > 0.5));
      bb_.cmd.w = st.w;
    } else {
      // It comes from ahead: back off, turning so that it passes.
      bb_.cmd.v = clearance(sonar_points(bb_.s.sonar), M_PI, c.half_width) > 0.35 ? -0.15 : 0.0;
      bb_.cmd.w = a > 0 ? -c.max_turn : c.max_turn;
    }
    bb_.cmd.tool = c.vacuum_rad_s;
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
};

// TrackFlo: visual servoing on Flo (paper 2.2): turn to keep Flo in the middle of the view
// while it dumps, so that its pose is known when it reports the pile; back off if close.
class TrackFloCm final : public abba::CompetenceModule {
 public:
  explicit TrackFloCm(Blackboard& bb) : bb_(bb) {}
  CmStatus iterate(CmContext&) override {
    const auto& c = bb_.cfg;
    bb_.cmd.tool = 0;
    const auto f = bb_.per.last_flo();
    if (!f) return CmStatus::Running;
    const Point b = to_local(bb_.per.pose(), {f->odom.x, f->odom.y});
    const double e = std::atan2(b.y, b.x);
    bb_.cmd.w = std::clamp(1.2 * e, -0.6, 0.6);
    const double d = std::hypot(b.x, b.y);
    bb_.cmd.v = d < c.track_near_m ? -0.08 : 0.0;
    if (bb_.cmd.v < 0 && clearance(sonar_points(bb_.s.sonar), M_PI, c.half_width) < 0.3) bb_.cmd.v = 0;
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
};

// Drive (avoiding obstacles) to keep Flo's point `at` (odometry) ahead at follow_m, backing
// off when nearer.
void servo_on_flo(Blackboard& bb, const Point& at) {
  const auto& c = bb.cfg;
  const Point b = to_local(bb.per.pose(), at);
  const double e = std::atan2(b.y, b.x), d = std::hypot(b.x, b.y);
  auto obs = bb.obstacles();
  obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const Point& o) { return distance(o, b) < 0.5; }), obs.end());
  const Steer st = steer(obs, e, c.speed, c);
  bb.cmd.w = std::clamp(1.2 * e, -c.max_turn, c.max_turn);
  const double want = std::clamp((d - c.follow_m) * 0.5, -0.08, c.speed);
  bb.cmd.v = want > 0 ? std::min(want, st.v) * std::clamp(std::cos(e), 0.0, 1.0) : want;
  if (bb.cmd.v < 0 && clearance(sonar_points(bb.s.sonar), M_PI, c.half_width) < 0.3) bb.cmd.v = 0;
}

// FollowFlo: visual servoing on Flo while it sweeps (paper 2.2: "servos on Flo to keep it
// visible"): keep it ahead at follow_m, so that Joh sees its dumps being made.
// RejoinFlo (reckoned): the same on Flo's pose carried on by its odometry since it was last
// seen (flo_reckoning.hpp), so that Joh comes back within the marker finder's range, sees
// Flo again and is near when Flo dumps next; the vacuum on, as in Wander.
class FollowFloCm final : public abba::CompetenceModule {
 public:
  FollowFloCm(Blackboard& bb, bool reckoned) : bb_(bb), reckoned_(reckoned) {}
  CmStatus iterate(CmContext&) override {
    const auto& c = bb_.cfg;
    bb_.cmd.tool = c.vacuum_rad_s;
    std::optional<Point> at;
    if (reckoned_) {
      if (const auto r = bb_.per.flo_reckoned()) at = Point{r->x, r->y};
    } else if (const auto f = bb_.per.last_flo()) {
      at = Point{f->odom.x, f->odom.y};
    }
    if (!at) return CmStatus::Finished;
    servo_on_flo(bb_, *at);
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
  bool reckoned_;
};

// LookForFlo: Flo announced a dump and Joh does not see it: with Flo's pose reckoned
// (flo_reckoning.hpp), drive to it as RejoinFlo does, vacuum off, so that Joh may see the
// rest of the dump and place its pile from a sighting; else turn to where Flo was last
// seen (if recently) and wait there for the view, which arrives late over the radio; then
// turn a full circle slowly; then give up for this dump.
class LookForFloCm final : public abba::CompetenceModule {
 public:
  explicit LookForFloCm(Blackboard& bb) : bb_(bb) {}
  void activate(CmContext&) override {
    start_ = bb_.s.t;
    const auto f = bb_.per.last_flo();
    aim_ = f && bb_.s.t - f->t < bb_.cfg.flo_known_s;
    aim_until_ = start_ + (aim_ ? 4.5 : 0.0);
  }
  CmStatus iterate(CmContext&) override {
    const auto& c = bb_.cfg;
    bb_.cmd.tool = 0;
    const double now = bb_.s.t;
    const auto r = c.reckon.look ? bb_.per.flo_reckoned() : std::nullopt;
    // Flo far off and litter in view: the look would turn the litter out of view for a dump
    // the finder cannot see from here (team seed 7: an 88-particle pile 0.9 m ahead, left).
    if (!r && !aim_ && c.flo_look_spares_litter && bb_.per.litter_confidence() > 0.5) {
      bb_.per.give_up_look();
      return CmStatus::Finished;
    }
    if (r) {
      servo_on_flo(bb_, {r->x, r->y});
      aim_until_ = now;  // if the reckoning ends, the circle begins from here
      return CmStatus::Running;
    }
    if (now < aim_until_) {
      const auto f = bb_.per.last_flo();
      const Point b = to_local(bb_.per.pose(), {f->odom.x, f->odom.y});
      const double e = std::atan2(b.y, b.x);
      bb_.cmd.w = std::abs(e) < 0.1 ? 0.0 : std::clamp(1.5 * e, -c.max_turn, c.max_turn);
      return CmStatus::Running;
    }
    // Flo not seen lately is far off, beyond the marker finder's range: a short look only.
    if (now - aim_until_ > (aim_ ? c.flo_look_s : c.flo_look_far_s)) {
      bb_.per.give_up_look();
      return CmStatus::Finished;
    }
    bb_.cmd.w = c.flo_scan_rad_s;  // a slow full circle
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
  double start_ = 0, aim_until_ = 0;
  bool aim_ = false;
};

// GoToPile: drive (avoiding obstacles) to a viewpoint short of the pile's estimate and face
// it, so that the camera (which sees the floor from about 0.9 m) has it in view.
class GoToPileCm final : public abba::CompetenceModule {
 public:
  explicit GoToPileCm(Blackboard& bb) : bb_(bb) {}
  CmStatus iterate(CmContext&) override {
    const auto& c = bb_.cfg;
    bb_.cmd.tool = c.vacuum_rad_s;
    PileEstimate* p = bb_.per.pile();
    if (!p) return CmStatus::Finished;
    const Point b = to_local(bb_.per.pose(), p->p);
    const double e = std::atan2(b.y, b.x), d = std::hypot(b.x, b.y);
    if (d > c.pile_view_m) {
      auto obs = bb_.obstacles();
      // The pile itself is no obstacle.
      obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const Point& o) { return distance(o, b) < 0.4; }), obs.end());
      const Steer st = steer(obs, e, c.speed, c);
      bb_.cmd.v = st.v * std::clamp((d - c.pile_view_m) / 0.5 + 0.3, 0.0, 1.0);
      bb_.cmd.w = st.w;
    } else {
      bb_.cmd.v = 0;
      bb_.cmd.w = std::clamp(1.5 * e, -c.max_turn, c.max_turn);
      // Too near for the camera (it sees the floor from blind_zone_m): facing it, back off.
      // A look back backs off on to look_back_view_m: just beyond the blind zone the view's
      // lower edge cuts the pile (LitterAccuracy.FloSizedPilesNearTheBlindZone: a 45-particle
      // pile found in 0 of 12 views at 0.95 m, 6 at 1.05 m, 12 at 1.35 m), and Joh stood at
      // 1 m for half a minute not seeing the pile it had come back to look at.
      if (p->look_back && d < c.blind_zone_m) p->backing = true;
      const bool rear_clear = clearance(sonar_points(bb_.s.sonar), M_PI, c.half_width) > 0.3;
      if (p->backing && (d >= c.look_back_view_m || !rear_clear)) p->backing = false;
      if ((d < c.blind_zone_m || p->backing) && std::abs(e) < 0.3 && rear_clear) bb_.cmd.v = -c.pile_back_off_speed;
    }
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
};

// SearchPile: at the viewpoint, nothing seen yet: wait for the view (the results arrive
// late over the radio), sweep the view across the estimate, then drive over the estimate
// with the vacuum on; the estimate is then done.
class SearchPileCm final : public abba::CompetenceModule {
 public:
  explicit SearchPileCm(Blackboard& bb) : bb_(bb) {}
  void activate(CmContext&) override {
    PileEstimate* p = bb_.per.pile();
    if (!p || p->id != pile_) start_ = bb_.s.t, elapsed_ = 0, pile_ = p ? p->id : -1;
    last_t_ = bb_.s.t;
  }
  CmStatus iterate(CmContext&) override {
    const auto& c = bb_.cfg;
    bb_.cmd.tool = c.vacuum_rad_s;
    PileEstimate* p = bb_.per.pile();
    if (!p) return CmStatus::Finished;
    // Its own time with this pile: the look is not cut short by what came between (team seed
    // 5, 208-229 s: a dodge, a servo and an escape from a cable took 19 s of it, and back at
    // 1.4 m from a pile of 31 the look went straight to its end, with no wait and no sweep).
    elapsed_ += std::clamp(bb_.s.t - last_t_, 0.0, 0.1);
    last_t_ = bb_.s.t;
    const double dt = c.search_own_time ? elapsed_ : bb_.s.t - start_;
    const Point b = to_local(bb_.per.pose(), p->p);
    const double e = std::atan2(b.y, b.x);
    if (dt < 3.0) {
      bb_.cmd.w = std::clamp(1.5 * e, -0.5, 0.5);
    } else if (dt < c.pile_search_s * 0.5) {
      bb_.cmd.w = 0.35 * std::sin((dt - 3.0) * 1.2);  // sweep the view across it
    } else if (p->look_back || p->place) {
      // Looked at and nothing left in view: a blind pass would only repeat the pass just made
      // (a place where a pile was before is only a guess that Flo dumped there again).
      bb_.per.pile_finished(p->id, false);
      return CmStatus::Finished;
    } else {
      // A blind pass over the estimate.
      if (b.x < -c.vacuum_pass_m) {
        bb_.per.pile_finished(p->id, false);
        return CmStatus::Finished;
      }
      const bool straight = drive_straight_over(b, c);
      bb_.cmd.w = straight ? 0.0 : std::clamp(1.5 * e, -c.max_turn, c.max_turn);
      bb_.cmd.v = straight || std::abs(e) < 0.5 ? c.vacuum_speed : 0.0;
      if (clearance(sonar_points(bb_.s.sonar), 0.0, c.half_width) < 0.3) {
        bb_.per.pile_finished(p->id, false);
        return CmStatus::Finished;
      }
      if (dt > c.pile_search_s * 3) {
        bb_.per.pile_finished(p->id, false);
        return CmStatus::Finished;
      }
    }
    return CmStatus::Running;
  }

 private:
  Blackboard& bb_;
  double start_ = 0, elapsed_ = 0, last_t_ = 0;  // the look's first start; its own active time
  int pile_ = -1;
};

}  // namespace

void register_joh_types(abba::Registry& r, Blackboard& bb) {
  Blackboard* b = &bb;
  auto fd = [&r](const std::string& type, std::function<double()> f) {
    r.register_fd(type, [f](const abba::FdSpec&, const abba::BuildContext&) { return std::make_unique<FnFd>(f); });
  };
  fd("joh_vision_ok", [b] { return b->per.vision_ok() ? 1.0 : 0.0; });
  // FreeAhead: the free run straight ahead on the free-space grid (no vision: not known).
  fd("joh_free_ahead", [b] {
    if (!b->per.vision_ok()) return 0.0;
    const auto& c = b->cfg;
    const double run = clearance(b->per.obstacles_body(), 0.0, c.half_width);
    return (run - c.stop_clearance) / (c.slow_clearance - c.stop_clearance);
  });
  fd("joh_litter_in_view", [b] { return b->per.litter_confidence(); });
  fd("joh_bump", [b] {
    const double age = b->s.t - b->last_bump_t;
    return age < b->cfg.bump_hold_s ? 1.0 - 0.3 * age / b->cfg.bump_hold_s : 0.0;
  });
  // Stuck: wheels turning and nothing around changing (robots/joh/brain.cpp), held while
  // the escape runs.
  fd("joh_stuck", [b] { return b->s.t - b->last_stuck_t < b->cfg.stuck_hold_s ? 1.0 : 0.0; });
  // Approach: something coming at Joh (a person walking its path), held while Dodge runs.
  fd("joh_approach", [b] { return b->s.t - b->last_approach_t < b->cfg.dodge_hold_s ? 1.0 : 0.0; });
  fd("joh_flo_in_view", [b] { return b->per.flo_confidence(); });
  fd("joh_flo_reckoned", [b] { return b->cfg.reckon.rejoin && b->per.flo_reckoned() ? 1.0 : 0.0; });
  fd("joh_dump_announced", [b] { return b->per.dump_announced() ? 1.0 : 0.0; });
  fd("joh_flo_dumping", [b] { return b->per.flo_dumping() ? 1.0 : 0.0; });
  fd("joh_pile_known", [b] { return b->per.pile() ? 1.0 : 0.0; });
  fd("joh_at_pile", [b] {
    const PileEstimate* p = b->per.pile();
    if (!p) return 0.0;
    const Point q = to_local(b->per.pose(), p->p);
    const double d = std::hypot(q.x, q.y), e = std::abs(std::atan2(q.y, q.x));
    // Where the camera sees it (a look back starts on top of it: GoToPile backs off first,
    // to look_back_view_m).
    if (p->look_back && (d < b->cfg.blind_zone_m || p->backing)) return 0.0;
    return d <= b->cfg.pile_view_m + 0.1 && (e < b->cfg.pile_facing_rad || d < 0.45) ? 1.0 : 0.0;
  });
  auto cm = [&r](const std::string& type, std::function<std::unique_ptr<abba::CompetenceModule>()> make) {
    r.register_cm(type, [make](const abba::CmSpec&, const abba::BuildContext&) { return make(); });
  };
  cm("joh_wander", [b] { return std::make_unique<WanderCm>(*b, false); });
  cm("joh_sonar_wander", [b] { return std::make_unique<WanderCm>(*b, true); });
  cm("joh_vacuum", [b] { return std::make_unique<VacuumCm>(*b); });
  cm("joh_bump_reflex", [b] { return std::make_unique<BumpReflexCm>(*b); });
  cm("joh_unstick", [b] { return std::make_unique<UnstickCm>(*b); });
  cm("joh_dodge", [b] { return std::make_unique<DodgeCm>(*b); });
  cm("joh_track_flo", [b] { return std::make_unique<TrackFloCm>(*b); });
  cm("joh_follow_flo", [b] { return std::make_unique<FollowFloCm>(*b, false); });
  cm("joh_rejoin_flo", [b] { return std::make_unique<FollowFloCm>(*b, true); });
  cm("joh_look_for_flo", [b] { return std::make_unique<LookForFloCm>(*b); });
  cm("joh_goto_pile", [b] { return std::make_unique<GoToPileCm>(*b); });
  cm("joh_search_pile", [b] { return std::make_unique<SearchPileCm>(*b); });
}

}  // namespace joh
