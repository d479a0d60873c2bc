#include "sim/app/bridge.hpp"

#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "cleaning/bump_t.hpp"
#include "cleaning/camera_model_t.hpp"
#include "cleaning/drive_command_t.hpp"
#include "cleaning/drive_state_t.hpp"
#include "cleaning/flo_landmark_t.hpp"
#include "cleaning/image_t.hpp"
#include "cleaning/map_request_t.hpp"
#include "cleaning/sim_litter_t.hpp"
#include "cleaning/sim_metrics_t.hpp"
#include "cleaning/sim_truth_t.hpp"
#include "cleaning/sonar_t.hpp"
#include "cleaning/whiskers_t.hpp"
#include "sim/world/floor_plan.hpp"

namespace sim_app {

using cleaning::sim::Side;

std::string Bridge::upper(const std::string& s) {
  std::string u = s;
  for (auto& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

Bridge::Bridge(pal::Unit& unit, cleaning::sim::World& world, Rates rates) : unit_(unit), world_(world), rates_(rates) {
  for (int r = 0; r < world_.robotCount(); ++r) {
    names_.push_back(world_.robotName(r));
    upper_.push_back(upper(world_.robotName(r)));
    unit_.lcm().subscribe<cleaning::drive_command_t>("DRIVE_CMD_" + upper_[r],
        [this, r](const cleaning::drive_command_t& c, const std::string& ch, int64_t) {
          if (c.robot != names_[r]) {
            spdlog::warn("{}: command for robot '{}' on {}'s channel; ignored", ch, c.robot, names_[r]);
            return;
          }
          for (double v : c.wheel_vel)
            if (!std::isfinite(v)) {
              spdlog::warn("{}: non-finite wheel velocity; ignored", ch);
              return;
            }
          ++commands_;
          last_command_t_[static_cast<size_t>(r)] = world_.time();
          if (drive_stopped_[static_cast<size_t>(r)]) {
            drive_stopped_[static_cast<size_t>(r)] = false;
            spdlog::info("{}: {}'s drives are back", ch, names_[r]);
          }
          world_.setWheelEnabled(r, c.wheel_enabled[0], c.wheel_enabled[1]);
          world_.setWheelCommand(r, c.wheel_vel[0], c.wheel_vel[1]);
          if (world_.toolOn(r) != c.tool_on) world_.setTool(r, c.tool_on);
          if (c.tool_action == 1) {
            const int n = world_.dumpTool(r);
            spdlog::info("{} dumped a pile of {} particles", names_[r], n);
          }
        }, 100);
  }
  last_command_t_.assign(static_cast<size_t>(world_.robotCount()), -1.0);
  drive_stopped_.assign(static_cast<size_t>(world_.robotCount()), false);
  for (int r = 0; r < world_.robotCount(); ++r)
    if (world_.robotKind(r) == cleaning::sim::RobotKind::Flo && !flo_meter_) {
      flo_meter_ = std::make_unique<cleaning::sim::FloMeter>(world_, r);
      unit_.lcm().subscribe<cleaning::flo_landmark_t>("LANDMARK_" + upper_[r],
          [this](const cleaning::flo_landmark_t& m, const std::string& ch, int64_t) {
            if (!std::isfinite(m.rel_x) || !std::isfinite(m.rel_y)) {
              spdlog::warn("{}: non-finite landmark position; ignored", ch);
              return;
            }
            const bool real = flo_meter_->report(world_, m.kind, m.rel_x, m.rel_y);
            spdlog::debug("{}: t={:.2f} {} ({}) {}", ch, world_.time(), m.kind, m.seq, real ? "real" : "NOT REAL");
          }, 100);
    }
  unit_.lcm().subscribe<cleaning::map_request_t>("SIM_MAP_REQUEST",
      [this](const cleaning::map_request_t& m, const std::string&, int64_t) {
        try {
          world_.writeMap(m.path);
          spdlog::info("map written to {}", m.path);
        } catch (const std::exception& e) {
          spdlog::error("SIM_MAP_REQUEST {}: {}", m.path, e.what());
        }
      });
}

bool Bridge::due(double hz, int64_t sim_utime, int64_t tick_us) const {
  // Due when a multiple of the period falls in (t - tick, t]: exact rates on any tick.
  if (hz <= 0) return false;
  const double period = 1e6 / hz;
  return std::floor(static_cast<double>(sim_utime) / period) != std::floor(static_cast<double>(sim_utime - tick_us) / period) ||
         sim_utime == 0;
}

void Bridge::publish_drive_state(int r, int64_t utime) {
  cleaning::drive_state_t s;
  s.utime = utime;
  s.robot = names_[r];
  for (int i = 0; i < 2; ++i) {
    const auto w = world_.wheel(r, static_cast<Side>(i));
    s.wheel_pos[i] = w.position_rad;
    s.wheel_vel[i] = w.velocity_rad_s;
  }
  s.tool_on = world_.toolOn(r);
  s.tool_load = world_.toolLoad(r);
  unit_.lcm().publish("DRIVE_STATE_" + upper_[r], s);
}

void Bridge::publish_sensors(int r, int64_t t, int64_t dt) {
  const std::string& U = upper_[r];
  if (due(rates_.whiskers_hz, t, dt)) {
    const auto ws = world_.whiskers(r);
    if (!ws.empty()) {
      cleaning::whiskers_t m;
      m.utime = t;
      m.robot = names_[r];
      m.n = static_cast<int8_t>(ws.size());
      for (const auto& w : ws) {
        m.names.push_back(w.name);
        m.deflection.push_back(static_cast<float>(w.deflection));
        m.distance_m.push_back(static_cast<float>(w.distance_m));
        m.length_m.push_back(static_cast<float>(w.length_m));
      }
      unit_.lcm().publish("WHISKERS_" + U, m);
    }
  }
  if (due(rates_.sonar_hz, t, dt)) {
    const auto sr = world_.sonar(r);
    if (!sr.empty()) {
      cleaning::sonar_t m;
      m.utime = t;
      m.robot = names_[r];
      m.n = static_cast<int8_t>(sr.size());
      m.max_range_m = static_cast<float>(world_.sonarMaxRange(r));
      for (const auto& s : sr) {
        m.angle_rad.push_back(static_cast<float>(s.angle_rad));
        m.range_m.push_back(static_cast<float>(s.range_m));
      }
      unit_.lcm().publish("SONAR_" + U, m);
    }
  }
  if (world_.robotSpec(r).has_bumper && due(rates_.bump_hz, t, dt)) {
    const auto b = world_.bump(r);
    cleaning::bump_t m{t, names_[r], b.pressed, static_cast<float>(b.angle_rad)};
    unit_.lcm().publish("BUMP_" + U, m);
  }
  if (rates_.camera && world_.hasCamera(r)) {
    const auto& cm = world_.cameraModel(r);
    if (due(rates_.camera_model_hz, t, dt)) {
      cleaning::camera_model_t m{t, static_cast<int16_t>(cm.width), static_cast<int16_t>(cm.height), cm.fx, cm.fy,
                                 cm.cx, cm.cy, cm.k1, cm.k2, cm.height_m, cm.tilt_rad, cm.forward_m};
      unit_.lcm().publish("CAMERA_MODEL_" + U, m);
    }
    if (due(cm.fps, t, dt)) {
      cv::Mat img;
      world_.renderCamera(r, img);
      cleaning::image_t m;
      m.utime = t;
      m.frame = frames_++;
      m.width = static_cast<int16_t>(img.cols);
      m.height = static_cast<int16_t>(img.rows);
      m.size = img.cols * img.rows;
      m.data.assign(img.data, img.data + m.size);
      unit_.lcm().publish("CAMERA_" + U, m);
    }
  }
}

void Bridge::tick(int64_t tick, int64_t t, int64_t dt) {
  if (tick > 0) world_.advance(static_cast<double>(dt) * 1e-6);
  for (const auto& u = world_.upsets(); upsets_logged_ < u.size(); ++upsets_logged_) {
    const auto& e = u[upsets_logged_];
    spdlog::error("physics upset: {} {} at t={:.3f} s, ({:.3f}, {:.3f}), {:.2f} m/s, tilted {:.0f} deg", e.robot, e.what,
                  e.t, e.pose.x, e.pose.y, e.speed_m_s, e.tilt_rad * 180 / M_PI);
  }
  for (int r = 0; r < world_.robotCount(); ++r) {
    const auto k = static_cast<size_t>(r);
    if (last_command_t_[k] >= 0 && !drive_stopped_[k] && world_.time() - last_command_t_[k] > rates_.drive_timeout_s) {
      drive_stopped_[k] = true;
      world_.setWheelCommand(r, 0.0, 0.0);
      spdlog::warn("no DRIVE_CMD_{} for {:.3f} s: {}'s drives stop", upper_[r], world_.time() - last_command_t_[k], names_[r]);
    }
  }
  if (flo_meter_) flo_meter_->sample(world_);
  for (int r = 0; r < world_.robotCount(); ++r) {
    publish_drive_state(r, t);
    publish_sensors(r, t, dt);
  }
  if (due(rates_.truth_hz, t, dt)) {
    const auto tr = world_.truth();
    cleaning::sim_truth_t m;
    m.utime = t;
    for (const auto& r : tr.robots) m.robots.push_back({r.name, {r.pose.x, r.pose.y, r.pose.theta}});
    for (const auto& p : tr.people) m.people.push_back({p.name, {p.pose.x, p.pose.y, p.pose.theta}});
    for (const auto& d : tr.doors) {
      m.door_names.push_back(d.name);
      m.door_open.push_back(static_cast<float>(d.open));
    }
    m.n_robots = static_cast<int16_t>(m.robots.size());
    m.n_people = static_cast<int16_t>(m.people.size());
    m.n_doors = static_cast<int16_t>(m.door_names.size());
    m.brightness = static_cast<float>(tr.brightness);
    unit_.lcm().publish("SIM_TRUTH", m);
  }
  if (due(rates_.litter_hz, t, dt)) {
    cleaning::sim_litter_t m;
    m.utime = t;
    for (const auto& p : world_.litter()) {
      m.x.push_back(static_cast<float>(p.x));
      m.y.push_back(static_cast<float>(p.y));
      m.state.push_back(static_cast<int8_t>(p.state));
      m.wall_zone.push_back(p.wall_zone);
    }
    m.n = static_cast<int32_t>(m.x.size());
    unit_.lcm().publish("SIM_LITTER", m);
  }
  if (due(rates_.metrics_hz, t, dt)) publish_metrics(t);
}

void Bridge::publish_metrics(int64_t t) {
  const auto mt = world_.metrics();
  cleaning::sim_metrics_t m;
  m.utime = t;
  m.initial = mt.litter.initial;
  m.on_floor = mt.litter.on_floor;
  m.in_brush = mt.litter.in_brush;
  m.in_piles = mt.litter.in_piles;
  m.vacuumed = mt.litter.vacuumed;
  m.wall_zone_initial = mt.litter.wall_zone_initial;
  m.wall_zone_on_floor = mt.litter.wall_zone_on_floor;
  for (const auto& r : mt.robots) m.robots.push_back({r.name, r.distance_m, r.collisions, r.coverage_m2});
  m.n_robots = static_cast<int8_t>(m.robots.size());
  unit_.lcm().publish("SIM_METRICS", m);
}

std::string Bridge::metrics_json() const {
  const auto mt = world_.metrics();
  nlohmann::json j;
  const auto& l = mt.litter;
  j["sim_seconds"] = world_.time();
  j["litter"] = {{"initial", l.initial},     {"on_floor", l.on_floor},
                 {"in_brush", l.in_brush},   {"in_piles", l.in_piles},
                 {"vacuumed", l.vacuumed},   {"wall_zone_initial", l.wall_zone_initial},
                 {"wall_zone_on_floor", l.wall_zone_on_floor}};
  for (const auto& r : mt.robots)
    j["robots"][r.name] = {{"distance_m", r.distance_m}, {"collisions", r.collisions}, {"coverage_m2", r.coverage_m2},
                           {"upsets", r.upsets}, {"max_speed_m_s", r.max_speed_m_s}};
  nlohmann::json upsets = nlohmann::json::array();  // physics defects, each named (World::upsets)
  for (const auto& e : world_.upsets())
    upsets.push_back({{"t", e.t}, {"robot", e.robot}, {"what", e.what}, {"x", e.pose.x}, {"y", e.pose.y},
                      {"speed_m_s", e.speed_m_s}, {"tilt_deg", e.tilt_rad * 180 / M_PI}});
  j["upsets"] = upsets;
  nlohmann::json collisions = nlohmann::json::array();  // each collision's start, named (World::collisions)
  for (const auto& e : world_.collisions())
    collisions.push_back({{"t", e.t}, {"robot", e.robot}, {"part", e.part}, {"with", e.other}, {"x", e.x}, {"y", e.y},
                          {"robot_x", e.pose.x}, {"robot_y", e.pose.y}, {"robot_theta", e.pose.theta}});
  j["collision_events"] = collisions;
  const auto tr = world_.truth();  // how long people and doors stood aside for the robots
  for (const auto& p : tr.people) j["actors"][p.name] = {{"gave_way_s", p.gave_way_s}};
  for (const auto& d : tr.doors) j["actors"][d.name] = {{"gave_way_s", d.gave_way_s}};
  nlohmann::json piles = nlohmann::json::array();
  for (const auto& p : world_.piles())
    piles.push_back({{"x", p.x}, {"y", p.y}, {"count", p.size}, {"t", p.t},
                     {"by", p.robot >= 0 ? world_.robotName(p.robot) : ""},
                     {"wall_distance_m", world_.floorPlan().wallDistance(p.x, p.y)}});
  j["piles"] = piles;
  int swept = 0;
  for (const auto& p : world_.litter())
    if (p.wall_zone && p.state == cleaning::sim::LitterState::InPile) ++swept;
  j["litter"]["wall_zone_swept"] = swept;  // wall-zone litter now in piles
  if (flo_meter_) {
    const auto s = flo_meter_->summary();
    auto& f = j["robots"][world_.robotName(flo_meter_->robot())];
    f["wall_distance_rms_m"] = s.wall_samples ? nlohmann::json(s.wall_rms) : nlohmann::json(nullptr);
    f["wall_samples"] = s.wall_samples;
    f["wall_set_distance_m"] = cleaning::sim::FloMeterConfig{}.set_distance;
    auto counts = [](const cleaning::sim::LandmarkCount& c) {
      return nlohmann::json{{"reported", c.reported}, {"true", c.real}, {"passed", c.passed},
                            {"passed_reported", c.passed_reported},
                            {"precision", c.reported ? nlohmann::json(double(c.real) / c.reported) : nlohmann::json(nullptr)},
                            {"recall", c.passed ? nlohmann::json(double(c.passed_reported) / c.passed) : nlohmann::json(nullptr)}};
    };
    f["landmarks"] = counts(s.all);
    for (const auto& [kind, c] : s.by_kind) f["landmarks"]["by_kind"][kind] = counts(c);
    nlohmann::json missed = nlohmann::json::array();  // passed, never reported
    for (const auto& l : flo_meter_->truth())
      if (l.passed && !l.reported) missed.push_back({{"kind", l.kind}, {"x", l.x}, {"y", l.y}});
    f["landmarks"]["missed"] = missed;
  }
  j["state_hash"] = fmt::format("{:016x}", world_.stateHash());
  return j.dump(2);
}

}  // namespace sim_app
