#include "robots/flo/behaviours.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "robots/abba/core/errors.hpp"
#include "robots/abba/core/network.hpp"
#include "robots/flo/announce.hpp"

namespace flo {

double Blackboard::sonar_min(double bearing, double half_width) const {
  double best = s.sonar_max;
  if (!s.sonar_valid) return best;
  for (std::size_t i = 0; i < s.sonar_angle.size() && i < s.sonar_range.size(); ++i) {
    const double d = std::remainder(s.sonar_angle[i] - bearing, 2 * M_PI);
    if (std::abs(d) <= half_width) best = std::min(best, s.sonar_range[i]);
  }
  return best;
}

namespace {

// Turned angle from odometry, unwrapped.
class TurnMeter {
 public:
  void start(double theta) { last_ = theta, turned_ = 0; }
  double update(double theta) {
    turned_ += std::remainder(theta - last_, 2 * M_PI);
    last_ = theta;
    return turned_;
  }

 private:
  double last_ = 0, turned_ = 0;
};

// ObstacleOnLeft: both left whiskers touching is certain, one is likely; it is held a
// moment after the last contact so a gap between two wall segments does not flip it. A
// stuck whisker (WhiskerMonitor) lowers it with its own confidence.
class LeftWallFd final : public abba::FeatureDetector {
 public:
  explicit LeftWallFd(Blackboard& bb) : bb_(bb) {}
  double update(const abba::FdContext&) override {
    const bool f = bb_.left_front_touch(), r = bb_.left_rear_touch();
    double c = 0.0;
    if (f && r) c = 1.0;
    else if (f || r) c = 0.8;
    else if (bb_.s.t - bb_.last_wall_t < bb_.cfg.wall_hold_s) c = 0.6;
    // A doubtful whisker makes the wall doubtful: its confidence scales the condition's.
    return c * std::min(bb_.whisker_conf[0], bb_.whisker_conf[1]);
  }

 private:
  Blackboard& bb_;
};

// FrontHit: a front whisker bent past the hit deflection (its confidence grows with the
// bend), or an echo right in front that no front whisker feels (a thin leg the whiskers
// straddle); held hit_hold_s. Where a front whisker touches, its bend is the measure: the
// echo of a wall a whisker already feels is Follow's inner corner, which it turns round
// (counting it as a hit made Stop take over at 15 of seed 1's 18 corners).
class FrontHitFd final : public abba::FeatureDetector {
 public:
  explicit FrontHitFd(Blackboard& bb) : bb_(bb) {}
  double update(const abba::FdContext&) override {
    double c = 0;
    bool felt = false;
    if (bb_.s.whiskers_valid) {
      const double d = std::max(bb_.s.front_left.deflection, bb_.s.front_right.deflection);
      felt = d > bb_.cfg.whisker_touch;
      if (d > bb_.cfg.front_hit) c = std::min(1.0, 0.6 + d);
    }
    if (!felt && bb_.sonar_min(0.0, 0.3) < bb_.cfg.front_sonar_hit) c = std::max(c, 0.9);
    if (c > 0.5) {
      bb_.last_front_hit_t = bb_.s.t;
      last_c_ = c;
    } else if (bb_.s.t - bb_.last_front_hit_t < bb_.cfg.hit_hold_s) {
      // A reflex, latched: Stop backs off for a while, not only until the whisker is free.
      c = std::max(c, last_c_);
    }
    return c;
  }

 private:
  Blackboard& bb_;
  double last_c_ = 0;
};

// Follow's command: round an inner corner, keep the left wheel clear of a leg, or track the
// wall with the PID.
void follow_command(Blackboard& bb) {
  const auto& c = bb.cfg;
  if (bb.corner_turn()) {
    // An inner corner or an obstacle ahead, not yet a hit: turn right round it, creeping,
    // until the left whiskers can find the new wall.
    bb.cmd.v = c.corner_creep;
    bb.cmd.w = -c.stop_turn;
  } else if (bb.guard.advice() == WheelGuard::Advice::TurnOut) {
    // Something between Flo and the wall (a leg) just ahead of the left wheel: turn out on
    // the spot (driving on would bring the wheel to it before the turn clears it).
    bb.cmd.v = 0;
    bb.cmd.w = -c.stop_turn;
    bb.pid.reset();
  } else if (bb.guard.advice() == WheelGuard::Advice::Hold) {
    // Turned out far enough: straight on until the axle has passed it.
    bb.cmd.v = c.corner_speed;
    bb.cmd.w = 0;
    bb.pid.reset();
  } else if (bb.filter.valid()) {
    const double psi = bb.filter.angle();
    const double v = c.follow_speed * std::clamp(std::cos(2 * psi), 0.3, 1.0);
    const double e = bb.filter.distance() - c.set_distance;
    bb.cmd.v = v;
    bb.cmd.w = bb.pid.update(e, -v * std::sin(psi), bb.dt);
  } else {
    // One whisker only (the wall's end or a start): bend towards the wall.
    bb.cmd.v = c.corner_speed;
    bb.cmd.w = bb.left_front_touch() ? -0.3 : c.corner_turn;
  }
}

// Follow: the PID on the filter's wall distance, brush down (sweeping).
class FollowCm final : public abba::CompetenceModule {
 public:
  explicit FollowCm(Blackboard& bb) : bb_(bb) {}
  void activate(abba::CmContext&) override {
    bb_.pid.reset();
    bb_.tool = bb_.cfg.brush_sweep;
  }
  abba::CmStatus iterate(abba::CmContext&) override {
    bb_.tool = bb_.cfg.brush_sweep;
    follow_command(bb_);
    return abba::CmStatus::Running;
  }

