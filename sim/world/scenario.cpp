#include "sim/world/scenario.hpp"

#include <cmath>
#include <set>

#include "sim/world/yaml_reader.hpp"

namespace cleaning::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kBig = 1e6;

Vec2 vec2(const YamlValue& v) {
  const auto n = v.numbers(2);
  return {n[0], n[1]};
}

Vec2 size2(const YamlValue& v) {
  const Vec2 s = vec2(v);
  if (s.x <= 0 || s.y <= 0) v.fail("sizes must be positive");
  return s;
}

std::vector<Vec2> points(const YamlValue& v, size_t min_count) {
  std::vector<Vec2> out;
  for (const auto& p : v.items()) out.push_back(vec2(p));
  if (out.size() < min_count) v.fail("expected at least " + std::to_string(min_count) + " points");
  return out;
}

BoxSpec box(const YamlValue& v, const std::string& kind, double default_height, int shade) {
  v.allowOnly({"center", "size", "heading_deg", "height", "cables"});
  BoxSpec b;
  b.kind = kind;
  b.center = vec2(v.at("center"));
  b.size = size2(v.at("size"));
  b.heading = v.number("heading_deg", 0, -360, 360) * kDeg;
  b.height = v.number("height", default_height, 0.005, 5);
  b.shade = shade;
  b.where = v.at("center").where();
  return b;
}

CableSpec cable(const YamlValue& v) {
  CableSpec c;
  if (v.isSequence()) {
    c.points = points(v, 2);
    return c;
  }
  v.allowOnly({"points", "width", "height"});
  c.points = points(v.at("points"), 2);
  c.width = v.number("width", c.width, 0.002, 0.1);
  c.height = v.number("height", c.height, 0.002, 0.05);
  return c;
}

WhiskerSpec whisker(const YamlValue& v) {
  v.allowOnly({"name", "mount", "angle_deg", "length", "height"});
  WhiskerSpec w;
  w.name = v.at("name").text();
  w.mount = vec2(v.at("mount"));
  w.angle = v.number("angle_deg", 0, -360, 360) * kDeg;
  w.length = v.number("length", w.length, 0.01, 1.0);
  w.height = v.number("height", w.height, 0.0, 1.0);
  return w;
}

void parseSonar(const YamlValue& v, SonarSpec& s) {
  v.allowOnly({"angles_deg", "count", "ring_radius", "height", "max_range", "min_range", "beam_width_deg",
               "noise_sd", "rays_per_beam"});
  if (v.has("angles_deg") && v.has("count")) v.at("count").fail("give either count or angles_deg");
  if (v.has("angles_deg")) {
    s.angles.clear();
    for (const auto& a : v.at("angles_deg").items()) s.angles.push_back(a.number(-360, 360) * kDeg);
  }
  if (v.has("count")) {
    const int n = v.at("count").integer(0, 64);
    s.angles.clear();
    for (int i = 0; i < n; ++i) s.angles.push_back(2 * M_PI * i / n);
  }
  s.ring_radius = v.number("ring_radius", s.ring_radius, 0, 1);
  s.height = v.number("height", s.height, 0.01, 2);
  s.max_range = v.number("max_range", s.max_range, 0.1, 20);
  s.min_range = v.number("min_range", s.min_range, 0, s.max_range);
  s.beam_width = v.number("beam_width_deg", s.beam_width / kDeg, 0, 90) * kDeg;
  s.noise_sd = v.number("noise_sd", s.noise_sd, 0, 1);
  s.rays_per_beam = v.integer("rays_per_beam", s.rays_per_beam, 1, 15);
}

void parseCamera(const YamlValue& v, CameraModel& c) {
  v.allowOnly({"width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "forward_m", "height_m", "tilt_deg", "fps",
               "vignetting", "noise_sd"});
  const int w = v.integer("width", c.width, 16, 4096), h = v.integer("height", c.height, 16, 4096);
  if (w != c.width || h != c.height) {  // keep the field of view when only the size changes
    const double sx = double(w) / c.width, sy = double(h) / c.height;
    c.fx *= sx, c.fy *= sy;
    c.cx = (w - 1) / 2.0, c.cy = (h - 1) / 2.0;
    c.width = w, c.height = h;
  }
  c.fx = v.number("fx", c.fx, 1, 1e5);
  c.fy = v.number("fy", c.fy, 1, 1e5);
  c.cx = v.number("cx", c.cx, 0, w);
  c.cy = v.number("cy", c.cy, 0, h);
  c.k1 = v.number("k1", c.k1, -1, 1);
  c.k2 = v.number("k2", c.k2, -1, 1);
  c.forward_m = v.number("forward_m", c.forward_m, -1, 1);
  c.height_m = v.number("height_m", c.height_m, 0.05, 3);
  c.tilt_rad = v.number("tilt_deg", c.tilt_rad / kDeg, -10, 89) * kDeg;
  c.fps = v.number("fps", c.fps, 0.1, 1000);
  c.vignetting = v.number("vignetting", c.vignetting, 0, 0.95);
  c.noise_sd = v.number("noise_sd", c.noise_sd, 0, 50);
}

