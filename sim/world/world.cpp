#include "sim/world/world.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "sim/world/actors.hpp"
#include "sim/world/world_impl.hpp"
#include "sim/world/yaml_reader.hpp"

namespace cleaning::sim {

namespace {
std::atomic<long> g_ode_messages{0};

// ODE's solver messages (dWorldStep's "LCP internal error, s <= 0" when a commanded wheel
// speed jumps and the motor hits its torque limit) are benign: the step completes.
// Print the first, count the rest.
void odeMessage(int num, const char* fmt, va_list ap) {
  if (g_ode_messages.fetch_add(1) == 0) {
    std::fprintf(stderr, "ODE message %d: ", num);
    std::vfprintf(stderr, fmt, ap);
    std::fprintf(stderr, " (further ODE messages are only counted: World::odeMessages())\n");
  }
}

void ensureOde() {
  static const bool once = [] {
    dInitODE2(0);
    dSetMessageHandler(&odeMessage);
    return true;
  }();
  (void)once;
  // ODE needs its per-thread data in whichever thread builds or steps a world.
  thread_local bool allocated = false;
  if (!allocated) allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
}

void nearTrampoline(void* data, dGeomID a, dGeomID b) { static_cast<World::Impl*>(data)->nearCallback(a, b); }

// Robots must start on free floor, clear of obstacles and of each other.
void checkPlacement(const Scenario& s, const FloorPlan& plan) {
  auto inside = [](const RobotSpec& r, double x, double y) {
    const double c = std::cos(r.pose.theta), sn = std::sin(r.pose.theta);
    const double lx = c * (x - r.pose.x) + sn * (y - r.pose.y), ly = -sn * (x - r.pose.x) + c * (y - r.pose.y);
    return std::abs(lx) <= r.length / 2 && std::abs(ly) <= r.width / 2;
  };
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& r = s.robots[i];
    const double c = std::cos(r.pose.theta), sn = std::sin(r.pose.theta);
    for (double a = -r.length / 2; a <= r.length / 2 + 1e-9; a += 0.02)
      for (double b = -r.width / 2; b <= r.width / 2 + 1e-9; b += 0.02) {
        const double x = r.pose.x + c * a - sn * b, y = r.pose.y + sn * a + c * b;
        if (x < s.xmin || x > s.xmax || y < s.ymin || y > s.ymax)
          throw ScenarioError(r.where + ": robot '" + r.name + "' is partly off the floor");
        const std::string hit = plan.obstacleAt(x, y, 0.0);
        if (!hit.empty()) throw ScenarioError(r.where + ": robot '" + r.name + "' is inside " + hit);
        for (size_t j = 0; j < i; ++j)
          if (inside(s.robots[j], x, y))
            throw ScenarioError(r.where + ": robot '" + r.name + "' overlaps robot '" + s.robots[j].name + "'");
      }
    for (const auto& d : s.doors) {  // nor in the swing of a door
      const double dist = std::hypot(r.pose.x - d.hinge.x, r.pose.y - d.hinge.y);
      if (dist < d.width + std::hypot(r.length, r.width) / 2 && d.schedule.size() > 0) {
        // Only an error if the robot's centre is inside the swept sector.
        const double a = std::atan2(r.pose.y - d.hinge.y, r.pose.x - d.hinge.x) - d.closed_heading;
        const double wrapped = std::remainder(a, 2 * M_PI);
        const bool in_sector = d.swing > 0 ? (wrapped >= 0 && wrapped <= d.swing) : (wrapped <= 0 && wrapped >= d.swing);
        if (in_sector && dist < d.width)
          throw ScenarioError(r.where + ": robot '" + r.name + "' stands where door '" + d.name + "' swings");
      }
    }
  }
}
}  // namespace

