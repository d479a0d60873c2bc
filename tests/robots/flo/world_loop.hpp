#pragma once
// Flo's brain driving the simulated world in-process (no LCM, no CAN): whiskers at 100 Hz,
// sonar at 10 Hz, odometry from the wheel encoders, wheel commands from the body command.
// Measures the wall distance against the world's truth.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "robots/flo/brain.hpp"
#include "sim/world/flo_meter.hpp"
#include "sim/world/world.hpp"

namespace flo::test {

inline std::string source(const std::string& rel) { return std::string(CLEANING_SOURCE_DIR) + "/" + rel; }

inline FloConfig load_config(const std::string& path = source("config/flo.yaml")) {
  pal::Params p = pal::Params::load(path);
  FloConfig c = FloConfig::load(p);
  p.node("motor_bus");
  p.node("abba");  // the network on LCM: main.cpp
  p.get<double>("lockstep_settle_timeout_s", 0.05);
  p.finish();
  return c;
}

// Distance from (x, y) to the nearest wall surface of the scenario (exact, segments).
inline double wall_distance(const cleaning::sim::Scenario& sc, double x, double y) {
  double best = 1e9;
  for (const auto& w : sc.walls) {
    const double dx = w.to.x - w.from.x, dy = w.to.y - w.from.y;
    const double L2 = dx * dx + dy * dy;
    double t = L2 > 0 ? ((x - w.from.x) * dx + (y - w.from.y) * dy) / L2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(x - (w.from.x + t * dx), y - (w.from.y + t * dy)) - w.thickness / 2);
  }
  return best;
}

struct LoopStats {
  int straight_samples = 0;
  double sq_err = 0, sq_est_err = 0;  // tracking (truth - set) and estimate (filter - truth)
  double rms() const { return straight_samples ? std::sqrt(sq_err / straight_samples) : NAN; }
  double est_rms() const { return straight_samples ? std::sqrt(sq_est_err / straight_samples) : NAN; }
  std::vector<std::string> radio;
  int collisions = 0;
  int halted_ticks = 0;  // ticks the brain held Flo still (a stuck whisker)
};

class WorldLoop {
 public:
  explicit WorldLoop(const std::string& scenario_rel) : WorldLoop(cleaning::sim::loadScenario(source(scenario_rel))) {}
  explicit WorldLoop(cleaning::sim::Scenario sc) : WorldLoop(std::move(sc), load_config()) {}
  // With a configuration of its own (a rule switched on or off).
  WorldLoop(cleaning::sim::Scenario sc, FloConfig cfg)
      : cfg_(std::move(cfg)),
        world_(std::move(sc)),
        brain_(cfg_, source("config/networks/flo.yaml")),
        robot_(world_.robotIndex("flo")),
        meter_(world_, robot_, meter_config(cfg_)) {
    const auto& spec = world_.robotSpec(robot_);
    r_ = spec.wheel_radius, track_ = spec.track;
    const auto p = world_.truth().robots[robot_].pose;
    x_ = p.x, y_ = p.y, th_ = p.theta;  // odometry starts at the true pose (any frame works)
    lpos_ = world_.wheel(robot_, cleaning::sim::Side::Left).position_rad;
    rpos_ = world_.wheel(robot_, cleaning::sim::Side::Right).position_rad;
  }