RobotSpec robot(const YamlValue& v) {
  v.allowOnly({"name", "kind", "pose", "mass", "length", "width", "body_height", "ground_clearance", "wheel_radius",
               "wheel_width", "track", "wheel_radius_mismatch", "motor_max_torque", "whiskers", "sonar", "bumper", "brush", "vacuum",
               "camera", "marker"});
  const std::string kind = v.at("kind").text();
  RobotKind k = RobotKind::Flo;
  if (kind == "flo") {
    k = RobotKind::Flo;
  } else if (kind == "joh") {
    k = RobotKind::Joh;
  } else {
    v.at("kind").fail("expected 'flo' or 'joh', got '" + kind + "'");
  }
  RobotSpec r = defaultRobot(k);
  r.name = v.at("name").text();
  if (r.name.empty()) v.at("name").fail("must not be empty");
  const auto p = v.at("pose").numbers(3);
  r.pose = {p[0], p[1], p[2] * kDeg};
  r.where = v.at("pose").where();
  r.mass = v.number("mass", r.mass, 0.5, 200);
  r.length = v.number("length", r.length, 0.1, 1.5);
  r.width = v.number("width", r.width, 0.1, 1.5);
  r.body_height = v.number("body_height", r.body_height, 0.05, 2);
  r.ground_clearance = v.number("ground_clearance", r.ground_clearance, 0.0, 0.2);
  r.wheel_radius = v.number("wheel_radius", r.wheel_radius, 0.01, 0.3);
  r.track = v.number("track", r.track, 0.05, 1.5);
  r.wheel_width = v.number("wheel_width", r.wheel_width, 0.005, 0.2);
  if (r.wheel_width >= r.track) v.at("wheel_width").fail("must be below the track (the wheels would overlap)");
  r.wheel_radius_mismatch = v.number("wheel_radius_mismatch", r.wheel_radius_mismatch, -0.2, 0.2);
  r.motor_max_torque = v.number("motor_max_torque", r.motor_max_torque, 0.01, 100);
  if (r.ground_clearance >= 2 * r.wheel_radius) v.at("ground_clearance").fail("must be below the wheel diameter");
  if (v.has("whiskers")) {
    r.whiskers.clear();
    for (const auto& w : v.at("whiskers").items()) r.whiskers.push_back(whisker(w));
  }
  if (v.has("sonar")) parseSonar(v.at("sonar"), r.sonar);
  r.has_bumper = v.boolean("bumper", r.has_bumper);
  if (v.has("brush")) {
    const auto b = v.at("brush");
    b.allowOnly({"center", "size", "capacity", "pile_radius"});
    if (!r.brush) r.brush = BrushSpec{};
    if (b.has("center")) r.brush->center = vec2(b.at("center"));
    if (b.has("size")) r.brush->size = size2(b.at("size"));
    r.brush->capacity = b.integer("capacity", r.brush->capacity, 0, 100000);
    r.brush->pile_radius = b.number("pile_radius", r.brush->pile_radius, 0.005, 1);
  }
  if (v.has("vacuum")) {
    const auto b = v.at("vacuum");
    b.allowOnly({"center", "radius", "wall_margin"});
    if (!r.vacuum) r.vacuum = VacuumSpec{};
    if (b.has("center")) r.vacuum->center = vec2(b.at("center"));
    r.vacuum->radius = b.number("radius", r.vacuum->radius, 0.005, 1);
    r.vacuum->wall_margin = b.number("wall_margin", r.vacuum->wall_margin, 0, 2);
  }
  if (v.has("camera")) {
    if (!r.camera) r.camera = CameraModel{};
    parseCamera(v.at("camera"), *r.camera);
  }
  if (v.has("marker")) {
    const auto m = v.at("marker");
    m.allowOnly({"length", "width"});
    if (!r.marker) r.marker = MarkerGeometry{};
    r.marker->length_m = m.number("length", r.marker->length_m, 0.05, r.length);
    r.marker->width_m = m.number("width", r.marker->width_m, 0.05, r.width);
  }
  if (r.marker) r.marker->height_m = r.ground_clearance + r.body_height;
  return r;
}