World::Impl::Impl(Scenario s) : scenario(std::move(s)), sensor_rng(scenario.seed ^ 0x5eed5eedULL) {
  ensureOde();
  dt = scenario.physics.step_s;
  tool_every = std::max(1, static_cast<int>(std::lround(scenario.physics.tool_period_s / dt)));
  plan = std::make_unique<FloorPlan>(scenario);
  checkPlacement(scenario, *plan);
  litter = std::make_unique<Litter>(scenario, *plan);

  world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -9.81);
  dWorldSetERP(world, 0.2);
  dWorldSetCFM(world, 1e-5);
  dWorldSetQuickStepNumIterations(world, scenario.physics.iterations);
  dWorldSetContactSurfaceLayer(world, 0.0001);  // more would shrink the wheels' rolling radius
  if (scenario.physics.max_correcting_vel > 0)  // scenario.hpp says why
    dWorldSetContactMaxCorrectingVel(world, scenario.physics.max_correcting_vel);
  dWorldSetAutoDisableFlag(world, 0);
  space = dSimpleSpaceCreate(nullptr);
  {
    // A quadtree: ODE's hash space tests a single geom (a robot part, a sensor ray)
    // against every member in turn, the quadtree only against the blocks it overlaps.
    const dVector3 centre = {(scenario.xmin + scenario.xmax) / 2, (scenario.ymin + scenario.ymax) / 2, 0};
    const dVector3 extents = {scenario.xmax - scenario.xmin + 1, scenario.ymax - scenario.ymin + 1, 12};
    static_space = dQuadTreeSpaceCreate(space, centre, extents, 5);
  }
  dGeomSetCategoryBits(reinterpret_cast<dGeomID>(static_space), kCatStatic | kCatCable);
  dGeomSetCollideBits(reinterpret_cast<dGeomID>(static_space), kCatRobot | kCatRay);
  contacts = dJointGroupCreate(0);
  floor = dCreatePlane(space, 0, 0, 1, 0);
  dGeomSetData(floor, tag({GeomTag::Floor}));
  dGeomSetCategoryBits(floor, kCatFloor);
  dGeomSetCollideBits(floor, kCatRobot);
  ray = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(ray, 1);
  dGeomSetCategoryBits(ray, kCatRay);
  buildStatic();
  buildActors();
  for (size_t i = 0; i < scenario.robots.size(); ++i) buildRobot(scenario.robots[i], static_cast<int>(i));
  ode_rand = static_cast<unsigned long>(scenario.seed);
  for (const auto& f : scenario.faults) {
    int ri = -1;
    for (size_t i = 0; i < scenario.robots.size(); ++i)
      if (scenario.robots[i].name == f.robot) ri = static_cast<int>(i);
    fault_robot.push_back(ri);
  }
  frozen.resize(scenario.faults.size());
  placeActors(false);
  for (auto& r : robots) {
    const int cols = static_cast<int>(std::ceil((scenario.xmax - scenario.xmin) / kCoverageCell));
    const int rows = static_cast<int>(std::ceil((scenario.ymax - scenario.ymin) / kCoverageCell));
    r.coverage = cv::Mat(rows, cols, CV_8U, cv::Scalar(0));
  }
  for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
    robots[static_cast<size_t>(i)].last_metric_pose = pose(i);
    robots[static_cast<size_t>(i)].path.push_back(pose(i));
  }
  updateMetrics(false);
}

World::Impl::~Impl() {
  if (contacts) dJointGroupDestroy(contacts);
  if (ray) dGeomDestroy(ray);
  if (space) dSpaceDestroy(space);  // destroys contained geoms and the static sub-space
  if (world) dWorldDestroy(world);
}

void World::Impl::buildStatic() {
  dSpaceSetCleanup(static_space, 1);
  dSpaceSetCleanup(space, 1);
  int obstacle = 0;
  for (const auto& b : plan->boxes()) {
    dGeomID g = dCreateBox(static_space, b.size.x, b.size.y, b.z1 - b.z0);
    dGeomSetPosition(g, b.center.x, b.center.y, (b.z0 + b.z1) / 2);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, b.heading);
    dGeomSetRotation(g, R);
    const bool cable = b.kind == ObstacleKind::Cable;
    dGeomSetData(g, tag({cable ? GeomTag::Cable : GeomTag::Static, -1, -1, -1, obstacle++}));
    dGeomSetCategoryBits(g, cable ? kCatCable : kCatStatic);
    dGeomSetCollideBits(g, kCatRobot);
  }
  for (const auto& c : plan->cylinders()) {
    dGeomID g = dCreateCylinder(static_space, c.radius, c.z1 - c.z0);
    dGeomSetPosition(g, c.center.x, c.center.y, (c.z0 + c.z1) / 2);
    dGeomSetData(g, tag({GeomTag::Static, -1, -1, -1, obstacle++}));
    dGeomSetCategoryBits(g, kCatStatic);
    dGeomSetCollideBits(g, kCatRobot);
  }
}

