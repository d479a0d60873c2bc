#include "robots/joh/steer.hpp"

#include <algorithm>
#include <cmath>

namespace joh {

std::vector<Point> sonar_points(const SonarScan& s) {
  std::vector<Point> out;
  if (!s.valid) return out;
  for (std::size_t i = 0; i < s.angle.size() && i < s.range.size(); ++i) {
    if (s.range[i] >= s.max_range - 1e-3) continue;
    const double r = s.ring_radius + s.range[i];
    for (double off : {-0.17, 0.0, 0.17}) out.push_back({r * std::cos(s.angle[i] + off), r * std::sin(s.angle[i] + off)});
  }
  return out;
}

double clearance(const std::vector<Point>& obstacles, double phi, double half_width, double horizon) {
  const double c = std::cos(phi), s = std::sin(phi);
  double best = horizon;
  for (const auto& p : obstacles) {
    const double along = c * p.x + s * p.y, lateral = -s * p.x + c * p.y;
    if (along <= -0.1 || std::abs(lateral) >= half_width) continue;
    best = std::min(best, std::max(0.0, along));
  }
  return best;
}

Steer steer(const std::vector<Point>& obstacles, double desired, double speed, const JohConfig& c) {
  Steer out;
  out.ahead = clearance(obstacles, 0.0, c.half_width);
  double best_score = -1e9, best_phi = 0, best_clear = 0;
  for (int k = -15; k <= 15; ++k) {
    const double phi = 0.1 * k;
    const double cl = clearance(obstacles, phi, c.half_width);
    if (cl < c.stop_clearance + 0.1) continue;
    const double score = std::min(cl, 2.5) - c.wander_turn_bias * std::abs(wrap(phi - desired)) - 0.05 * std::abs(phi);
    if (score > best_score) best_score = score, best_phi = phi, best_clear = cl;
  }
  if (best_score < -1e8) {
    // Nothing open ahead or to the sides: turn on the spot, towards the freer side.
    const double l = clearance(obstacles, 1.2, c.half_width), r = clearance(obstacles, -1.2, c.half_width);
    out.blocked = true;
    out.w = (l >= r ? 1.0 : -1.0) * c.max_turn;
    out.heading = l >= r ? 1.57 : -1.57;
    return out;
  }
  out.heading = best_phi;
  (void)best_clear;
  out.w = std::clamp(c.turn_gain * best_phi, -c.max_turn, c.max_turn);
  // Speed from the run straight ahead (where the body goes first) and the turn asked.
  const double f = std::clamp((out.ahead - c.stop_clearance) / (c.slow_clearance - c.stop_clearance), 0.0, 1.0);
  out.v = speed * f * std::clamp(std::cos(best_phi), 0.0, 1.0);
  if (out.ahead < c.stop_clearance) out.v = 0, out.blocked = true;
  return out;
}

std::optional<NearEcho> nearest_echo(const SonarScan& s, double within, bool behind_only) {
  std::optional<NearEcho> best;
  for (std::size_t i = 0; i < s.angle.size() && i < s.range.size(); ++i) {
    if (s.range[i] >= s.max_range - 1e-3) continue;
    if (behind_only && std::abs(std::remainder(s.angle[i], 2 * M_PI)) <= M_PI / 2) continue;
    const double d = s.ring_radius + s.range[i];
    if (d < (best ? best->distance : within)) best = NearEcho{d, s.angle[i]};
  }
  return best;
}

double sweep_contact_deg(const Point& p, double dir, const JohConfig& c) {
  const double hx = c.turn_half_length_m + 0.02, hy = c.turn_half_width_m + 0.02;
  for (int a = 0; a < 90; ++a) {
    // The box turned dir * a is the point turned -dir * a in the box's frame.
    const double t = -dir * a * M_PI / 180, x = std::cos(t) * p.x - std::sin(t) * p.y, y = std::sin(t) * p.x + std::cos(t) * p.y;
    if (std::abs(x) <= hx && std::abs(y) <= hy) return a;
  }
  return 90;
}

TurnGuarded turn_guard(const SonarScan& s, double v, double w, const JohConfig& c, const std::vector<Point>& remembered) {
  TurnGuarded g{v, w, false};
  if (c.turn_corner_m <= 0 || std::abs(w) < 0.05 || !s.valid) return g;
  auto near = nearest_echo(s, c.turn_corner_m + c.turn_margin_m);
  for (const auto& p : remembered)
    if (const double d = std::hypot(p.x, p.y); d < (near ? near->distance : c.turn_corner_m + c.turn_margin_m))
      near = NearEcho{d, std::atan2(p.y, p.x)};
  if (!near) return g;
  const double bearing = near->bearing;
  // The corner nearest it swings away from it turning one way: right for something ahead
  // of the axle on the left (or behind it on the right), left otherwise. Beside the axle
  // either way brings a corner round.
  const double side = std::sin(bearing) * std::cos(bearing);
  double safe = std::abs(side) < 0.1 ? 0.0 : side > 0 ? -1.0 : 1.0;
  if (c.turn_exact) {
    // That holds beside the box; off its front or rear edge it is the other way round (the
    // rear edge's corner turns into what lies behind the edge: team seed 12, 156-168 s, the
    // rear edge struck a chair's legs 12-16 cm off the axis). The way that meets it later.
    const Point at{near->distance * std::cos(bearing), near->distance * std::sin(bearing)};
    const double left = sweep_contact_deg(at, 1.0, c), right = sweep_contact_deg(at, -1.0, c);
    if (left >= 90 && right >= 90) return g;
    safe = left > right + 5 ? 1.0 : right > left + 5 ? -1.0 : 0.0;
  }
  if (safe * w > 0) return g;
  g.held = true;
  g.w = 0;
  // Straight away from it along the axis: back from one ahead of the axle, on from one
  // behind it; from one beside the axle, whichever way is open. The way is judged for the
  // box itself (steering's corridor is wider: an echo beside the axle closed both ways, and
  // Joh stood still beside a desk leg for 700 s of team seed 2).
  auto pts = sonar_points(s);
  pts.insert(pts.end(), remembered.begin(), remembered.end());
  const bool fwd = clearance(pts, 0.0, c.turn_away_half_width) > 0.3;
  const bool back = clearance(pts, M_PI, c.turn_away_half_width) > 0.3;
  const double along = std::cos(bearing);
  const double dir = along > 0.1 ? (back ? -1.0 : 0.0) : along < -0.1 ? (fwd ? 1.0 : 0.0) : fwd ? 1.0 : back ? -1.0 : 0.0;
  if (dir != 0) {
    g.v = dir * c.turn_away_speed;
  } else {
    // No way out along the axis: the turn that frees the corner; beside the axle neither
    // does, and standing still frees nothing: the turn asked, slowly.
    g.v = 0;
    g.w = safe != 0 ? safe * std::abs(w) : std::clamp(w, -0.3, 0.3);
  }
  return g;
}

}  // namespace joh