 private:
  Blackboard& bb_;
};

// DumpLitter: turn right away from the wall, drive out to open floor (every sonar range
// above the clearance, no whisker touching), lift the brush (the pile stays), turn back
// towards the wall. It never dumps near a wall: blocked, or driven max_travel without open
// floor, it turns on the spot and tries along the new line.
// Announces "dump_start" when it begins and "pile" when it is done. An interrupted dump
// (a FrontHit on the way out) resumes where it was. Begun within leg_distance of the last pole
// recognised along a wall (a desk's leg), it first follows on until the legs are that far
// behind. Still looking for open floor give_up_s
// after it began, it gives up (the brush keeps its load) and restarts the Timer.
class DumpCm final : public abba::CompetenceModule {
 public:
  DumpCm(Blackboard& bb, abba::FdId timer) : bb_(bb), timer_(timer) {}
  void activate(abba::CmContext&) override {
    if (phase_ == Phase::Idle) {
      started_t_ = bb_.s.t;
      phase_ = near_legs() ? Phase::Clear : Phase::TurnAway;
      turn_.start(bb_.s.theta);
      bb_.cmd.announcements.push_back({"dump_start", {}});
    } else if (phase_ == Phase::TurnAway || phase_ == Phase::TurnBack) {
      turn_.start(bb_.s.theta - turned_);
    }
  }
  abba::CmStatus iterate(abba::CmContext& ctx) override {
    const auto& c = bb_.cfg;
    const auto& s = bb_.s;
    switch (phase_) {
      case Phase::Idle:
        break;
      case Phase::Clear:
        // Legs along this wall (a desk over it, chairs before it): follow on, sweeping,
        // until they are behind, so as not to drive out among them.
        follow_command(bb_);
        if (!near_legs() || s.t - started_t_ > c.clear_max_s) {
          phase_ = Phase::TurnAway;
          turn_.start(s.theta);
        }
        break;
      case Phase::TurnAway:
        turned_ = turn_.update(s.theta);
        bb_.cmd.w = -c.dump_turn_rate;
        if (-turned_ >= c.dump_turn_away) {
          phase_ = Phase::DriveOut;
          out_x_ = s.x, out_y_ = s.y;
        }
        break;
      case Phase::DriveOut: {
        if (c.dump_give_up_s > 0 && s.t - started_t_ > c.dump_give_up_s) {
          // No open floor within reach (a corridor): keep the load, sweep on, and try again
          // where the next Timer period finds Flo.
          ++bb_.dumps_given_up;
          ctx.net.set_fd_value(timer_, 0.0);
          phase_ = Phase::Idle;
          turned_ = 0;
          return abba::CmStatus::Finished;
        }
        const double travelled = std::hypot(s.x - out_x_, s.y - out_y_);
        const double all = bb_.sonar_min(0.0, M_PI);
        const bool clear = travelled >= c.dump_min_travel && all >= c.dump_clearance;
        const bool touch = s.whiskers_valid && std::max({s.front_left.deflection, s.front_right.deflection,
                                                         s.left_front.deflection, s.left_rear.deflection}) > c.whisker_touch;
        if (clear && !touch) {
          phase_ = Phase::Dump;
        } else if (touch || bb_.sonar_min(0.0, 0.4) < c.dump_front_block || bb_.edge_ahead_left(c.dump_ahead_left) ||
                   travelled >= c.dump_max_travel) {
          // Blocked, or no open floor along this line: turn on the spot and go on from here.
          bb_.cmd.w = -c.dump_turn_rate;
          if (travelled >= c.dump_max_travel) out_x_ = s.x, out_y_ = s.y;
        } else {
          bb_.cmd.v = c.dump_speed;
        }
        break;
      }
      case Phase::Dump: {
        bb_.tool = 0;  // brush up: its load stays behind as a pile
        const double ct = std::cos(s.theta), st = std::sin(s.theta);
        pile_x_ = s.x + ct * c.brush_x - st * c.brush_y;
        pile_y_ = s.y + st * c.brush_x + ct * c.brush_y;
        pile_t_ = s.t;
        ++bb_.dumps;
        phase_ = Phase::Lift;
        break;
      }
      case Phase::Lift:
        // Still, until the brush has spun down and let go where pile_x_, pile_y_ says.
        bb_.tool = 0;
        if (s.t - pile_t_ >= c.dump_lift_s) {
          phase_ = Phase::TurnBack;
          turn_.start(s.theta);
          turned_ = 0;
        }
        break;
      case Phase::TurnBack:
        turned_ = turn_.update(s.theta);
        bb_.cmd.w = c.dump_turn_rate;
        if (turned_ >= c.dump_turn_back) {
          // Done: the pile relative to Flo now, and a fresh Timer period.
          const double dx = pile_x_ - s.x, dy = pile_y_ - s.y;
          const double ct = std::cos(s.theta), st = std::sin(s.theta);
          PileReport r{static_cast<float>(ct * dx + st * dy), static_cast<float>(-st * dx + ct * dy),
                       static_cast<float>(s.t - pile_t_)};
          bb_.cmd.announcements.push_back({"pile", encode_pile(r)});
          ctx.net.set_fd_value(timer_, 0.0);
          phase_ = Phase::Idle;
          turned_ = 0;
          return abba::CmStatus::Finished;
        }
        break;
    }
    return abba::CmStatus::Running;
  }