DoorSpec door(const YamlValue& v) {
  v.allowOnly({"name", "hinge", "closed_heading_deg", "width", "thickness", "height", "swing_deg", "swing_time_s",
               "initially_open", "schedule", "period_s"});
  DoorSpec d;
  d.name = v.at("name").text();
  d.hinge = vec2(v.at("hinge"));
  d.closed_heading = v.number("closed_heading_deg", 0, -360, 360) * kDeg;
  d.width = v.number("width", d.width, 0.2, 3);
  d.thickness = v.number("thickness", d.thickness, 0.01, 0.3);
  d.height = v.number("height", d.height, 0.5, 4);
  d.swing = v.number("swing_deg", d.swing / kDeg, -180, 180) * kDeg;
  d.swing_time_s = v.number("swing_time_s", d.swing_time_s, 0.1, 60);
  d.initially_open = v.boolean("initially_open", false);
  d.period_s = v.number("period_s", 0, 0, kBig);
  if (v.has("schedule")) {
    double last = -1;
    for (const auto& e : v.at("schedule").items()) {
      e.allowOnly({"t", "open"});
      const double t = e.at("t").number(0, kBig);
      if (t <= last) e.at("t").fail("schedule times must increase");
      if (d.period_s > 0 && t >= d.period_s) e.at("t").fail("schedule time must be below period_s");
      last = t;
      d.schedule.push_back({t, e.at("open").boolean()});
    }
  }
  return d;
}

PersonSpec person(const YamlValue& v) {
  v.allowOnly({"name", "path", "speed", "radius", "height", "pause_s", "start_delay_s", "loop"});
  PersonSpec p;
  p.name = v.at("name").text();
  p.path = points(v.at("path"), 2);
  p.speed = v.number("speed", p.speed, 0.05, 3);
  p.radius = v.number("radius", p.radius, 0.05, 0.6);
  p.height = v.number("height", p.height, 0.5, 2.5);
  p.pause_s = v.number("pause_s", 0, 0, 3600);
  p.start_delay_s = v.number("start_delay_s", 0, 0, kBig);
  p.loop = v.boolean("loop", true);
  return p;
}

