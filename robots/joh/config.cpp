#include "robots/joh/config.hpp"

namespace joh {

JohConfig JohConfig::load(pal::Params& p) {
  JohConfig c;
  c.network = p.get<std::string>("network", "networks/joh.yaml");
  c.control_dt = 1.0 / p.get<double>("control_hz", 100.0);
  c.camera = cleaning::vision::CameraModel::from_params(p, "camera");
  c.grid_cols = p.get<int>("free_space_grid.cols", c.grid_cols);
  c.grid_rows = p.get<int>("free_space_grid.rows", c.grid_rows);
  if (c.grid_cols < 1 || c.grid_rows < 1)
    throw pal::Error("{}: key 'free_space_grid': cols and rows must be >= 1", p.where("free_space_grid"));
  c.vacuum_rad_s = p.get<double>("vacuum.on_rad_s", c.vacuum_rad_s);
  c.vision_stale_s = p.get<double>("vision.stale_s", c.vision_stale_s);
  c.free_space_keep_s = p.get<double>("vision.free_space_keep_s", c.free_space_keep_s);
  c.max_obstacle_range_m = p.get<double>("vision.max_obstacle_range_m", c.max_obstacle_range_m);
  c.speed = p.get<double>("steer.speed_m_s", c.speed);
  c.half_width = p.get<double>("steer.half_width_m", c.half_width);
  c.stop_clearance = p.get<double>("steer.stop_clearance_m", c.stop_clearance);
  c.slow_clearance = p.get<double>("steer.slow_clearance_m", c.slow_clearance);
  c.turn_gain = p.get<double>("steer.turn_gain", c.turn_gain);
  c.max_turn = p.get<double>("steer.max_turn_rad_s", c.max_turn);
  c.sonar_stop = p.get<double>("steer.sonar_stop_m", c.sonar_stop);
  c.wander_turn_bias = p.get<double>("steer.turn_bias", c.wander_turn_bias);
  c.echo_memory_s = p.get<double>("steer.echo_memory_s", c.echo_memory_s);
  c.look_on = p.get<bool>("look.on", c.look_on);
  c.look_cell_m = p.get<double>("look.cell_m", c.look_cell_m);
  c.look_extent_m = p.get<double>("look.extent_m", c.look_extent_m);
  c.look_range_m = p.get<double>("look.range_m", c.look_range_m);
  c.look_stale_s = p.get<double>("look.stale_s", c.look_stale_s);
  c.look_half_width_m = p.get<double>("look.half_width_m", c.look_half_width_m);
  c.look_near_m = p.get<double>("look.near_m", c.look_near_m);
  c.look_replan_s = p.get<double>("look.replan_s", c.look_replan_s);
  c.look_turn_cost = p.get<double>("look.turn_cost", c.look_turn_cost);
  c.look_max_turn = p.get<double>("look.max_turn_rad", c.look_max_turn);
  c.look_min_gain = p.get<double>("look.min_gain_m2", c.look_min_gain);
  c.look_turn_bias = p.get<double>("look.turn_bias", c.look_turn_bias);
  c.patrol_on = p.get<bool>("look.patrol.on", c.patrol_on);
  c.patrol_per_m = p.get<double>("look.patrol.per_m_s", c.patrol_per_m);
  c.patrol_max_age_s = p.get<double>("look.patrol.max_age_s", c.patrol_max_age_s);
  c.patrol_timeout_s = p.get<double>("look.patrol.timeout_s", c.patrol_timeout_s);
  c.patrol_reach_m = p.get<double>("look.patrol.reach_m", c.patrol_reach_m);
  c.patrol_tried_m = p.get<double>("look.patrol.tried_m", c.patrol_tried_m);
  c.patrol_clear_m = p.get<double>("look.patrol.clear_m", c.patrol_clear_m);
  c.pid.kp = p.get<double>("vacuum.pid.kp", c.pid.kp);
  c.pid.ki = p.get<double>("vacuum.pid.ki", c.pid.ki);
  c.pid.kd = p.get<double>("vacuum.pid.kd", c.pid.kd);
  c.pid.i_limit = p.get<double>("vacuum.pid.i_limit", c.pid.i_limit);
  c.pid.out_limit = p.get<double>("vacuum.pid.out_limit", c.pid.out_limit);
  c.vacuum_speed = p.get<double>("vacuum.speed_m_s", c.vacuum_speed);
  c.vacuum_pass_m = p.get<double>("vacuum.pass_m", c.vacuum_pass_m);
  c.vacuum_straight_m = p.get<double>("vacuum.straight_m", c.vacuum_straight_m);
  c.vacuum_straight_lateral_m = p.get<double>("vacuum.straight_lateral_m", c.vacuum_straight_lateral_m);
  c.litter_merge_m = p.get<double>("litter.merge_m", c.litter_merge_m);
  c.litter_min_strength = p.get<double>("litter.min_strength", c.litter_min_strength);
  c.litter_max_range_m = p.get<double>("litter.max_range_m", c.litter_max_range_m);
  c.litter_seen_hold_s = p.get<double>("litter.seen_hold_s", c.litter_seen_hold_s);
  c.litter_blind_s = p.get<double>("litter.blind_s", c.litter_blind_s);
  c.litter_miss_every_s = p.get<double>("litter.miss_every_s", c.litter_miss_every_s);
  c.blind_zone_m = p.get<double>("litter.blind_zone_m", c.blind_zone_m);
  c.bump_hold_s = p.get<double>("bump.hold_s", c.bump_hold_s);
  c.bump_reverse_s = p.get<double>("bump.reverse_s", c.bump_reverse_s);
  c.bump_reverse_speed = p.get<double>("bump.reverse_speed_m_s", c.bump_reverse_speed);
  c.bump_turn_rate = p.get<double>("bump.turn_rad_s", c.bump_turn_rate);
  c.bump_turn_s = p.get<double>("bump.turn_s", c.bump_turn_s);
  c.bump_guard_behind = p.get<bool>("bump.guard_behind", c.bump_guard_behind);
  c.blacklist_m = p.get<double>("bump.blacklist_m", c.blacklist_m);
  c.blacklist_s = p.get<double>("bump.blacklist_s", c.blacklist_s);
  c.stuck_window_s = p.get<double>("stuck.window_s", c.stuck_window_s);
  c.stuck_sonar_m = p.get<double>("stuck.sonar_change_m", c.stuck_sonar_m);
  c.stuck_hold_s = p.get<double>("stuck.hold_s", c.stuck_hold_s);
  c.approach_range_m = p.get<double>("dodge.range_m", c.approach_range_m);
  c.approach_speed = p.get<double>("dodge.closing_m_s", c.approach_speed);
  c.approach_scans = p.get<int>("dodge.scans", c.approach_scans);
  c.approach_near_m = p.get<double>("dodge.near_m", c.approach_near_m);
  c.approach_near_scans = p.get<int>("dodge.near_scans", c.approach_near_scans);
  c.dodge_hold_s = p.get<double>("dodge.hold_s", c.dodge_hold_s);
  c.turn_corner_m = p.get<double>("turn_guard.corner_m", c.turn_corner_m);
  c.turn_echo_memory = p.get<bool>("turn_guard.echo_memory", c.turn_echo_memory);
  c.turn_exact = p.get<bool>("turn_guard.exact", c.turn_exact);
  c.turn_half_length_m = p.get<double>("turn_guard.half_length_m", c.turn_half_length_m);
  c.turn_half_width_m = p.get<double>("turn_guard.half_width_m", c.turn_half_width_m);
  c.turn_margin_m = p.get<double>("turn_guard.margin_m", c.turn_margin_m);
  c.turn_away_speed = p.get<double>("turn_guard.speed_m_s", c.turn_away_speed);
  c.turn_away_half_width = p.get<double>("turn_guard.away_half_width_m", c.turn_away_half_width);
  c.turn_person_s = p.get<double>("turn_guard.person_s", c.turn_person_s);
  c.reverse_clear_m = p.get<double>("turn_guard.reverse_clear_m", c.reverse_clear_m);
  c.flo_seen_hold_s = p.get<double>("flo.seen_hold_s", c.flo_seen_hold_s);
  c.flo_known_s = p.get<double>("flo.known_s", c.flo_known_s);
  c.flo_look_s = p.get<double>("flo.look_s", c.flo_look_s);
  c.flo_look_far_s = p.get<double>("flo.look_far_s", c.flo_look_far_s);
  c.flo_look_spares_litter = p.get<bool>("flo.look_spares_litter", c.flo_look_spares_litter);
  c.flo_max_turn = p.get<double>("flo.max_turn_rad_s", c.flo_max_turn);
  c.flo_scan_rad_s = p.get<double>("flo.scan_rad_s", c.flo_scan_rad_s);
  c.dump_timeout_s = p.get<double>("flo.dump_timeout_s", c.dump_timeout_s);
  c.place_wait_s = p.get<double>("flo.place_wait_s", c.place_wait_s);
  c.place_window_s = p.get<double>("flo.place_window_s", c.place_window_s);
  c.flo_max_range_m = p.get<double>("flo.max_range_m", c.flo_max_range_m);
  c.follow_m = p.get<double>("flo.follow_m", c.follow_m);
  c.track_near_m = p.get<double>("flo.track_near_m", c.track_near_m);
  c.track_resend_s = p.get<double>("flo.track_resend_s", c.track_resend_s);
  c.reckon.on = p.get<bool>("flo.reckon.on", c.reckon.on);
  c.reckon.spell_s = p.get<double>("flo.reckon.spell_s", c.reckon.spell_s);
  c.reckon.min_baseline_m = p.get<double>("flo.reckon.min_baseline_m", c.reckon.min_baseline_m);
  c.reckon.max_age_s = p.get<double>("flo.reckon.max_age_s", c.reckon.max_age_s);
  c.reckon.max_gap_s = p.get<double>("flo.reckon.max_gap_s", c.reckon.max_gap_s);
  c.reckon.max_residual_m = p.get_positive("flo.reckon.max_residual_m", c.reckon.max_residual_m);
  c.reckon.piles = p.get<bool>("flo.reckon.piles", c.reckon.piles);
  c.reckon.rejoin = p.get<bool>("flo.reckon.rejoin", c.reckon.rejoin);
  c.reckon.look = p.get<bool>("flo.reckon.look", c.reckon.look);
  c.pile_view_m = p.get<double>("pile.view_m", c.pile_view_m);
  c.pile_back_off_speed = p.get<double>("pile.back_off_m_s", c.pile_back_off_speed);
  c.look_back_hits = p.get<int>("pile.look_back.hits", c.look_back_hits);
  c.look_back_m = p.get<double>("pile.look_back.near_m", c.look_back_m);
  c.look_back_every_s = p.get<double>("pile.look_back.every_s", c.look_back_every_s);
  c.look_back_expire_s = p.get<double>("pile.look_back.expire_s", c.look_back_expire_s);
  c.look_back_view_m = p.get<double>("pile.look_back.view_m", c.look_back_view_m);
  c.pile_facing_rad = p.get<double>("pile.facing_rad", c.pile_facing_rad);
  c.pile_search_s = p.get<double>("pile.search_s", c.pile_search_s);
  c.search_own_time = p.get<bool>("pile.search_own_time", c.search_own_time);
  c.pile_expire_s = p.get<double>("pile.expire_s", c.pile_expire_s);
  c.pile_done_m = p.get<double>("pile.done_m", c.pile_done_m);
  c.pile_done_near_m = p.get<double>("pile.done_near_m", c.pile_done_near_m);
  c.pile_refine_hits = p.get<int>("pile.refine.hits", c.pile_refine_hits);
  c.pile_refine_m = p.get<double>("pile.refine.near_m", c.pile_refine_m);
  c.pile_refine_seen_m = p.get<double>("pile.refine.near_seen_m", c.pile_refine_seen_m);
  c.pile_refine_before_s = p.get<double>("pile.refine.before_s", c.pile_refine_before_s);
  c.places.on = p.get<bool>("places.on", c.places.on);
  c.places.merge_m = p.get<double>("places.merge_m", c.places.merge_m);
  c.places.revisit_s = p.get<double>("places.revisit_s", c.places.revisit_s);
  c.places.max_misses = p.get<int>("places.max_misses", c.places.max_misses);
  c.places.expire_s = p.get<double>("places.expire_s", c.places.expire_s);
  c.places.min_hits = p.get<int>("places.min_hits", c.places.min_hits);
  c.radio.retry_s = p.get<double>("radio.retry_s", c.radio.retry_s);
  c.radio.max_tries = p.get<int>("radio.max_tries", c.radio.max_tries);
  for (const char* k : {"steer.speed_m_s", "steer.half_width_m", "vacuum.speed_m_s", "litter.merge_m", "radio.retry_s",
                        "vision.stale_s", "bump.hold_s", "look.cell_m", "look.extent_m", "look.replan_s", "bump.turn_s",
                        "pile.back_off_m_s", "turn_guard.half_length_m", "turn_guard.half_width_m", "pile.look_back.view_m", "places.merge_m", "places.revisit_s",
                        "places.expire_s", "pile.refine.near_m", "pile.refine.near_seen_m", "flo.reckon.spell_s", "flo.reckon.max_age_s", "flo.reckon.max_gap_s"})
    if (p.has(k)) p.get_positive(k, 1.0);
  if (c.litter_miss_every_s < 0)
    throw pal::Error("{}: key 'litter.miss_every_s': must be >= 0, got {}", p.where("litter.miss_every_s"),
                     c.litter_miss_every_s);
  if (c.approach_near_scans < 1)
    throw pal::Error("{}: key 'dodge.near_scans': must be >= 1, got {}", p.where("dodge.near_scans"), c.approach_near_scans);
  if (c.approach_scans < 1)
    throw pal::Error("{}: key 'dodge.scans': must be >= 1, got {}", p.where("dodge.scans"), c.approach_scans);
  if (c.pile_refine_hits < 0)
    throw pal::Error("{}: key 'pile.refine.hits': must be >= 0, got {}", p.where("pile.refine.hits"), c.pile_refine_hits);
  if (c.pile_done_near_m < 0)
    throw pal::Error("{}: key 'pile.done_near_m': must be >= 0 (0: off), got {}", p.where("pile.done_near_m"),
                     c.pile_done_near_m);
  if (c.vacuum_straight_m < 0)
    throw pal::Error("{}: key 'vacuum.straight_m': must be >= 0 (0: off), got {}", p.where("vacuum.straight_m"),
                     c.vacuum_straight_m);
  if (c.vacuum_straight_m > 0 && c.vacuum_straight_lateral_m <= 0)
    throw pal::Error("{}: key 'vacuum.straight_lateral_m': must be > 0, got {}", p.where("vacuum.straight_lateral_m"),
                     c.vacuum_straight_lateral_m);
  if (c.reverse_clear_m < 0)
    throw pal::Error("{}: key 'turn_guard.reverse_clear_m': must be >= 0 (0: off), got {}",
                     p.where("turn_guard.reverse_clear_m"), c.reverse_clear_m);
  if (c.places.max_misses < 1)
    throw pal::Error("{}: key 'places.max_misses': must be >= 1, got {}", p.where("places.max_misses"), c.places.max_misses);
  return c;
}

}  // namespace joh