 private:
  bool near_legs() const {
    const auto& l = bb_.wall_leg;
    return l && std::hypot(bb_.s.x - l->first, bb_.s.y - l->second) < bb_.cfg.dump_leg_distance;
  }
  enum class Phase { Idle, Clear, TurnAway, DriveOut, Dump, Lift, TurnBack };
  Blackboard& bb_;
  abba::FdId timer_;
  Phase phase_ = Phase::Idle;
  TurnMeter turn_;
  double turned_ = 0;
  double out_x_ = 0, out_y_ = 0, started_t_ = 0;
  double pile_x_ = 0, pile_y_ = 0, pile_t_ = 0;
};

// ReverseTurn: find a wall for the left whiskers. Just after a front hit it turns right on
// the spot (what Stop began), so it does not drive into the same obstacle again; just after
// losing a wall (an outer corner, a door frame) it arcs left round its end; otherwise it
// drives straight until something touches.
class ReverseTurnCm final : public abba::CompetenceModule {
 public:
  explicit ReverseTurnCm(Blackboard& bb) : bb_(bb) {}
  abba::CmStatus iterate(abba::CmContext&) override {
    const auto& c = bb_.cfg;
    if (bb_.s.t - bb_.last_front_hit_t < c.hit_turn_s) {
      bb_.cmd.v = 0;
      bb_.cmd.w = -c.stop_turn;
    } else if (bb_.s.t - bb_.last_wall_t < c.corner_memory_s) {
      bb_.cmd.v = c.corner_speed;
      bb_.cmd.w = c.corner_turn;
    } else if (bb_.edge_ahead_left(c.seek_ahead_left)) {
      // A face across the path ahead-left, its edge maybe between the front-left whisker
      // and the body's side, where nothing else looks: turn right on the spot to bring it
      // alongside the left whiskers, as at an inner corner, before the body meets it.
      bb_.cmd.v = 0;
      bb_.cmd.w = -c.stop_turn;
    } else {
      bb_.cmd.v = c.seek_speed;
      bb_.cmd.w = 0;
    }
    return abba::CmStatus::Running;
  }

 private:
  Blackboard& bb_;
};

// Stop: the reflex on FrontHit. Halts, then backs off turning right (away from the wall
// on the left) until the front is free.
class StopCm final : public abba::CompetenceModule {
 public:
  explicit StopCm(Blackboard& bb) : bb_(bb) {}
  abba::CmStatus iterate(abba::CmContext& ctx) override {
    if (ctx.ticks_active <= 1) return abba::CmStatus::Running;  // one tick at rest first
    bb_.cmd.v = -bb_.cfg.stop_reverse_speed;
    bb_.cmd.w = -bb_.cfg.stop_turn;
    return abba::CmStatus::Running;
  }

 private:
  Blackboard& bb_;
};

}  // namespace

void register_flo_types(abba::Registry& registry, Blackboard& bb) {
  Blackboard* b = &bb;
  registry.register_fd("flo_left_wall", [b](const abba::FdSpec&, const abba::BuildContext&) {
    return std::make_unique<LeftWallFd>(*b);
  });
  registry.register_fd("flo_front_hit", [b](const abba::FdSpec&, const abba::BuildContext&) {
    return std::make_unique<FrontHitFd>(*b);
  });
  registry.register_cm("flo_follow", [b](const abba::CmSpec&, const abba::BuildContext&) {
    return std::make_unique<FollowCm>(*b);
  });
  registry.register_cm(
      "flo_dump",
      [b](const abba::CmSpec& spec, const abba::BuildContext& ctx) {
        const std::string name = spec.params.get_string("timer", "Timer");
        const abba::FdId timer = ctx.fd_id(name);
        if (timer == abba::kNone)
          throw abba::ConfigError("timer", "CM " + spec.name + ": timer FD '" + name + "' is not defined");
        return std::make_unique<DumpCm>(*b, timer);
      },
      {"timer"});
  registry.register_cm("flo_reverse_turn", [b](const abba::CmSpec&, const abba::BuildContext&) {
    return std::make_unique<ReverseTurnCm>(*b);
  });
  registry.register_cm("flo_stop", [b](const abba::CmSpec&, const abba::BuildContext&) {
    return std::make_unique<StopCm>(*b);
  });
}

}  // namespace flo
