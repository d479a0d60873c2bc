#include "sim/world/actors.hpp"

#include <algorithm>
#include <cmath>

namespace cleaning::sim {

ActorState personAt(const PersonSpec& p, double t) {
  std::vector<Vec2> pts = p.path;
  if (p.loop) {
    pts.push_back(p.path.front());
  } else {
    for (size_t i = p.path.size() - 1; i-- > 0;) pts.push_back(p.path[i]);
  }
  // Cycle: for each leg, walk then pause at its end.
  double cycle = 0;
  for (size_t i = 0; i + 1 < pts.size(); ++i)
    cycle += std::hypot(pts[i + 1].x - pts[i].x, pts[i + 1].y - pts[i].y) / p.speed + p.pause_s;
  ActorState st;
  const double h0 = std::atan2(pts[1].y - pts[0].y, pts[1].x - pts[0].x);
  st.pose = {pts[0].x, pts[0].y, h0};
  if (t < p.start_delay_s || cycle <= 0) return st;
  double tau = std::fmod(t - p.start_delay_s, cycle);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[i + 1];
    const double len = std::hypot(b.x - a.x, b.y - a.y), walk = len / p.speed;
    const double heading = len > 1e-9 ? std::atan2(b.y - a.y, b.x - a.x) : st.pose.theta;
    if (tau < walk) {
      const double f = tau / walk;
      st.pose = {a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f, heading};
      st.vx = (b.x - a.x) / walk, st.vy = (b.y - a.y) / walk;
      return st;
    }
    tau -= walk;
    if (tau < p.pause_s) {
      st.pose = {b.x, b.y, heading};
      return st;
    }
    tau -= p.pause_s;
    st.pose = {b.x, b.y, heading};
  }
  return st;
}

double doorOpenAt(const DoorSpec& d, double t) {
  double f = d.initially_open ? 1.0 : 0.0, target = f, now = 0.0;
  const double rate = 1.0 / d.swing_time_s;
  auto advance = [&](double until) {
    const double dt = until - now;
    f = target > f ? std::min(target, f + rate * dt) : std::max(target, f - rate * dt);
    now = until;
  };
  if (d.schedule.empty()) return f;
  for (int period = 0;; ++period) {
    const double base = d.period_s > 0 ? period * d.period_s : 0.0;
    for (const auto& e : d.schedule) {
      const double te = base + e.t;
      if (te > t) {
        advance(t);
        return f;
      }
      advance(te);
      target = e.open ? 1.0 : 0.0;
    }
    if (d.period_s <= 0) break;
  }
  advance(t);
  return f;
}

ActorState doorLeafAt(const DoorSpec& d, double t) {
  // Angular velocity from a short finite difference of the schedule.
  const double dt = 1e-3;
  return doorLeafFor(d, doorOpenAt(d, t), doorOpenAt(d, t + dt), dt);
}

ActorState doorLeafFor(const DoorSpec& d, double f, double f2, double dt) {
  const double angle = d.closed_heading + d.swing * f;
  ActorState st;
  st.pose = {d.hinge.x + std::cos(angle) * d.width / 2, d.hinge.y + std::sin(angle) * d.width / 2, angle};
  st.omega = d.swing * (f2 - f) / dt;
  const double a2 = d.closed_heading + d.swing * f2;
  st.vx = (std::cos(a2) - std::cos(angle)) * d.width / 2 / dt;
  st.vy = (std::sin(a2) - std::sin(angle)) * d.width / 2 / dt;
  return st;
}

double brightnessAt(const LightingSpec& l, double t) {
  const auto& k = l.keys;
  if (k.size() == 1) return k.front().brightness;
  double tau = t;
  if (l.period_s > 0) tau = std::fmod(t, l.period_s);
  if (tau <= k.front().t) return k.front().brightness;
  for (size_t i = 0; i + 1 < k.size(); ++i)
    if (tau < k[i + 1].t) {
      const double f = (tau - k[i].t) / (k[i + 1].t - k[i].t);
      return k[i].brightness + (k[i + 1].brightness - k[i].brightness) * f;
    }
  return k.back().brightness;
}

}  // namespace cleaning::sim
