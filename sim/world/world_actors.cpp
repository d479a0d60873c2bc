// People and doors in ODE: kinematic bodies placed by their schedules each step, held
// back while a robot is in the way (give_way.hpp says why).
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/world/give_way.hpp"
#include "sim/world/world_impl.hpp"

namespace cleaning::sim {

namespace {
void setYaw(dBodyID b, double yaw) {
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, yaw);
  dBodySetRotation(b, R);
}

void place(dBodyID b, const ActorState& st, double z) {
  dBodySetPosition(b, st.pose.x, st.pose.y, z);
  setYaw(b, st.pose.theta);
  dBodySetLinearVel(b, st.vx, st.vy, 0);
  dBodySetAngularVel(b, 0, 0, st.omega);
}

// The leaf's hinge and free end at opening f.
std::pair<Vec2, Vec2> leaf(const DoorSpec& d, double f) {
  const double a = d.closed_heading + d.swing * f;
  return {d.hinge, {d.hinge.x + std::cos(a) * d.width, d.hinge.y + std::sin(a) * d.width}};
}
}  // namespace

void World::Impl::buildActors() {
  for (const auto& p : scenario.people) {
    const int index = static_cast<int>(people.size());
    Actor a;
    a.body = dBodyCreate(world);
    dBodySetKinematic(a.body);
    a.geom = dCreateCylinder(space, p.radius, p.height);
    dGeomSetBody(a.geom, a.body);
    dGeomSetData(a.geom, tag({GeomTag::Person, -1, -1, index}));
    dGeomSetCategoryBits(a.geom, kCatActor);
    dGeomSetCollideBits(a.geom, kCatRobot);
    people.push_back(a);
  }
  for (const auto& d : scenario.doors) {
    const int index = static_cast<int>(doors.size());
    Actor a;
    a.body = dBodyCreate(world);
    dBodySetKinematic(a.body);
    a.geom = dCreateBox(space, d.width, d.thickness, d.height);
    dGeomSetBody(a.geom, a.body);
    dGeomSetData(a.geom, tag({GeomTag::Door, -1, -1, index}));
    dGeomSetCategoryBits(a.geom, kCatActor);
    dGeomSetCollideBits(a.geom, kCatRobot);
    a.open = doorOpenAt(d, 0.0);
    doors.push_back(a);
  }
}

ActorState World::Impl::personNow(size_t i) const {
  return personAt(scenario.people[i], static_cast<double>(people[i].walked) * dt);
}

ActorState World::Impl::doorNow(size_t i) const { return doorLeafFor(scenario.doors[i], doors[i].open, doors[i].open, dt); }

void World::Impl::placeActors(bool advance) {
  std::vector<Footprint> robot_at;
  for (int i = 0; i < static_cast<int>(robots.size()); ++i)
    robot_at.push_back(footprintOf(robots[static_cast<size_t>(i)].spec, pose(i)));
  for (size_t i = 0; i < people.size(); ++i) {
    const PersonSpec& p = scenario.people[i];
    Actor& a = people[i];
    ActorState st = personNow(i);  // the body moves at st's velocity during the step
    if (advance && !scenario.physics.give_way) {
      ++a.walked;
    } else if (advance) {
      const ActorState next = personAt(p, static_cast<double>(a.walked + 1) * dt);
      bool wait = false, clear = true;
      for (const auto& f : robot_at) {
        const double now = distanceTo(f, {st.pose.x, st.pose.y}), then = distanceTo(f, {next.pose.x, next.pose.y});
        wait = wait || refused(now, then, p.radius);
        clear = clear && std::min(now, then) > p.radius + kGiveWayMargin;
      }
      bool stand = false;
      if (a.around) {
        a.around = !clear;
      } else if (wait) {
        a.waiting_s += dt;
        a.around = a.waiting_s >= kPatience;
        stand = !a.around;
      }
      if (!wait || a.around) a.waiting_s = 0;
      if (stand) {
        st.vx = st.vy = 0;
        a.gave_way_s += dt;
      } else {
        ++a.walked;
      }
    }
    place(a.body, st, p.height / 2);
  }
  for (size_t i = 0; i < doors.size(); ++i) {
    const DoorSpec& d = scenario.doors[i];
    Actor& a = doors[i];
    double next = a.open;
    if (advance) {
      // Towards where the schedule has it, at the swing rate (a held door catches up).
      const double target = doorOpenAt(d, static_cast<double>(steps + 1) * dt), most = dt / d.swing_time_s;
      next = std::abs(target - a.open) <= most * (1 + 1e-9) ? target : a.open + (target > a.open ? most : -most);
      if (next != a.open && scenario.physics.give_way) {
        const auto [h0, e0] = leaf(d, a.open);
        const auto [h1, e1] = leaf(d, next);
        bool wait = false;
        for (const auto& f : robot_at) wait = wait || refused(distanceTo(f, h0, e0), distanceTo(f, h1, e1), d.thickness / 2);
        if (wait) {
          next = a.open;
          a.gave_way_s += dt;
        }
      }
    }
    place(a.body, doorLeafFor(d, a.open, next, dt), d.height / 2);
    a.open = next;
  }
}

}  // namespace cleaning::sim
