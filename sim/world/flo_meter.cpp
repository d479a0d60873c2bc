#include "sim/world/flo_meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/world/actors.hpp"
#include "sim/world/floor_plan.hpp"

namespace cleaning::sim {
namespace {

struct P2 {
  double x, y;
};

double segDist(P2 p, P2 a, P2 b, double* along = nullptr) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
  if (along) *along = t * std::sqrt(l2);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

bool segIntersect(P2 a, P2 b, P2 c, P2 d, P2& out) {
  const double rx = b.x - a.x, ry = b.y - a.y, sx = d.x - c.x, sy = d.y - c.y;
  const double den = rx * sy - ry * sx;
  if (std::abs(den) < 1e-12) return false;
  const double t = ((c.x - a.x) * sy - (c.y - a.y) * sx) / den;
  const double u = ((c.x - a.x) * ry - (c.y - a.y) * rx) / den;
  if (t < 0 || t > 1 || u < 0 || u > 1) return false;
  out = {a.x + t * rx, a.y + t * ry};
  return true;
}

bool solidBox(ObstacleKind k) {
  return k == ObstacleKind::Wall || k == ObstacleKind::Cabinet || k == ObstacleKind::Equipment || k == ObstacleKind::Book;
}

std::vector<P2> grown(const StaticBox& b, double g) {
  StaticBox c = b;
  c.size.x += 2 * g;
  c.size.y += 2 * g;
  std::vector<P2> out;
  for (const auto& p : c.corners()) out.push_back({p.x, p.y});
  return out;
}

}  // namespace

FloMeter::FloMeter(const World& world, int robot, FloMeterConfig cfg) : cfg_(cfg), robot_(robot) {
  const FloorPlan& plan = world.floorPlan();
  // Through open doors: a corridor Flo gets into has real walls and corners.
  auto open_floor = [&](double x, double y) { return plan.reachableThroughDoors(x, y) && plan.clearance(x, y) > 0.02; };
  auto add = [&](True t) {
    for (const auto& o : true_)
      if (o.kind == t.kind && std::hypot(o.x - t.x, o.y - t.y) < 0.05 && o.kind != "wall") return;
    true_.push_back(t);
  };
  for (const auto& c : plan.cylinders())
    if (c.kind == ObstacleKind::DeskLeg || c.kind == ObstacleKind::ChairLeg || c.kind == ObstacleKind::Pole) {
      True t{"pole", c.center.x, c.center.y};
      t.radius = c.radius;
      add(t);
    }
  std::vector<const StaticBox*> solid;
  for (const auto& b : plan.boxes())
    if (solidBox(b.kind)) solid.push_back(&b);
  for (const auto* b : solid) {
    const auto cs = b->corners();
    for (size_t i = 0; i < cs.size(); ++i) {
      // Outer corner: the floor just beyond it diagonally and along both its sides' lines
      // is open (a box corner flush on another's side is no corner).
      {
        const auto& pv = cs[(i + cs.size() - 1) % cs.size()];
        const auto& nx = cs[(i + 1) % cs.size()];
        const double ax = cs[i].x - pv.x, ay = cs[i].y - pv.y, an = std::hypot(ax, ay);
        const double bx = cs[i].x - nx.x, by = cs[i].y - nx.y, bn = std::hypot(bx, by);
        const double ux = ax / an + bx / bn, uy = ay / an + by / bn, n = std::hypot(ux, uy);
        if (open_floor(cs[i].x + 0.05 * ux / n, cs[i].y + 0.05 * uy / n) &&
            open_floor(cs[i].x + 0.05 * ax / an, cs[i].y + 0.05 * ay / an) &&
            open_floor(cs[i].x + 0.05 * bx / bn, cs[i].y + 0.05 * by / bn))
          add({"outer_corner", cs[i].x, cs[i].y});
      }
      // Wall: a side of at least 1 m with open floor in front of its middle.
      const auto& a = cs[i];
      const auto& e = cs[(i + 1) % cs.size()];
      const double len = std::hypot(e.x - a.x, e.y - a.y);
      if (len >= cfg_.wall_pass_length) {
        // Open floor in front of at least wall_pass_length of it (sampled every 5 cm).
        const double tx = (e.x - a.x) / len, ty = (e.y - a.y) / len;
        double nx = -ty, ny = tx;  // the side's normal, outwards
        const double mx = 0.5 * (a.x + e.x), my = 0.5 * (a.y + e.y);
        if ((mx - b->center.x) * nx + (my - b->center.y) * ny < 0) nx = -nx, ny = -ny;
        int open = 0;
        for (double u = 0.025; u < len; u += 0.05)
          open += open_floor(a.x + u * tx + 0.05 * nx, a.y + u * ty + 0.05 * ny);
        if (open * 0.05 >= cfg_.wall_pass_length) {
          True t{"wall", a.x, a.y, e.x, e.y};
          true_.push_back(t);
        }
      }
    }
  }
  // Inner corners: where the (slightly grown) sides of two boxes cross, on open floor's edge.
  for (size_t i = 0; i < solid.size(); ++i)
    for (size_t j = i + 1; j < solid.size(); ++j) {
      const auto A = grown(*solid[i], 0.01), B = grown(*solid[j], 0.01);
      for (size_t a = 0; a < 4; ++a)
        for (size_t b = 0; b < 4; ++b) {
          P2 p;
          if (!segIntersect(A[a], A[(a + 1) % 4], B[b], B[(b + 1) % 4], p)) continue;
          if (plan.clearance(p.x, p.y) > 0.03) continue;
          // Concave: open floor in one quadrant only (a side meeting a side), not along a
          // flat side where two boxes merely touch.
          int open = 0;
          for (auto [dx, dy] : {std::pair{1, 1}, {1, -1}, {-1, 1}, {-1, -1}}) open += open_floor(p.x + 0.05 * dx, p.y + 0.05 * dy);
          if (open == 1) add({"inner_corner", p.x, p.y});
        }
    }
  // A wall's end at a door's gap is a corner only while the door is open (report() knows
  // the open leaf's corners): a closed leaf closes the gap flush.
  for (const auto& d : world.scenario().doors) {
    const P2 a{d.hinge.x, d.hinge.y};
    const P2 b{d.hinge.x + d.width * std::cos(d.closed_heading), d.hinge.y + d.width * std::sin(d.closed_heading)};
    std::erase_if(true_, [&](const True& t) {
      return (t.kind == "outer_corner" || t.kind == "inner_corner") && segDist({t.x, t.y}, a, b) < 0.1;
    });
  }
  // Doors: the gap's middle.
  for (size_t k = 0; k < world.scenario().doors.size(); ++k) {
    const auto& d = world.scenario().doors[k];
    True t{"door", d.hinge.x + 0.5 * d.width * std::cos(d.closed_heading),
           d.hinge.y + 0.5 * d.width * std::sin(d.closed_heading)};
    t.door = static_cast<int>(k);
    true_.push_back(t);
  }
  // Which side of a door each is on: a whisker on one side of a wall passes nothing on the
  // other (the corridor's corners stand 0.11 m behind the lab's north wall).
  for (auto& t : true_) {
    // A point's surroundings, or a wall side's along its length (furniture may stand at
    // its middle: the west wall's is behind a cabinet).
    const double len = t.kind == "wall" ? std::hypot(t.x2 - t.x, t.y2 - t.y) : 0.0;
    bool lab = false;
    for (double u = 0; u <= len && !lab; u += 0.1) {
      const double x = len > 0 ? t.x + u / len * (t.x2 - t.x) : t.x, y = len > 0 ? t.y + u / len * (t.y2 - t.y) : t.y;
      for (double dx : {-0.08, 0.0, 0.08})
        for (double dy : {-0.08, 0.0, 0.08}) lab = lab || plan.reachable(x + dx, y + dy);
    }
    t.behind_door = !lab;
  }
}

bool FloMeter::onFlosSide(const True& l, bool flo_behind_door) {
  return l.kind == "door" || l.behind_door == flo_behind_door;  // a door is on both sides
}

void FloMeter::sample(const World& world) {
  const auto& sc = world.scenario();
  const auto truth = world.truth();
  const Pose2 p = truth.robots[static_cast<size_t>(robot_)].pose;
  const double t = world.time();
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  // What the left whiskers really touch.
  std::vector<P2> contacts;
  int left_touching = 0;
  const auto& spec = world.robotSpec(robot_);
  const auto ws = world.trueWhiskers(robot_);
  for (size_t i = 0; i < ws.size() && i < spec.whiskers.size(); ++i) {
    const auto& w = spec.whiskers[i];
    if (!ws[i].touching || w.name.rfind("left", 0) != 0) continue;
    ++left_touching;
    const double mx = p.x + c * w.mount.x - s * w.mount.y, my = p.y + s * w.mount.x + c * w.mount.y;
    contacts.push_back({mx + ws[i].distance_m * std::cos(p.theta + w.angle), my + ws[i].distance_m * std::sin(p.theta + w.angle)});
  }
  // Straight walls, from the scenario's wall segments (not furniture sides).
  auto wd = [&](double x, double y) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& w : sc.walls)
      best = std::min(best, segDist({x, y}, {w.from.x, w.from.y}, {w.to.x, w.to.y}) - w.thickness / 2);
    return best;
  };
  const double d = wd(p.x, p.y);
  const auto& rt = truth.robots[static_cast<size_t>(robot_)];
  const bool straight = rt.speed_m_s >= cfg_.min_speed && left_touching == 2 && d <= cfg_.reach &&
                        std::abs(wd(p.x + cfg_.span * c, p.y + cfg_.span * s) - d) <= cfg_.tol &&
                        std::abs(wd(p.x - cfg_.span * c, p.y - cfg_.span * s) - d) <= cfg_.tol &&
                        wd(p.x + 0.5 * s, p.y - 0.5 * c) > d;
  if (!straight) {
    straight_since_ = -1;
  } else {
    if (straight_since_ < 0) straight_since_ = t;
    if (t - straight_since_ >= cfg_.settle_s) {
      ++samples_;
      sq_ += (d - cfg_.set_distance) * (d - cfg_.set_distance);
    }
  }

  if (contacts.empty()) return;
  const bool behind_door = !world.floorPlan().reachable(p.x, p.y);
  for (auto& l : true_) {
    if (!onFlosSide(l, behind_door)) continue;
    for (const auto& q : contacts) {
      if (l.kind == "pole") {
        if (std::hypot(q.x - l.x, q.y - l.y) <= l.radius + cfg_.pole_pass) l.passed = true;
      } else if (l.kind == "outer_corner") {
        if (std::hypot(q.x - l.x, q.y - l.y) <= cfg_.outer_pass) l.passed = true;
      } else if (l.kind == "inner_corner") {
        if (std::hypot(q.x - l.x, q.y - l.y) <= cfg_.inner_pass) l.passed = true;
      } else if (l.kind == "door") {
        const auto k = static_cast<size_t>(l.door);
        if (truth.doors.size() > k && truth.doors[k].open > 0.9 && std::hypot(q.x - l.x, q.y - l.y) <= cfg_.door_pass)
          l.passed = true;
      } else if (l.kind == "wall") {
        double along = 0;
        if (segDist(q, {l.x, l.y}, {l.x2, l.y2}, &along) <= 0.02) {
          l.lo = std::min(l.lo, along);
          l.hi = std::max(l.hi, along);
          if (l.hi - l.lo >= cfg_.wall_pass_length * 0.999) l.passed = true;
        }
      }
    }
  }
}