void World::Impl::nearCallback(dGeomID a, dGeomID b) {
  if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
    dSpaceCollide2(a, b, this, &nearTrampoline);
    return;
  }
  auto* ta = static_cast<GeomTag*>(dGeomGetData(a));
  auto* tb = static_cast<GeomTag*>(dGeomGetData(b));
  if (ta->robot < 0 && tb->robot < 0) return;
  if (ta->robot >= 0 && ta->robot == tb->robot) return;
  if (ta->robot < 0) {
    std::swap(a, b);
    std::swap(ta, tb);
  }
  // The wheel's sphere rolls on the floor and cables; its tyre's outline (robot_body.cpp)
  // meets everything else.
  auto floor_like = [](const GeomTag* t) { return t->kind == GeomTag::Floor || t->kind == GeomTag::Cable; };
  if ((ta->kind == GeomTag::Wheel && !floor_like(tb)) || (tb->kind == GeomTag::Wheel && !floor_like(ta))) return;
  if ((ta->kind == GeomTag::Tyre && floor_like(tb)) || (tb->kind == GeomTag::Tyre && floor_like(ta))) return;
  // A person stepping around a robot (give_way.hpp) passes it without contact.
  if (tb->kind == GeomTag::Person && people[static_cast<size_t>(tb->actor)].around) return;
  dContact c[4];
  const int n = dCollide(a, b, 4, &c[0].geom, sizeof(dContact));
  if (n == 0) return;
  RobotRt& R = robots[static_cast<size_t>(ta->robot)];
  const auto& ph = scenario.physics;
  const bool wheel_on_world = ta->kind == GeomTag::Wheel && tb->robot < 0;
  const bool caster = ta->kind == GeomTag::Caster || tb->kind == GeomTag::Caster;
  for (int i = 0; i < n; ++i) {
    dContact& k = c[i];
    k.surface.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP;
    k.surface.soft_cfm = 1e-5;
    k.surface.soft_erp = 0.3;
    if (caster) {
      k.surface.mu = 0;
    } else if (wheel_on_world) {
      // Friction and force-dependent slip along the wheel's rolling direction and across it.
      dVector3 axis;
      dJointGetHingeAxis(R.hinge[ta->side], axis);
      const dReal* nrm = k.geom.normal;
      dReal f[3] = {nrm[1] * axis[2] - nrm[2] * axis[1], nrm[2] * axis[0] - nrm[0] * axis[2],
                    nrm[0] * axis[1] - nrm[1] * axis[0]};
      const dReal len = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
      k.surface.mu = ph.wheel_friction;
      if (len > 1e-9) {
        k.surface.mode |= dContactFDir1 | dContactSlip1 | dContactSlip2;
        k.fdir1[0] = f[0] / len, k.fdir1[1] = f[1] / len, k.fdir1[2] = f[2] / len;
        k.surface.slip1 = ph.wheel_slip;
        k.surface.slip2 = 2 * ph.wheel_slip;
      }
    } else {
      k.surface.mu = ph.body_friction;
    }
    dJointID j = dJointCreateContact(world, contacts, &k);
    dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
  }
  if (tb->kind == GeomTag::Floor) return;
  const double now = static_cast<double>(steps) * dt;
  // Body contacts (chassis or wheels, against anything but the floor and cables lying on
  // it) are collisions; the bumper's are the bump sensor's.
  auto record = [&](const GeomTag& self, dGeomID other, const GeomTag& other_tag) {
    RobotRt& r = robots[static_cast<size_t>(self.robot)];
    const GeomTag::Kind kind = self.kind, other_kind = other_tag.kind;
    if (kind == GeomTag::Bumper) {
      r.bump = true;
      for (int i = 0; i < n; ++i) {
        r.bump_x += c[i].geom.pos[0];
        r.bump_y += c[i].geom.pos[1];
        ++r.bump_n;
      }
    } else if ((kind == GeomTag::Chassis || kind == GeomTag::Tyre) && other_kind != GeomTag::Cable) {
      auto it = r.last_contact.find(other);
      if (it == r.last_contact.end() || now - it->second > 0.1) {
        ++r.collisions;
        const char* part = kind == GeomTag::Chassis ? "chassis" : self.side == 0 ? "left wheel" : "right wheel";
        collision_events.push_back(
            {now, r.spec.name, part, describe(other_tag), c[0].geom.pos[0], c[0].geom.pos[1], pose(self.robot)});
      }
      r.last_contact[other] = now;
    }
  };
  record(*ta, b, *tb);
  if (tb->robot >= 0) record(*tb, a, *ta);
}