  // Runs `seconds` of sim time at 100 Hz control.
  void run(double seconds) {
    const int ticks = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < ticks; ++i) tick();
  }

  void tick() {
    Sensors s;
    s.t = world_.time();
    s.whiskers_valid = true;
    for (const auto& w : world_.whiskers(robot_)) {
      Whisker v{w.distance_m, w.length_m, w.deflection};
      if (w.name == "left_front") s.left_front = v;
      if (w.name == "left_rear") s.left_rear = v;
      if (w.name == "front_left") s.front_left = v;
      if (w.name == "front_right") s.front_right = v;
    }
    if (n_ % 10 == 0) {
      sonar_ = world_.sonar(robot_);
    }
    s.sonar_valid = !sonar_.empty();
    for (const auto& r : sonar_) {
      s.sonar_angle.push_back(r.angle_rad);
      s.sonar_range.push_back(r.range_m);
    }
    s.sonar_max = world_.sonarMaxRange(robot_);
    odometry();
    s.x = x_, s.y = y_, s.theta = th_;
    const Command c = brain_.step(s);
    if (trace_ && brain_.active() != last_active_) {  // FLO_TRACE=1: selection changes
      last_active_ = brain_.active();
      if (std::getenv("FLO_TRACE_A"))
        for (abba::CmId m = 0; m < brain_.network().cm_slots(); ++m)
          std::printf("    %s a=%.2f ready=%d\n", brain_.network().cm_name(m).c_str(), brain_.network().activation(m),
                      int(brain_.network().ready(m)));
      const auto p = world_.truth().robots[robot_].pose;
      std::printf("t=%7.2f %-12s at (%.2f, %.2f, %4.0f deg) theta=%.1f load %d\n", s.t, last_active_.c_str(), p.x, p.y,
                  p.theta * 180 / M_PI, brain_.network().theta(), world_.toolLoad(robot_));
    }
    if (dbg_from_ >= 0 && s.t >= dbg_from_ && s.t < dbg_from_ + 2.0 && n_ % 5 == 0) {  // FLO_DEBUG_T=seconds
      const auto p = world_.truth().robots[robot_].pose;
      std::printf("  t=%.2f %s (%.3f, %.3f, %.1f) v=%.3f w=%.3f whiskers lf %.3f lr %.3f fl %.3f fr %.3f sonar0 %.3f "
                  "filter %d d=%.3f psi=%.3f collisions %d\n",
                  s.t, brain_.active().c_str(), p.x, p.y, p.theta * 180 / M_PI, c.v, c.w, s.left_front.deflection,
                  s.left_rear.deflection, s.front_left.deflection, s.front_right.deflection,
                  s.sonar_range.empty() ? -1.0 : s.sonar_range[0], int(brain_.blackboard().filter.valid()),
                  brain_.blackboard().filter.distance(), brain_.blackboard().filter.angle(),
                  world_.metrics().robots[robot_].collisions);
    }
    for (const auto& a : c.announcements) stats_.radio.push_back(a.kind);
    for (const auto& l : brain_.landmarks()) {
      double fx = 0, fy = 0;
      to_body(l, s.x, s.y, s.theta, fx, fy);
      const bool real = meter_.report(world_, l.kind, fx, fy);
      if (trace_) {
        const auto p = world_.truth().robots[robot_].pose;
        std::printf("t=%7.2f landmark %-12s %s at (%.2f, %.2f) rel (%.2f, %.2f)\n", s.t, l.kind.c_str(),
                    real ? "real" : "NOT REAL", p.x + std::cos(p.theta) * fx - std::sin(p.theta) * fy,
                    p.y + std::sin(p.theta) * fx + std::cos(p.theta) * fy, fx, fy);
      }
    }
    if (!brain_.halted().empty()) ++stats_.halted_ticks;
    if (n_ % 10 == 0) {
      const int col = world_.metrics().robots[robot_].collisions;
      if (col != stats_.collisions && trace_) {
        const auto p = world_.truth().robots[robot_].pose;
        std::printf("t=%7.2f COLLISION %d at (%.2f, %.2f, %.0f deg) %s\n", s.t, col, p.x, p.y, p.theta * 180 / M_PI,
                    brain_.active().c_str());
      }
      stats_.collisions = col;
    }
    world_.setWheelCommand(robot_, (c.v - c.w * track_ / 2) / r_, (c.v + c.w * track_ / 2) / r_);
    world_.setTool(robot_, c.tool > 1.0);
    measure();
    meter_.sample(world_);
    world_.advance(0.01);
    ++n_;
  }

  const LoopStats& stats() const { return stats_; }
  cleaning::sim::World& world() { return world_; }
  Brain& brain() { return brain_; }
  cleaning::sim::FloMeter& meter() { return meter_; }
  int robot() const { return robot_; }

 private:
  void odometry() {
    const double l = world_.wheel(robot_, cleaning::sim::Side::Left).position_rad;
    const double r = world_.wheel(robot_, cleaning::sim::Side::Right).position_rad;
    const double dl = (l - lpos_) * r_, dr = (r - rpos_) * r_;
    lpos_ = l, rpos_ = r;
    const double ds = 0.5 * (dl + dr), dth = (dr - dl) / track_;
    x_ += ds * std::cos(th_ + dth / 2);
    y_ += ds * std::sin(th_ + dth / 2);
    th_ = std::remainder(th_ + dth, 2 * M_PI);
  }

  // A straight-wall sample: Follow has run 2 s with a wall estimate, and the true wall
  // distance 0.4 m ahead of and behind the centre (along the heading) is the same within
  // 1 cm (no corner, door or wall end near), and the nearest wall is the followed one.
  void measure() {
    if (brain_.active() != "Follow" || !brain_.blackboard().filter.valid()) {
      follow_since_ = -1;
      return;
    }
    if (follow_since_ < 0) follow_since_ = world_.time();
    if (world_.time() - follow_since_ < 2.0) return;
    const auto p = world_.truth().robots[robot_].pose;
    const auto& sc = world_.scenario();
    const double d = wall_distance(sc, p.x, p.y);
    const double ca = std::cos(p.theta), sa = std::sin(p.theta);
    const double da = wall_distance(sc, p.x + 0.4 * ca, p.y + 0.4 * sa);
    const double db = wall_distance(sc, p.x - 0.4 * ca, p.y - 0.4 * sa);
    if (std::abs(da - d) > 0.01 || std::abs(db - d) > 0.01 || d > 0.45) return;
    // The wall must be on the left: the point 0.5 m to the right is further from it.
    if (wall_distance(sc, p.x + 0.5 * sa, p.y - 0.5 * ca) < d) return;
    ++stats_.straight_samples;
    const double e = d - cfg_.set_distance;
    stats_.sq_err += e * e;
    const double ee = brain_.blackboard().filter.distance() - d;
    stats_.sq_est_err += ee * ee;
  }

  FloConfig cfg_;
  cleaning::sim::World world_;
  Brain brain_;
  int robot_;
  double r_ = 0.05, track_ = 0.34;
  double x_ = 0, y_ = 0, th_ = 0, lpos_ = 0, rpos_ = 0;
  std::vector<cleaning::sim::SonarReading> sonar_;
  long n_ = 0;
  bool trace_ = std::getenv("FLO_TRACE") != nullptr;
  double dbg_from_ = std::getenv("FLO_DEBUG_T") ? std::atof(std::getenv("FLO_DEBUG_T")) : -1.0;
  std::string last_active_ = "-";
  double follow_since_ = -1;
  LoopStats stats_;
  cleaning::sim::FloMeter meter_;

  static cleaning::sim::FloMeterConfig meter_config(const FloConfig& c) {
    cleaning::sim::FloMeterConfig m;
    m.set_distance = c.set_distance;
    return m;
  }
};

}  // namespace flo::test