bool FloMeter::report(const World& world, const std::string& kind, double rel_x, double rel_y) {
  const Pose2 p = world.truth().robots[static_cast<size_t>(robot_)].pose;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  const double x = p.x + c * rel_x - s * rel_y, y = p.y + s * rel_x + c * rel_y;
  auto& count = reports_[kind];
  ++count.reported;
  True* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  const bool behind_door = !world.floorPlan().reachable(p.x, p.y);
  for (auto& l : true_) {
    if (l.kind != kind || !onFlosSide(l, behind_door)) continue;
    const double d = kind == "wall" ? segDist({x, y}, {l.x, l.y}, {l.x2, l.y2}) : std::hypot(x - l.x, y - l.y);
    if (d < best_d) best_d = d, best = &l;
  }
  const double radius = kind == "pole" ? cfg_.pole_match
                        : kind == "door" ? cfg_.door_match
                        : kind == "wall" ? cfg_.wall_match
                                         : cfg_.corner_match;
  bool real = best && best_d <= radius;
  if (real) best->reported = true;
  // An open door's leaf makes real corners (at its hinge and at its free end).
  if (!real && (kind == "inner_corner" || kind == "outer_corner")) {
    const auto truth = world.truth();
    for (size_t k = 0; k < world.scenario().doors.size() && k < truth.doors.size(); ++k) {
      if (truth.doors[k].open < 0.5) continue;
      const auto& d = world.scenario().doors[k];
      const double a = d.closed_heading + truth.doors[k].open * d.swing;
      const double tx = d.hinge.x + d.width * std::cos(a), ty = d.hinge.y + d.width * std::sin(a);
      if (std::hypot(x - d.hinge.x, y - d.hinge.y) <= radius || std::hypot(x - tx, y - ty) <= radius) real = true;
    }
  }
  if (real) ++count.real;
  return real;
}

FloMeterSummary FloMeter::summary() const {
  FloMeterSummary s;
  s.wall_samples = samples_;
  s.wall_rms = samples_ ? std::sqrt(sq_ / samples_) : std::numeric_limits<double>::quiet_NaN();
  s.by_kind = reports_;
  for (const auto& l : true_) {
    auto& k = s.by_kind[l.kind];
    if (l.passed) ++k.passed;
    if (l.passed && l.reported) ++k.passed_reported;
  }
  for (const auto& [kind, k] : s.by_kind) {
    s.all.reported += k.reported;
    s.all.real += k.real;
    s.all.passed += k.passed;
    s.all.passed_reported += k.passed_reported;
  }
  return s;
}

}  // namespace cleaning::sim
