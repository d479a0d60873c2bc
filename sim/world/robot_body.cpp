// Builds one Yamabico-sized differential-drive robot in ODE: a box chassis on two
// motor-driven wheels (hinges with velocity motors, each with its tyre's outline) and two
// frictionless casters, plus Joh's bumper. Wheel radii differ by the configured mismatch
// so that odometry computed with the nominal radius drifts, as on the real robots.
#include <cmath>

#include "sim/world/world_impl.hpp"

namespace cleaning::sim {

namespace {
constexpr double kWheelMass = 0.5;
constexpr double kCasterRadius = 0.025;
constexpr unsigned long kRobotCollides = kCatFloor | kCatStatic | kCatActor | kCatRobot | kCatCable;

void robotBits(dGeomID g) {
  dGeomSetCategoryBits(g, kCatRobot);
  dGeomSetCollideBits(g, kRobotCollides);
}
}  // namespace

void World::Impl::buildRobot(const RobotSpec& spec, int index) {
  RobotRt r;
  r.spec = spec;
  const double c = std::cos(spec.pose.theta), s = std::sin(spec.pose.theta);
  auto world_xy = [&](double a, double b) { return std::pair{spec.pose.x + c * a - s * b, spec.pose.y + s * a + c * b}; };
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, spec.pose.theta);

  const double zc = spec.ground_clearance + spec.body_height / 2;
  r.chassis = dBodyCreate(world);
  dMass m;
  dMassSetBoxTotal(&m, std::max(0.5, spec.mass - 2 * kWheelMass), spec.length, spec.width, spec.body_height);
  dBodySetMass(r.chassis, &m);
  dBodySetPosition(r.chassis, spec.pose.x, spec.pose.y, zc);
  dBodySetRotation(r.chassis, R);
  r.chassis_geom = dCreateBox(space, spec.length, spec.width, spec.body_height);
  dGeomSetBody(r.chassis_geom, r.chassis);
  dGeomSetData(r.chassis_geom, tag({GeomTag::Chassis, index}));
  robotBits(r.chassis_geom);

  for (int i = 0; i < 2; ++i) {  // casters, front and rear, on the chassis body
    const double x = (i == 0 ? 1 : -1) * (spec.length / 2 - 0.05);
    r.caster_geom[i] = dCreateSphere(space, kCasterRadius);
    dGeomSetBody(r.caster_geom[i], r.chassis);
    dGeomSetOffsetPosition(r.caster_geom[i], x, 0, kCasterRadius - zc);
    dGeomSetData(r.caster_geom[i], tag({GeomTag::Caster, index}));
    robotBits(r.caster_geom[i]);
  }
  if (spec.has_bumper) {  // a low bar across the front, below cables' reach of nothing
    const double h = 0.10, z = 0.025 + h / 2;
    r.bumper_geom = dCreateBox(space, 0.03, spec.width, h);
    dGeomSetBody(r.bumper_geom, r.chassis);
    dGeomSetOffsetPosition(r.bumper_geom, spec.length / 2 + 0.015, 0, z - zc);
    dGeomSetData(r.bumper_geom, tag({GeomTag::Bumper, index}));
    robotBits(r.bumper_geom);
  }

  for (int side = 0; side < 2; ++side) {
    // Left (+y) wheel is larger by half the mismatch, right smaller.
    const double radius = spec.wheel_radius * (1.0 + (side == 0 ? 0.5 : -0.5) * spec.wheel_radius_mismatch);
    r.wheel_radius[side] = radius;
    const double y = (side == 0 ? 1 : -1) * spec.track / 2;
    const auto [wx, wy] = world_xy(0, y);
    r.wheel[side] = dBodyCreate(world);
    dMass wm;
    dMassSetSphereTotal(&wm, kWheelMass, radius);
    dBodySetMass(r.wheel[side], &wm);
    dBodySetPosition(r.wheel[side], wx, wy, radius);
    dBodySetRotation(r.wheel[side], R);
    r.wheel_geom[side] = dCreateSphere(space, radius);
    dGeomSetBody(r.wheel_geom[side], r.wheel[side]);
    dGeomSetData(r.wheel_geom[side], tag({GeomTag::Wheel, index, side}));
    robotBits(r.wheel_geom[side]);
    if (scenario.physics.wheels_touch_obstacles) {
      // A sphere stands out r beyond the axle at each side, wider than any wheel: what stands
      // on the floor meets the tyre's outline instead, a box on the chassis (exact in plan
      // view for upright legs and walls), while the sphere rolls on the floor and cables.
      r.tyre_geom[side] = dCreateBox(space, 2 * radius, spec.wheel_width, 2 * radius);
      dGeomSetBody(r.tyre_geom[side], r.chassis);
      dGeomSetOffsetPosition(r.tyre_geom[side], 0, y, radius - zc);
      dGeomSetData(r.tyre_geom[side], tag({GeomTag::Tyre, index, side}));
      robotBits(r.tyre_geom[side]);
    }
    r.hinge[side] = dJointCreateHinge(world, nullptr);
    // body1 = wheel, body2 = chassis: the angle rate is the wheel's spin relative to the
    // body, positive about +y (left) which rolls the robot forward.
    dJointAttach(r.hinge[side], r.wheel[side], r.chassis);
    dJointSetHingeAnchor(r.hinge[side], wx, wy, radius);
    dJointSetHingeAxis(r.hinge[side], -s, c, 0);
    dJointSetHingeParam(r.hinge[side], dParamFMax, spec.motor_max_torque);
    dJointSetHingeParam(r.hinge[side], dParamVel, 0);
  }
  robots.push_back(std::move(r));
}

}  // namespace cleaning::sim
