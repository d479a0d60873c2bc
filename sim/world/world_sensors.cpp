// Whiskers, sonar and the bumper. Whiskers and sonar are ODE rays cast when the sensor
// is read; the bumper is a contact-only geom whose contacts are recorded each step.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/world/world_impl.hpp"

namespace cleaning::sim {

namespace {
struct RayQuery {
  int self;
  double best;
};

void rayCallback(void* data, dGeomID ray, dGeomID other) {
  if (dGeomIsSpace(other)) {
    dSpaceCollide2(ray, other, data, &rayCallback);
    return;
  }
  auto* q = static_cast<RayQuery*>(data);
  const auto* t = static_cast<const GeomTag*>(dGeomGetData(other));
  if (t == nullptr || t->kind == GeomTag::Floor || (t->robot >= 0 && t->robot == q->self)) return;
  dContactGeom c;
  if (dCollide(ray, other, 1, &c, sizeof(dContactGeom)) > 0 && c.depth < q->best) q->best = c.depth;
}
}  // namespace

std::optional<double> World::Impl::castRay(const double origin[3], const double dir[3], double length, int self,
                                           unsigned long collide) const {
  dGeomRaySetLength(ray, length);
  dGeomRaySet(ray, origin[0], origin[1], origin[2], dir[0], dir[1], dir[2]);
  dGeomSetCollideBits(ray, collide);
  RayQuery q{self, std::numeric_limits<double>::infinity()};
  dSpaceCollide2(ray, reinterpret_cast<dGeomID>(space), &q, &rayCallback);
  if (!std::isfinite(q.best)) return std::nullopt;
  return q.best;
}

std::vector<WhiskerReading> World::whiskers(int robot) const {
  std::vector<WhiskerReading> out = trueWhiskers(robot);
  const Impl& m = *impl_;
  for (size_t k = 0; k < m.frozen.size(); ++k) {
    if (m.fault_robot[k] != robot || !m.frozen[k] || !faultActive(k)) continue;
    for (auto& w : out)
      if (w.name == m.scenario.faults[k].whisker) w = *m.frozen[k];
  }
  return out;
}

bool World::faultActive(size_t k) const {
  const Impl& m = *impl_;
  if (k >= m.frozen.size()) return false;
  const double t = time();
  const auto& f = m.scenario.faults[k];
  return m.frozen[k].has_value() && t >= f.at_s && t < f.until_s;
}

void World::Impl::updateFaults() {
  const double t = static_cast<double>(steps) * dt;
  for (size_t k = 0; k < scenario.faults.size(); ++k) {
    const auto& f = scenario.faults[k];
    if (fault_robot[k] < 0) continue;  // its robot is not in this run
    if (t >= f.at_s && t < f.until_s && !frozen[k]) {
      // Stuck: from now on it reads what it reads now.
      for (const auto& w : whiskerReadings(fault_robot[k]))
        if (w.name == f.whisker) frozen[k] = w;
    } else if (t >= f.until_s && frozen[k]) {
      frozen[k].reset();
    }
  }
}

std::vector<WhiskerReading> World::trueWhiskers(int robot) const { return impl_->whiskerReadings(robot); }

std::vector<WhiskerReading> World::Impl::whiskerReadings(int robot) const {
  const Impl& m = *this;
  const RobotRt& r = m.robot(robot);
  const Pose2 p = m.pose(robot);
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  std::vector<WhiskerReading> out;
  for (const auto& w : r.spec.whiskers) {
    const double o[3] = {p.x + c * w.mount.x - s * w.mount.y, p.y + s * w.mount.x + c * w.mount.y, w.height};
    const double d[3] = {std::cos(p.theta + w.angle), std::sin(p.theta + w.angle), 0};
    const auto hit = m.castRay(o, d, w.length, robot, kCatStatic | kCatActor | kCatRobot | kCatCable);
    WhiskerReading rd;
    rd.name = w.name;
    rd.length_m = w.length;
    rd.touching = hit.has_value();
    rd.distance_m = hit ? *hit : w.length;
    rd.deflection = (w.length - rd.distance_m) / w.length;
    out.push_back(rd);
  }
  return out;
}

std::vector<SonarReading> World::sonar(int robot) {
  Impl& m = *impl_;
  const RobotRt& r = m.robot(robot);
  const auto& sp = r.spec.sonar;
  const Pose2 p = m.pose(robot);
  std::vector<SonarReading> out;
  for (double a : sp.angles) {
    const double bearing = p.theta + a;
    const double o[3] = {p.x + std::cos(bearing) * sp.ring_radius, p.y + std::sin(bearing) * sp.ring_radius, sp.height};
    double best = std::numeric_limits<double>::infinity();
    // The beam as a fan of rays; the nearest echo wins, as with a real sonar.
    for (int k = 0; k < sp.rays_per_beam; ++k) {
      const double off = sp.rays_per_beam == 1 ? 0.0 : sp.beam_width * (double(k) / (sp.rays_per_beam - 1) - 0.5);
      const double d[3] = {std::cos(bearing + off), std::sin(bearing + off), 0};
      const auto hit = m.castRay(o, d, sp.max_range, robot, kCatStatic | kCatActor | kCatRobot);
      if (hit && *hit < best) best = *hit;
    }
    SonarReading rd;
    rd.angle_rad = a;
    rd.echo = std::isfinite(best);
    if (rd.echo) {
      const double noisy = best + (sp.noise_sd > 0 ? m.sensor_rng.drawGaussian1D(0.0, sp.noise_sd) : 0.0);
      rd.range_m = std::clamp(noisy, sp.min_range, sp.max_range);
    } else {
      rd.range_m = sp.max_range;
    }
    out.push_back(rd);
  }
  return out;
}

double World::sonarMaxRange(int robot) const { return impl_->robot(robot).spec.sonar.max_range; }

BumpReading World::bump(int robot) const {
  const Impl& m = *impl_;
  const RobotRt& r = m.robot(robot);
  BumpReading b;
  b.pressed = r.bump;
  if (r.bump && r.bump_n > 0) {
    const Pose2 p = m.pose(robot);
    const double x = r.bump_x / r.bump_n - p.x, y = r.bump_y / r.bump_n - p.y;
    b.angle_rad = std::remainder(std::atan2(y, x) - p.theta, 2 * M_PI);
  }
  return b;
}

bool World::hasCamera(int robot) const { return impl_->robot(robot).spec.camera.has_value(); }

const CameraModel& World::cameraModel(int robot) const {
  const auto& r = impl_->robot(robot);
  if (!r.spec.camera) throw std::logic_error("robot '" + r.spec.name + "' has no camera");
  return *r.spec.camera;
}

}  // namespace cleaning::sim
