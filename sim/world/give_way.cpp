#include "sim/world/give_way.hpp"

#include <algorithm>
#include <cmath>

namespace cleaning::sim {

namespace {
// The point in the footprint's own frame.
Vec2 toLocal(const Footprint& f, Vec2 p) {
  const double c = std::cos(f.pose.theta), s = std::sin(f.pose.theta);
  const double dx = p.x - f.pose.x, dy = p.y - f.pose.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

double boxDistance(const Footprint& f, Vec2 l) {
  return std::hypot(std::max(std::abs(l.x) - f.hx, 0.0), std::max(std::abs(l.y) - f.hy, 0.0));
}

double pointSegment(Vec2 p, Vec2 a, Vec2 b) {
  const double vx = b.x - a.x, vy = b.y - a.y, len2 = vx * vx + vy * vy;
  const double u = len2 > 0 ? std::clamp(((p.x - a.x) * vx + (p.y - a.y) * vy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - a.x - u * vx, p.y - a.y - u * vy);
}

// Liang-Barsky: does the segment a-b (local frame) enter the box?
bool crosses(const Footprint& f, Vec2 a, Vec2 b) {
  double t0 = 0, t1 = 1;
  const double d[2] = {b.x - a.x, b.y - a.y}, p0[2] = {a.x, a.y}, h[2] = {f.hx, f.hy};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(p0[k]) > h[k]) return false;
      continue;
    }
    double ta = (-h[k] - p0[k]) / d[k], tb = (h[k] - p0[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}
}  // namespace

Footprint footprintOf(const RobotSpec& spec, const Pose2& pose) {
  // The tyres' outer faces may stand out beyond the chassis' sides.
  return {pose, spec.length / 2 + (spec.has_bumper ? 0.03 : 0.0),
          std::max(spec.width / 2, spec.track / 2 + spec.wheel_width / 2)};
}

double distanceTo(const Footprint& f, Vec2 p) { return boxDistance(f, toLocal(f, p)); }

double distanceTo(const Footprint& f, Vec2 a, Vec2 b) {
  const Vec2 la = toLocal(f, a), lb = toLocal(f, b);
  if (crosses(f, la, lb)) return 0.0;
  double d = std::min(boxDistance(f, la), boxDistance(f, lb));
  for (auto [x, y] : {std::pair{f.hx, f.hy}, {-f.hx, f.hy}, {-f.hx, -f.hy}, {f.hx, -f.hy}})
    d = std::min(d, pointSegment({x, y}, la, lb));
  return d;
}

}  // namespace cleaning::sim