Scenario parse(const YamlValue& root) {
  root.allowOnly({"name", "seed", "floor", "physics", "walls", "doors", "desks", "chairs", "cabinets", "equipment",
                  "books", "poles", "cables", "people", "lighting", "litter", "robots", "faults"});
  Scenario s;
  s.name = root.text("name", "unnamed");
  s.seed = root.has("seed") ? root.at("seed").unsignedInteger() : 1;
  {
    const auto f = root.at("floor").numbers(4);
    s.xmin = f[0], s.ymin = f[1], s.xmax = f[2], s.ymax = f[3];
    if (s.xmax - s.xmin < 1 || s.ymax - s.ymin < 1) root.at("floor").fail("the floor must be at least 1 m by 1 m");
    if (s.xmax - s.xmin > 60 || s.ymax - s.ymin > 60) root.at("floor").fail("the floor must be at most 60 m by 60 m");
  }
  if (root.has("physics")) {
    const auto p = root.at("physics");
    p.allowOnly({"step_s", "solver", "iterations", "wheel_friction", "wheel_slip", "body_friction", "tool_period_s",
                 "max_correcting_vel_m_s", "give_way", "wheels_touch_obstacles"});
    s.physics.step_s = p.number("step_s", s.physics.step_s, 1e-4, 0.01);
    const std::string solver = p.text("solver", s.physics.quick_step ? "quick" : "exact");
    if (solver != "quick" && solver != "exact") p.at("solver").fail("expected 'quick' or 'exact'");
    s.physics.quick_step = solver == "quick";
    s.physics.iterations = p.integer("iterations", s.physics.iterations, 1, 500);
    s.physics.wheel_friction = p.number("wheel_friction", s.physics.wheel_friction, 0, 5);
    s.physics.wheel_slip = p.number("wheel_slip", s.physics.wheel_slip, 0, 1);
    s.physics.body_friction = p.number("body_friction", s.physics.body_friction, 0, 5);
    s.physics.tool_period_s = p.number("tool_period_s", s.physics.tool_period_s, s.physics.step_s, 0.1);
    s.physics.max_correcting_vel = p.number("max_correcting_vel_m_s", s.physics.max_correcting_vel, 0, 1000);
    s.physics.give_way = p.boolean("give_way", s.physics.give_way);
    s.physics.wheels_touch_obstacles = p.boolean("wheels_touch_obstacles", s.physics.wheels_touch_obstacles);
  }
  if (root.has("walls"))
    for (const auto& w : root.at("walls").items()) {
      w.allowOnly({"from", "to", "thickness", "height"});
      WallSpec ws;
      ws.from = vec2(w.at("from"));
      ws.to = vec2(w.at("to"));
      if (std::hypot(ws.to.x - ws.from.x, ws.to.y - ws.from.y) < 0.01) w.fail("a wall must be at least 1 cm long");
      ws.thickness = w.number("thickness", ws.thickness, 0.01, 1);
      ws.height = w.number("height", ws.height, 0.1, 10);
      s.walls.push_back(ws);
    }
  if (root.has("doors"))
    for (const auto& d : root.at("doors").items()) s.doors.push_back(door(d));
  if (root.has("desks"))
    for (const auto& v : root.at("desks").items()) {
      v.allowOnly({"center", "size", "heading_deg", "height", "top_thickness", "leg_radius"});
      DeskSpec d;
      d.center = vec2(v.at("center"));
      if (v.has("size")) d.size = size2(v.at("size"));
      d.heading = v.number("heading_deg", 0, -360, 360) * kDeg;
      d.height = v.number("height", d.height, 0.3, 1.5);
      d.top_thickness = v.number("top_thickness", d.top_thickness, 0.005, 0.2);
      d.leg_radius = v.number("leg_radius", d.leg_radius, 0.005, 0.2);
      d.where = v.at("center").where();
      s.desks.push_back(d);
    }
  if (root.has("chairs"))
    for (const auto& v : root.at("chairs").items()) {
      v.allowOnly({"center", "size", "heading_deg", "seat_height", "back_height", "leg_radius"});
      ChairSpec c;
      c.center = vec2(v.at("center"));
      if (v.has("size")) c.size = size2(v.at("size"));
      c.heading = v.number("heading_deg", 0, -360, 360) * kDeg;
      c.seat_height = v.number("seat_height", c.seat_height, 0.2, 1.0);
      c.back_height = v.number("back_height", c.back_height, c.seat_height, 2.0);
      c.leg_radius = v.number("leg_radius", c.leg_radius, 0.005, 0.1);
      c.where = v.at("center").where();
      s.chairs.push_back(c);
    }
  if (root.has("cabinets"))
    for (const auto& v : root.at("cabinets").items()) s.boxes.push_back(box(v, "cabinet", 1.8, 175));
  if (root.has("books"))
    for (const auto& v : root.at("books").items()) s.boxes.push_back(box(v, "book", 0.04, 60));
  if (root.has("equipment"))
    for (const auto& v : root.at("equipment").items()) {
      s.boxes.push_back(box(v, "equipment", 1.0, 95));
      if (v.has("cables"))
        for (const auto& c : v.at("cables").items()) s.cables.push_back(cable(c));
    }
  if (root.has("cables"))
    for (const auto& c : root.at("cables").items()) s.cables.push_back(cable(c));
  if (root.has("poles"))
    for (const auto& v : root.at("poles").items()) {
      v.allowOnly({"center", "radius", "height"});
      PoleSpec p;
      p.center = vec2(v.at("center"));
      p.radius = v.number("radius", p.radius, 0.005, 1);
      p.height = v.number("height", p.height, 0.1, 10);
      p.where = v.at("center").where();
      s.poles.push_back(p);
    }
  if (root.has("people"))
    for (const auto& v : root.at("people").items()) s.people.push_back(person(v));
  if (root.has("lighting")) {
    const auto l = root.at("lighting");
    l.allowOnly({"keys", "period_s"});
    s.lighting.keys.clear();
    double last = -1;
    for (const auto& k : l.at("keys").items()) {
      const auto tb = k.numbers(2);
      if (tb[0] <= last) k.fail("lighting key times must increase");
      if (tb[1] < 0 || tb[1] > 4) k.fail("brightness must be in [0, 4]");
      last = tb[0];
      s.lighting.keys.push_back({tb[0], tb[1]});
    }
    if (s.lighting.keys.empty()) l.at("keys").fail("needs at least one key");
    s.lighting.period_s = l.number("period_s", 0, 0, kBig);
  }
  if (root.has("litter")) {
    const auto l = root.at("litter");
    l.allowOnly({"seed", "wall_zone", "open_floor", "wall_zone_m", "min_clearance_m", "particle_radius_m", "points"});
    s.litter.where = l.where();
    s.litter.seed = l.has("seed") ? l.at("seed").unsignedInteger() : 0;
    s.litter.wall_zone_count = l.integer("wall_zone", 0, 0, 100000);
    s.litter.open_floor_count = l.integer("open_floor", 0, 0, 100000);
    s.litter.wall_zone_m = l.number("wall_zone_m", s.litter.wall_zone_m, 0.05, 5);
    s.litter.min_clearance_m = l.number("min_clearance_m", s.litter.min_clearance_m, 0, 1);
    s.litter.particle_radius_m = l.number("particle_radius_m", s.litter.particle_radius_m, 0.001, 0.1);
    if (l.has("points"))
      for (const auto& p : l.at("points").items()) {
        s.litter.points.push_back(vec2(p));
        s.litter.point_where.push_back(p.where());
      }
  }
  if (s.litter.seed == 0) s.litter.seed = s.seed;
  std::set<std::string> names;
  for (const auto& r : root.at("robots").items()) {
    s.robots.push_back(robot(r));
    if (!names.insert(s.robots.back().name).second) r.at("name").fail("duplicate robot name '" + s.robots.back().name + "'");
  }
  if (root.has("faults"))
    for (const auto& v : root.at("faults").items()) {
      v.allowOnly({"robot", "whisker", "mode", "at_s", "until_s"});
      FaultSpec f;
      f.where = v.where();
      f.robot = v.at("robot").text();
      f.whisker = v.at("whisker").text();
      f.mode = v.text("mode", "stuck");
      if (f.mode != "stuck") v.at("mode").fail("unknown fault mode '" + f.mode + "' (known: stuck)");
      f.at_s = v.number("at_s", 0, 0, kBig);
      f.until_s = v.number("until_s", kBig, 0, kBig);
      if (f.until_s <= f.at_s) v.at("until_s").fail("must be after at_s");
      const RobotSpec* rs = nullptr;
      for (const auto& r : s.robots)
        if (r.name == f.robot) rs = &r;
      if (!rs) v.at("robot").fail("no robot named '" + f.robot + "'");
      bool found = false;
      for (const auto& w : rs->whiskers) found = found || w.name == f.whisker;
      if (!found) v.at("whisker").fail("robot '" + f.robot + "' has no whisker '" + f.whisker + "'");
      s.faults.push_back(f);
    }
  return s;
}
}  // namespace

