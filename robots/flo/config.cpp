#include "robots/flo/config.hpp"

#include "pal/core/error.hpp"

namespace flo {

FloConfig FloConfig::load(pal::Params& p) {
  FloConfig c;
  c.network = p.get<std::string>("network", "networks/flo.yaml");
  c.control_dt = 1.0 / p.get<double>("control_hz", 100.0);
  c.start_s = p.get<double>("start_s", c.start_s);
  c.radio_odometry_s = p.get<double>("radio_odometry_s", c.radio_odometry_s);
  if (c.radio_odometry_s < 0)
    throw pal::Error("{}: key 'radio_odometry_s': must be 0 (never) or positive, got {}", p.where("radio_odometry_s"),
                     c.radio_odometry_s);
  c.set_distance = p.get<double>("wall.set_distance_m", c.set_distance);
  c.follow_speed = p.get<double>("wall.speed_m_s", c.follow_speed);
  c.max_turn = p.get<double>("wall.max_turn_rad_s", c.max_turn);
  c.pid.kp = p.get<double>("wall.pid.kp", c.pid.kp);
  c.pid.ki = p.get<double>("wall.pid.ki", c.pid.ki);
  c.pid.kd = p.get<double>("wall.pid.kd", c.pid.kd);
  c.pid.i_limit = p.get<double>("wall.pid.i_limit", c.pid.i_limit);
  c.pid.out_min = -c.max_turn;
  c.pid.out_max = c.max_turn;
  c.filter.q_d = p.get<double>("wall.filter.q_d", c.filter.q_d);
  c.filter.q_psi = p.get<double>("wall.filter.q_psi", c.filter.q_psi);
  c.filter.q_odo = p.get<double>("wall.filter.q_odo", c.filter.q_odo);
  c.filter.r_whisker = p.get<double>("wall.filter.r_whisker", c.filter.r_whisker);
  c.filter.gate = p.get<double>("wall.filter.gate", c.filter.gate);
  c.filter.restart_after = p.get<int>("wall.filter.restart_after", c.filter.restart_after);
  c.filter.front_x = p.get<double>("whiskers.front_x", c.filter.front_x);
  c.filter.rear_x = p.get<double>("whiskers.rear_x", c.filter.rear_x);
  c.filter.mount_y = p.get<double>("whiskers.mount_y", c.filter.mount_y);
  c.whisker_touch = p.get<double>("whiskers.touch_deflection", c.whisker_touch);
  c.front_hit = p.get<double>("whiskers.front_hit_deflection", c.front_hit);
  c.wall_hold_s = p.get<double>("whiskers.wall_hold_s", c.wall_hold_s);
  c.brush_sweep = p.get<double>("brush.sweep_rad_s", c.brush_sweep);
  c.brush_x = p.get<double>("brush.x_m", c.brush_x);
  c.brush_y = p.get<double>("brush.y_m", c.brush_y);
  c.dump_turn_away = p.get<double>("dump.turn_away_rad", c.dump_turn_away);
  c.dump_turn_back = p.get<double>("dump.turn_back_rad", c.dump_turn_back);
  c.dump_speed = p.get<double>("dump.speed_m_s", c.dump_speed);
  c.dump_turn_rate = p.get<double>("dump.turn_rate_rad_s", c.dump_turn_rate);
  c.dump_min_travel = p.get<double>("dump.min_travel_m", c.dump_min_travel);
  c.dump_max_travel = p.get<double>("dump.max_travel_m", c.dump_max_travel);
  c.dump_leg_distance = p.get<double>("dump.leg_distance_m", c.dump_leg_distance);
  c.clear_max_s = p.get<double>("dump.clear_max_s", c.clear_max_s);
  c.dump_give_up_s = p.get<double>("dump.give_up_s", c.dump_give_up_s);
  c.dump_lift_s = p.get<double>("dump.lift_s", c.dump_lift_s);
  c.dump_clearance = p.get<double>("dump.sonar_clearance_m", c.dump_clearance);
  c.dump_front_block = p.get<double>("dump.front_block_m", c.dump_front_block);
  c.dump_ahead_left = p.get<double>("dump.ahead_left_m", c.dump_ahead_left);
  c.seek_speed = p.get<double>("seek.speed_m_s", c.seek_speed);
  c.hit_turn_s = p.get<double>("seek.hit_turn_s", c.hit_turn_s);
  c.corner_memory_s = p.get<double>("seek.corner_memory_s", c.corner_memory_s);
  c.seek_ahead_left = p.get<double>("seek.ahead_left_m", c.seek_ahead_left);
  c.corner_speed = p.get<double>("seek.corner_speed_m_s", c.corner_speed);
  c.corner_turn = p.get<double>("seek.corner_turn_rad_s", c.corner_turn);
  c.corner_creep = p.get<double>("seek.inner_corner_creep_m_s", c.corner_creep);
  c.leave_doors = p.get<bool>("seek.leave_doors", c.leave_doors);
  c.corner_hold_s = p.get<double>("seek.inner_corner_hold_s", c.corner_hold_s);
  c.island_travel = p.get<double>("seek.island_travel_m", c.island_travel);
  c.island_by_sonar = p.get<bool>("seek.island_by_sonar", c.island_by_sonar);
  c.stop_reverse_speed = p.get<double>("stop.reverse_speed_m_s", c.stop_reverse_speed);
  c.stop_turn = p.get<double>("stop.turn_rad_s", c.stop_turn);
  c.front_sonar_hit = p.get<double>("stop.front_sonar_m", c.front_sonar_hit);
  c.backout_s = p.get<double>("stop.backout_s", c.backout_s);
  c.backout_speed = p.get<double>("stop.backout_speed_m_s", c.backout_speed);
  c.hit_hold_s = p.get<double>("stop.hold_s", c.hit_hold_s);
  auto& w = c.stuck;
  w.window_s = p.get_positive("stuck.window_s", w.window_s);
  w.turn = p.get_positive("stuck.turn_rad", w.turn);
  w.travel = p.get_positive("stuck.travel_m", w.travel);
  w.change = p.get_positive("stuck.change_m", w.change);
  w.graze_tol = p.get_positive("stuck.graze_tol_m", w.graze_tol);
  w.ring_radius = p.get_positive("sonar.ring_radius_m", w.ring_radius);
  w.half_beam = p.get_positive("sonar.half_beam_rad", w.half_beam);
  c.guard.enabled = p.get<bool>("wheels.guard", c.guard.enabled);
  c.guard.wheel_reach = p.get<double>("wheels.reach_m", c.guard.wheel_reach);
  c.guard.clearance = p.get<double>("wheels.clearance_m", c.guard.clearance);
  c.guard.mount_x = c.filter.front_x;
  c.guard.mount_y = c.filter.mount_y;
  auto& l = c.landmarks;
  l.wall_length = p.get<double>("landmarks.wall_length_m", l.wall_length);
  l.corner_window = p.get<double>("landmarks.corner_window_m", l.corner_window);
  l.pole_nearer = p.get<double>("landmarks.pole_nearer_m", l.pole_nearer);
  l.pole_span = p.get<double>("landmarks.pole_span_m", l.pole_span);
  l.door_gap_min = p.get<double>("landmarks.door_gap_min_m", l.door_gap_min);
  l.door_gap_max = p.get<double>("landmarks.door_gap_max_m", l.door_gap_max);
  l.angle_tol = p.get<double>("landmarks.angle_tol_rad", l.angle_tol);
  if (c.set_distance <= c.filter.mount_y || c.set_distance > c.filter.mount_y + 0.25)
    throw pal::Error("{}: wall.set_distance_m {} must lie within the left whiskers' reach", p.where("wall.set_distance_m"),
                     c.set_distance);
  return c;
}

}  // namespace flo