Pose2 World::Impl::pose(int i) const {
  const RobotRt& r = robot(i);
  const dReal* p = dBodyGetPosition(r.chassis);
  const dReal* R = dBodyGetRotation(r.chassis);
  return {p[0], p[1], std::atan2(R[4], R[0])};
}

RobotRt& World::Impl::robot(int i) {
  if (i < 0 || i >= static_cast<int>(robots.size()))
    throw std::out_of_range("robot index " + std::to_string(i) + " out of range (" + std::to_string(robots.size()) +
                            " robots)");
  return robots[static_cast<size_t>(i)];
}
const RobotRt& World::Impl::robot(int i) const { return const_cast<Impl*>(this)->robot(i); }

void World::Impl::updateTools() {
  for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
    RobotRt& r = robots[static_cast<size_t>(i)];
    if (!r.tool_on) continue;
    if (r.spec.brush) litter->brush(i, pose(i), *r.spec.brush);
    if (r.spec.vacuum) r.vacuumed += litter->vacuum(pose(i), *r.spec.vacuum, *plan);
  }
}

void World::Impl::updateMetrics(bool sample_path) {
  for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
    RobotRt& r = robots[static_cast<size_t>(i)];
    const Pose2 p = pose(i);
    r.distance += std::hypot(p.x - r.last_metric_pose.x, p.y - r.last_metric_pose.y);
    r.last_metric_pose = p;
    // Cells whose centres the body covers: shrink by half a cell, as the fill takes
    // every cell the outline touches.
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    const double hx = r.spec.length / 2 - kCoverageCell / 2, hy = r.spec.width / 2 - kCoverageCell / 2;
    std::vector<cv::Point> poly;
    for (auto [a, b] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
      poly.emplace_back(static_cast<int>(std::lround((p.x + c * a - s * b - scenario.xmin) / kCoverageCell * 16)),
                        static_cast<int>(std::lround((p.y + s * a + c * b - scenario.ymin) / kCoverageCell * 16)));
    cv::fillConvexPoly(r.coverage, poly, cv::Scalar(255), cv::LINE_8, 4);
    if (sample_path) {
      const Pose2& last = r.path.back();
      if (std::hypot(p.x - last.x, p.y - last.y) > 0.01 || std::abs(std::remainder(p.theta - last.theta, 2 * M_PI)) > 0.05)
        r.path.push_back(p);
    }
  }
}

// ---------------------------------------------------------------------------------------

World::World(Scenario scenario) : impl_(std::make_unique<Impl>(std::move(scenario))) {}
long World::odeMessages() { return g_ode_messages.load(); }
World::~World() = default;

void World::step() {
  ensureOde();
  Impl& m = *impl_;
  m.placeActors(true);
  for (auto& r : m.robots) {
    for (int s = 0; s < 2; ++s) {
      dJointSetHingeParam(r.hinge[s], dParamVel, r.enabled[s] ? r.cmd[s] : 0.0);
      dJointSetHingeParam(r.hinge[s], dParamFMax, r.enabled[s] ? r.spec.motor_max_torque : 0.0);
    }
    r.bump = false;
    r.bump_x = r.bump_y = 0;
    r.bump_n = 0;
  }
  dSpaceCollide(m.space, &m, &nearTrampoline);
  if (m.scenario.physics.quick_step) {
    // QuickStep shuffles constraints with ODE's global generator: keep its state per world.
    dRandSetSeed(m.ode_rand);
    dWorldQuickStep(m.world, m.dt);
    m.ode_rand = dRandGetSeed();
  } else {
    dWorldStep(m.world, m.dt);
  }
  dJointGroupEmpty(m.contacts);
  ++m.steps;
  for (auto& r : m.robots)
    for (int s = 0; s < 2; ++s) {
      const double a = dJointGetHingeAngle(r.hinge[s]);
      r.wheel_pos[s] += std::remainder(a - r.last_angle[s], 2 * M_PI);
      r.last_angle[s] = a;
    }
  if (!m.frozen.empty()) m.updateFaults();
  m.checkUpsets();
  if (m.steps % static_cast<uint64_t>(m.tool_every) == 0) {
    m.updateTools();
    m.updateMetrics(m.steps % static_cast<uint64_t>(m.tool_every * 10) == 0);
  }
}