RobotSpec defaultRobot(RobotKind kind) {
  RobotSpec r;
  r.kind = kind;
  r.name = kind == RobotKind::Flo ? "flo" : "joh";
  for (int i = 0; i < 8; ++i) r.sonar.angles.push_back(2 * M_PI * i / 8);
  if (kind == RobotKind::Flo) {
    // Two proportional whiskers on the left for wall following, two in front (section 2.1).
    // 3 cm above the floor: they feel books (4 cm) but pass over cables (1.2 cm).
    r.whiskers = {{"left_front", {0.12, 0.18}, M_PI / 2, 0.25, 0.03},
                  {"left_rear", {-0.12, 0.18}, M_PI / 2, 0.25, 0.03},
                  {"front_left", {0.20, 0.10}, 0.0, 0.15, 0.03},
                  {"front_right", {0.20, -0.10}, 0.0, 0.15, 0.03}};
    r.brush = BrushSpec{};
    r.marker = MarkerGeometry{};
    r.marker->height_m = r.ground_clearance + r.body_height;
  } else {
    r.has_bumper = true;
    r.vacuum = VacuumSpec{};
    r.camera = CameraModel{};
  }
  return r;
}

Scenario loadScenario(const std::string& path) {
  Scenario s = parse(loadYamlFile(path));
  s.source = path;
  return s;
}

Scenario parseScenario(const std::string& yaml_text, const std::string& name) {
  Scenario s = parse(loadYamlString(yaml_text, name));
  s.source = name;
  return s;
}

}  // namespace cleaning::sim
