#include "sim/world/litter.hpp"

#include <cmath>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/random/RandomGenerators.h>

#include "sim/world/yaml_reader.hpp"

namespace cleaning::sim {

namespace {
mrpt::poses::CPose2D se2(const Pose2& p) { return {p.x, p.y, p.theta}; }
}  // namespace

Litter::Litter(const Scenario& s, const FloorPlan& plan) {
  const auto& L = s.litter;
  const double need = std::max(L.min_clearance_m, L.particle_radius_m);
  for (size_t i = 0; i < L.points.size(); ++i) {
    const Vec2 p = L.points[i];
    const std::string inside = plan.obstacleAt(p.x, p.y, L.particle_radius_m);
    if (!inside.empty()) throw ScenarioError(L.point_where[i] + ": litter particle inside " + inside);
    if (p.x < s.xmin || p.x > s.xmax || p.y < s.ymin || p.y > s.ymax)
      throw ScenarioError(L.point_where[i] + ": litter particle off the floor");
    Particle q;
    q.x = p.x, q.y = p.y;
    q.wall_zone = plan.wallDistance(p.x, p.y) < L.wall_zone_m;
    particles_.push_back(q);
  }
  mrpt::random::CRandomGenerator rng(L.seed);
  auto place = [&](int count, bool wall_zone) {
    int placed = 0;
    const long max_attempts = 2000L * count + 1000;
    for (long attempt = 0; placed < count && attempt < max_attempts; ++attempt) {
      const double x = rng.drawUniform(s.xmin, s.xmax), y = rng.drawUniform(s.ymin, s.ymax);
      if (!plan.reachable(x, y) || plan.clearance(x, y) < need) continue;
      if ((plan.wallDistance(x, y) < L.wall_zone_m) != wall_zone) continue;
      Particle q;
      q.x = x, q.y = y, q.wall_zone = wall_zone;
      particles_.push_back(q);
      ++placed;
    }
    if (placed < count)
      throw ScenarioError(L.where + ": could place only " + std::to_string(placed) + " of " + std::to_string(count) +
                          (wall_zone ? " wall-zone" : " open-floor") + " litter particles on reachable floor");
  };
  place(L.wall_zone_count, true);
  place(L.open_floor_count, false);
  brush_load_.assign(s.robots.size(), 0);
  fresh_pile_.assign(s.robots.size(), -1);
}

void Litter::brush(int robot, const Pose2& pose, const BrushSpec& b) {
  const auto P = se2(pose);
  const double hx = b.size.x / 2, hy = b.size.y / 2;
  int& load = brush_load_[static_cast<size_t>(robot)];
  int& fresh = fresh_pile_[static_cast<size_t>(robot)];
  if (fresh >= 0) {  // clear of the pile just dumped (brush grown by the pile's radius)?
    const Pile& p = piles_[static_cast<size_t>(fresh)];
    double lx = 0, ly = 0;
    P.inverseComposePoint(p.x, p.y, lx, ly);
    const double r = pile_radius_[static_cast<size_t>(fresh)];
    if (std::abs(lx - b.center.x) > hx + r || std::abs(ly - b.center.y) > hy + r) fresh = -1;
  }
  for (auto& q : particles_) {
    if (q.state == LitterState::InBrush && q.holder == robot) {
      P.composePoint(q.bx, q.by, q.x, q.y);
      continue;
    }
    if (load >= b.capacity) continue;
    if (q.state != LitterState::Floor && q.state != LitterState::InPile) continue;
    if (fresh >= 0 && q.pile == fresh) continue;
    // Cheap reject before the exact transform.
    if (std::abs(q.x - pose.x) > 1.0 || std::abs(q.y - pose.y) > 1.0) continue;
    double lx = 0, ly = 0;
    P.inverseComposePoint(q.x, q.y, lx, ly);
    if (std::abs(lx - b.center.x) > hx || std::abs(ly - b.center.y) > hy) continue;
    q.state = LitterState::InBrush;
    q.holder = robot;
    q.pile = -1;
    q.bx = lx, q.by = ly;
    ++load;
  }
}

int Litter::inBrush(int robot) const { return brush_load_[static_cast<size_t>(robot)]; }

int Litter::dump(int robot, const Pose2& pose, const BrushSpec& b, double t, const FloorPlan& plan) {
  int& load = brush_load_[static_cast<size_t>(robot)];
  if (load == 0) return 0;
  double cx = 0, cy = 0;
  se2(pose).composePoint(b.center.x, b.center.y, cx, cy);
  const int index = static_cast<int>(piles_.size());
  const double radius = std::max(0.02, b.pile_radius * std::sqrt(load / 50.0));
  // A deterministic sunflower spread: dense in the middle like a swept pile.
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  int i = 0;
  for (auto& q : particles_) {
    if (q.state != LitterState::InBrush || q.holder != robot) continue;
    const double r = radius * std::sqrt((i + 0.5) / load), a = i * golden;
    double x = cx + r * std::cos(a), y = cy + r * std::sin(a);
    // Never inside a wall: pull towards the pile centre until clear.
    for (int k = 0; k < 8 && plan.clearance(x, y) <= 0.005; ++k) x = (x + cx) / 2, y = (y + cy) / 2;
    q.x = x, q.y = y;
    q.state = LitterState::InPile;
    q.holder = -1;
    q.pile = index;
    ++i;
  }
  piles_.push_back({cx, cy, robot, load, t});
  pile_radius_.push_back(radius);
  fresh_pile_[static_cast<size_t>(robot)] = index;
  load = 0;
  return i;
}

int Litter::vacuum(const Pose2& pose, const VacuumSpec& v, const FloorPlan& plan) {
  double nx = 0, ny = 0;
  se2(pose).composePoint(v.center.x, v.center.y, nx, ny);
  const double r2 = v.radius * v.radius;
  int removed = 0;
  for (auto& q : particles_) {
    if (q.state != LitterState::Floor && q.state != LitterState::InPile) continue;
    const double dx = q.x - nx, dy = q.y - ny;
    if (dx * dx + dy * dy > r2) continue;
    if (plan.clearance(q.x, q.y) < v.wall_margin) continue;  // the nozzle cannot reach it
    q.state = LitterState::Vacuumed;
    ++removed;
  }
  for (auto& p : piles_) p.size = 0;
  for (const auto& q : particles_)
    if (q.state == LitterState::InPile) ++piles_[static_cast<size_t>(q.pile)].size;
  return removed;
}

LitterCounts Litter::counts() const {
  LitterCounts c;
  c.initial = static_cast<int>(particles_.size());
  for (const auto& q : particles_) {
    switch (q.state) {
      case LitterState::Floor: ++c.on_floor; break;
      case LitterState::InBrush: ++c.in_brush; break;
      case LitterState::InPile: ++c.in_piles; break;
      case LitterState::Vacuumed: ++c.vacuumed; break;
    }
    if (q.wall_zone) {
      ++c.wall_zone_initial;
      if (q.state == LitterState::Floor) ++c.wall_zone_on_floor;
    }
  }
  for (const auto& p : piles_) c.piles += p.size > 0;
  return c;
}

}  // namespace cleaning::sim