void World::advance(double seconds) {
  const auto n = static_cast<long long>(std::llround(seconds / impl_->dt));
  for (long long i = 0; i < n; ++i) step();
}

double World::time() const { return static_cast<double>(impl_->steps) * impl_->dt; }
uint64_t World::steps() const { return impl_->steps; }
double World::stepSize() const { return impl_->dt; }
const Scenario& World::scenario() const { return impl_->scenario; }
int World::robotCount() const { return static_cast<int>(impl_->robots.size()); }

int World::robotIndex(std::string_view name) const {
  for (size_t i = 0; i < impl_->robots.size(); ++i)
    if (impl_->robots[i].spec.name == name) return static_cast<int>(i);
  throw std::out_of_range("no robot named '" + std::string(name) + "' in scenario '" + impl_->scenario.name + "'");
}

const std::string& World::robotName(int robot) const { return impl_->robot(robot).spec.name; }
RobotKind World::robotKind(int robot) const { return impl_->robot(robot).spec.kind; }
const RobotSpec& World::robotSpec(int robot) const { return impl_->robot(robot).spec; }

void World::setWheelCommand(int robot, double left, double right) {
  auto& r = impl_->robot(robot);
  if (!std::isfinite(left) || !std::isfinite(right)) throw std::invalid_argument("wheel command must be finite");
  r.cmd[0] = left, r.cmd[1] = right;
}

void World::setWheelEnabled(int robot, bool left, bool right) {
  auto& r = impl_->robot(robot);
  r.enabled[0] = left, r.enabled[1] = right;
}

void World::setTool(int robot, bool on) {
  auto& r = impl_->robot(robot);
  if (r.tool_on && !on && r.spec.brush) dumpTool(robot);  // a lifted brush leaves its load behind
  r.tool_on = on;
}

int World::dumpTool(int robot) {
  auto& r = impl_->robot(robot);
  if (!r.spec.brush) return 0;
  return impl_->litter->dump(robot, impl_->pose(robot), *r.spec.brush, time(), *impl_->plan);
}

bool World::toolOn(int robot) const { return impl_->robot(robot).tool_on; }

int World::toolLoad(int robot) const {
  const auto& r = impl_->robot(robot);
  return r.spec.brush ? impl_->litter->inBrush(robot) : r.vacuumed;
}

WheelReading World::wheel(int robot, Side side) const {
  const auto& r = impl_->robot(robot);
  const int s = static_cast<int>(side);
  return {r.wheel_pos[s], dJointGetHingeAngleRate(r.hinge[s])};
}

const MarkerGeometry* World::marker(int robot) const {
  const auto& r = impl_->robot(robot);
  return r.spec.marker ? &*r.spec.marker : nullptr;
}

Truth World::truth() const {
  const Impl& m = *impl_;
  Truth t;
  t.t = time();
  for (int i = 0; i < robotCount(); ++i) {
    const RobotRt& r = m.robots[static_cast<size_t>(i)];
    RobotTruth rt;
    rt.name = r.spec.name;
    rt.kind = r.spec.kind;
    rt.pose = m.pose(i);
    const dReal* v = dBodyGetLinearVel(r.chassis);
    const dReal* w = dBodyGetAngularVel(r.chassis);
    rt.speed_m_s = v[0] * std::cos(rt.pose.theta) + v[1] * std::sin(rt.pose.theta);
    rt.turn_rate_rad_s = w[2];
    rt.tool_on = r.tool_on;
    rt.tool_load = toolLoad(i);
    t.robots.push_back(rt);
  }
  for (size_t i = 0; i < m.people.size(); ++i)
    t.people.push_back({m.scenario.people[i].name, m.personNow(i).pose, m.people[i].gave_way_s});
  for (size_t i = 0; i < m.doors.size(); ++i)
    t.doors.push_back({m.scenario.doors[i].name, m.doors[i].open, m.doors[i].gave_way_s});
  t.brightness = brightnessAt(m.scenario.lighting, t.t);
  return t;
}

const std::vector<Particle>& World::litter() const { return impl_->litter->particles(); }
const std::vector<Pile>& World::piles() const { return impl_->litter->piles(); }

Metrics World::metrics() const {
  Metrics out;
  out.t = time();
  out.litter = impl_->litter->counts();
  const double cell2 = Impl::kCoverageCell * Impl::kCoverageCell;
  for (const auto& r : impl_->robots)
    out.robots.push_back({r.spec.name, r.distance, r.collisions, cv::countNonZero(r.coverage) * cell2, r.upsets, r.max_speed});
  return out;
}

void World::Impl::checkUpsets() {
  for (int i = 0; i < static_cast<int>(robots.size()); ++i) {
    RobotRt& r = robots[static_cast<size_t>(i)];
    const dReal* v = dBodyGetLinearVel(r.chassis);
    const double speed = std::hypot(v[0], v[1]);
    const double tilt = std::acos(std::clamp(static_cast<double>(dBodyGetRotation(r.chassis)[10]), -1.0, 1.0));
    r.max_speed = std::max(r.max_speed, speed);
    const bool thrown = speed > kThrownSpeed, tipped = tilt > kTippedTilt;
    if ((thrown || tipped) && !r.upset) {
      ++r.upsets;
      upset_events.push_back({static_cast<double>(steps) * dt, r.spec.name, thrown ? "thrown" : "tipped", pose(i), speed, tilt});
    }
    // Over only once it is back on its wheels and slow again.
    r.upset = thrown || tipped || (r.upset && (speed > kThrownSpeed / 2 || tilt > kTippedTilt / 2));
  }
}

const std::vector<UpsetEvent>& World::upsets() const { return impl_->upset_events; }
const std::vector<CollisionEvent>& World::collisions() const { return impl_->collision_events; }

std::string World::Impl::describe(const GeomTag& t) const {
  switch (t.kind) {
    case GeomTag::Static: {
      const auto& boxes = plan->boxes();
      const auto i = static_cast<size_t>(t.obstacle);
      if (i < boxes.size()) return obstacleLabel(boxes[i].kind, boxes[i].where);
      const auto& cy = plan->cylinders().at(i - boxes.size());
      return obstacleLabel(cy.kind, cy.where);
    }
    case GeomTag::Door:
      return "door " + scenario.doors.at(static_cast<size_t>(t.actor)).name;
    case GeomTag::Person:
      return "person " + scenario.people.at(static_cast<size_t>(t.actor)).name;
    case GeomTag::Chassis:
    case GeomTag::Wheel:
    case GeomTag::Tyre:
    case GeomTag::Caster:
    case GeomTag::Bumper:
      return "robot " + robots.at(static_cast<size_t>(t.robot)).spec.name;
    case GeomTag::Floor:
    case GeomTag::Cable:
      break;
  }
  return "floor";
}

const std::vector<Pose2>& World::path(int robot) const { return impl_->robot(robot).path; }
const FloorPlan& World::floorPlan() const { return *impl_->plan; }

void World::writeMap(const std::string& png_path, double px_per_m) const {
  const cv::Mat img = renderMap(px_per_m);
  if (!cv::imwrite(png_path, img)) throw std::runtime_error("cannot write map PNG '" + png_path + "'");
}

uint64_t World::stateHash() const {
  uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  };
  auto body = [&](dBodyID b) {
    mix(dBodyGetPosition(b), 3 * sizeof(dReal));
    mix(dBodyGetQuaternion(b), 4 * sizeof(dReal));
    mix(dBodyGetLinearVel(b), 3 * sizeof(dReal));
    mix(dBodyGetAngularVel(b), 3 * sizeof(dReal));
  };
  const Impl& m = *impl_;
  mix(&m.steps, sizeof m.steps);
  for (const auto& r : m.robots) {
    body(r.chassis);
    body(r.wheel[0]);
    body(r.wheel[1]);
    mix(r.wheel_pos, sizeof r.wheel_pos);
    mix(&r.collisions, sizeof r.collisions);
    mix(&r.vacuumed, sizeof r.vacuumed);
  }
  for (const auto& a : m.people) body(a.body);
  for (const auto& a : m.doors) body(a.body);
  for (const auto& q : m.litter->particles()) {
    mix(&q.x, sizeof q.x);
    mix(&q.y, sizeof q.y);
    mix(&q.state, sizeof q.state);
    mix(&q.pile, sizeof q.pile);
  }
  return h;
}

}  // namespace cleaning::sim
