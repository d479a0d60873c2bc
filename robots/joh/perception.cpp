#include "robots/joh/perception.hpp"

#include <algorithm>
#include <cmath>

#include "robots/joh/radio_payload.hpp"

namespace joh {

Perception::Perception(const JohConfig& cfg)
    : cfg_(cfg), look_(cfg.look_cell_m, cfg.look_extent_m), reckon_(cfg.reckon), places_(cfg.places) {}

void Perception::on_odometry(int64_t utime, const Pose& p) {
  history_.add(utime, p);
  pose_ = p;
}

void Perception::on_free_space(const cleaning::free_space_t& m, double now_s) {
  last_vision_ = now_s;
  ++free_space_msgs;
  const auto at = history_.at(m.utime);
  if (!at || m.rows != cfg_.grid_rows || m.cols != cfg_.grid_cols || static_cast<int>(m.is_free.size()) != m.rows * m.cols) {
    ++stale_results;
    return;
  }
  const double ft = static_cast<double>(m.utime) * 1e-6;
  const double dx = static_cast<double>(cfg_.camera.width) / m.cols, dy = static_cast<double>(cfg_.camera.height) / m.rows;
  obstacles_.clear();
  for (int c = 0; c < m.cols; ++c) {
    // From the bottom of the image (the nearest floor) up: the first cell that is not
    // carpet is where the free floor in this direction ends.
    for (int r = m.rows - 1; r >= 0; --r) {
      if (m.is_free[static_cast<std::size_t>(r * m.cols + c)]) {
        // Carpet below the first obstacle: floor the camera has looked at (four points a
        // cell, so that the far rows, which cover much floor each, leave no gaps).
        for (double su : {0.25, 0.75})
          for (double sv : {0.25, 0.75}) {
            const auto f = cfg_.camera.image_to_floor(Eigen::Vector2d((c + su) * dx - 0.5, (r + sv) * dy - 0.5));
            if (f && f->norm() <= cfg_.look_range_m) look_.seen(compose(*at, Point{f->x(), f->y()}), ft);
          }
        continue;
      }
      const Eigen::Vector2d px(dx / 2 - 0.5 + c * dx, dy / 2 - 0.5 + r * dy + dy / 2);
      const auto f = cfg_.camera.image_to_floor(px);
      if (!f || f->norm() > cfg_.max_obstacle_range_m) break;
      const Point p = compose(*at, Point{f->x(), f->y()});
      // A litter pile is not carpet either: it is no obstacle.
      const bool litter = std::any_of(targets_.begin(), targets_.end(),
                                      [&](const LitterTarget& t) { return distance(t.p, p) < cfg_.litter_merge_m; });
      if (litter) continue;
      obstacles_.emplace_back(ft, p);
      if (f->norm() <= cfg_.look_range_m) look_.blocked(p, ft);
      break;
    }
  }
}

void Perception::on_litter(const cleaning::litter_seen_t& m, double now_s) {
  last_vision_ = now_s;
  ++litter_msgs;
  const auto at = history_.at(m.utime);
  if (!at) {
    ++stale_results;
    return;
  }
  const double ft = static_cast<double>(m.utime) * 1e-6;
  // How much frame time this result stands for (a missed target's evidence of absence).
  const double frame_dt = std::clamp(ft - last_litter_frame_, 0.0, 1.0);
  last_litter_frame_ = std::max(last_litter_frame_, ft);
  std::vector<bool> matched(targets_.size(), false);
  for (int i = 0; i < m.n; ++i) {
    if (m.strength[static_cast<std::size_t>(i)] < cfg_.litter_min_strength) continue;
    // The interest operator's image position, to the floor with Joh's camera model.
    const auto f = cfg_.camera.image_to_floor({m.u[static_cast<std::size_t>(i)], m.v[static_cast<std::size_t>(i)]});
    if (!f || f->norm() > cfg_.litter_max_range_m) continue;
    const Point p = compose(*at, Point{f->x(), f->y()});
    if (blacklisted(p)) continue;
    int best = -1;
    double bd = cfg_.litter_merge_m;
    for (std::size_t k = 0; k < targets_.size(); ++k) {
      const double d = distance(targets_[k].p, p);
      if (d < bd) bd = d, best = static_cast<int>(k);
    }
    if (best >= 0) {
      auto& t = targets_[static_cast<std::size_t>(best)];
      const double w = 1.0 / (std::min(t.hits, 4) + 1);
      t.p = {t.p.x + w * (p.x - t.p.x), t.p.y + w * (p.y - t.p.y)};
      t.last_seen = ft;
      t.strength = m.strength[static_cast<std::size_t>(i)];
      ++t.hits;
      t.max_hits = std::max(t.max_hits, t.hits);
      t.missed_s = 0.0;
      matched[static_cast<std::size_t>(best)] = true;
    } else {
      targets_.push_back({next_target_++, p, ft, ft, m.strength[static_cast<std::size_t>(i)], 1, 1});
      matched.push_back(true);
    }
  }
  // A target well inside the view that this frame does not show is gone (vacuumed, or a
  // passing glint): after a few misses it is dropped.
  for (std::size_t k = 0; k < matched.size() && k < targets_.size(); ++k) {
    if (matched[k]) continue;
    auto& t = targets_[k];
    const Point b = to_local(*at, t.p);
    const double bearing = std::atan2(b.y, b.x);
    if (!(b.x > cfg_.blind_zone_m + 0.3 && std::abs(bearing) < 0.4 && std::hypot(b.x, b.y) < cfg_.litter_max_range_m - 0.3))
      continue;
    if (cfg_.litter_miss_every_s > 0) {
      t.missed_s += frame_dt;
      if (t.missed_s < cfg_.litter_miss_every_s) continue;
      t.missed_s -= cfg_.litter_miss_every_s;
    }
    t.hits = std::max(0, t.hits - 2), t.last_seen -= 0.5;
  }
  refine_piles();
}

void Perception::refine_piles() {
  // A pile Joh is on its way to, once the camera has it: its estimate (a report placed with
  // Flo's pose seen or reckoned, or a place) moves to where the camera sees it, so that a
  // servo cut short comes back to it and the blind pass goes over it (seed 7: a pile of 76
  // passed 0.2 m beside, its report 0.28 m off). Only litter first seen after the pile was
  // made, near where the estimate was placed (nearer for a pile seen made, good to 0.05-0.3 m),
  // and of that the target seen in most frames (a pile shows in more than a particle). Off in
  // config/joh.yaml: litter beside a pile is taken for it often enough to lose what it wins.
  if (cfg_.pile_refine_hits <= 0) return;
  for (auto& p : piles_) {
    if (p.done || p.look_back) continue;
    const double near = p.reckoned || p.place ? cfg_.pile_refine_m : cfg_.pile_refine_seen_m;
    const LitterTarget* best = nullptr;
    for (const auto& t : targets_) {
      if (t.max_hits < cfg_.pile_refine_hits || distance(t.p, p.placed_p) >= near) continue;
      if (t.first_seen < p.announced_t - cfg_.pile_refine_before_s) continue;
      if (!best || t.max_hits > best->max_hits ||
          (t.max_hits == best->max_hits && distance(t.p, p.placed_p) < distance(best->p, p.placed_p)))
        best = &t;
    }
    if (!best || best->max_hits < p.sighted) continue;
    if (p.sighted == 0) ++piles_sighted, last_sighting = {p.id, distance(best->p, p.placed_p)};
    p.p = best->p, p.sighted = best->max_hits;
  }
}

void Perception::add_pile(PileEstimate e) {
  e.placed_p = e.p;
  piles_.push_back(e);
}

void Perception::on_flo(const cleaning::flo_pose_t& m, double now_s) {
  last_vision_ = now_s;
  last_flo_msg_ = now_s;
  ++flo_msgs;
  if (!m.visible) return;
  const auto at = history_.at(m.utime);
  if (!at || !std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.heading)) {
    ++stale_results;
    return;
  }
  // Beyond this the tracker does not hold Flo's marker: a "Flo" farther off is something else.
  if (std::hypot(m.x, m.y) > cfg_.flo_max_range_m) {
    ++flo_rejected_msgs;
    return;
  }
  ++flo_visible_msgs;
  const double ft = static_cast<double>(m.utime) * 1e-6;
  Pose rel{m.x, m.y, m.heading};
  Pose odom = compose(*at, rel);
  // Flo's marker is nearly square: the pose from it may be turned by a multiple of 90
  // degrees, unless the server read the heading from the marker's pattern. Flo drives
  // forwards and turns smoothly, so of the four headings the one nearest its direction of
  // travel (or, turning on the spot, its last heading) is taken.
  if (!m.heading_checked && !flo_.empty() && ft - flo_.back().t < 1.5 && ft > flo_.back().t) {
    const FloSighting& prev = flo_.back();
    double pred = prev.odom.theta;
    // Turning on the spot (its dump), Flo turns up to 1 rad/s, and Joh's sightings can be a
    // second apart: the heading is carried on at the rate of the last two (at most
    // flo.max_turn_rad_s), or a 90-degree turn of the marker is taken for Flo's.
    if (flo_.size() >= 2) {
      const FloSighting& pp = flo_[flo_.size() - 2];
      if (prev.t - pp.t > 0.05 && prev.t - pp.t < 1.5) {
        const double rate = std::clamp(wrap(prev.odom.theta - pp.odom.theta) / (prev.t - pp.t), -cfg_.flo_max_turn,
                                       cfg_.flo_max_turn);
        pred = wrap(prev.odom.theta + rate * (ft - prev.t));
      }
    }
    // Travel over a second or more (the positions are good to a few centimetres).
    for (auto it = flo_.rbegin(); it != flo_.rend(); ++it) {
      if (ft - it->t < 1.0) continue;
      if (ft - it->t < 2.5) {
        const double dx = odom.x - it->odom.x, dy = odom.y - it->odom.y;
        if (std::hypot(dx, dy) / (ft - it->t) > 0.12) pred = std::atan2(dy, dx);
      }
      break;
    }
    double best = odom.theta, bd = 1e9;
    for (int k = 0; k < 4; ++k) {
      const double h = wrap(odom.theta + k * M_PI / 2);
      if (std::abs(wrap(h - pred)) < bd) bd = std::abs(wrap(h - pred)), best = h;
    }
    rel.theta = wrap(rel.theta + wrap(best - odom.theta));
    odom.theta = best;
  }
  flo_.push_back({ft, odom, rel});
  reckon_.add_sighting(ft, odom);
  while (flo_.size() > 2 && flo_.front().t < flo_.back().t - 60.0) flo_.pop_front();
}

std::string Perception::on_radio(const std::string& kind, const std::vector<unsigned char>& payload, int64_t utime,
                                 double now_s) {
  const double t = static_cast<double>(utime) * 1e-6;
  if (kind == "dump_start") {
    ++dumps_announced;
    dump_active_ = true;
    look_given_up_ = false;
    dump_t_ = now_s;
    return "Flo starts dumping";
  }
  if (kind == "pile") {
    const auto r = decode_pile_report(payload);
    if (!r) return "pile report of " + std::to_string(payload.size()) + " bytes (expected 12): ignored";
    ++piles_announced;
    reports_.push_back({t, now_s, {r->x_m, r->y_m}});
    dump_active_ = true;
    dump_t_ = std::max(dump_t_, now_s - cfg_.dump_timeout_s + cfg_.place_wait_s + 1.0);
    return fmt::format("Flo's pile at ({:.2f}, {:.2f}) relative to Flo", r->x_m, r->y_m);
  }
  if (kind == "flo_odo") {
    const auto o = decode_flo_odometry(payload);
    if (!o) return "Flo's odometry of " + std::to_string(payload.size()) + " bytes (expected 12 finite): ignored";
    ++flo_odometry_msgs;
    reckon_.add_odometry(t, {o->x_m, o->y_m, o->theta_rad});
    return "";
  }
  return "";
}

void Perception::place(const PendingReport& r) {
  // Flo turns on the spot after leaving the pile, so its positions of the last seconds
  // before the report are one position: their mean; the heading is the one nearest the
  // report's time.
  double sx = 0, sy = 0;
  int n = 0;
  const FloSighting* nearest = nullptr;
  for (const auto& s : flo_) {
    if (s.t < r.t - cfg_.place_window_s || s.t > r.t + 0.5) continue;
    sx += s.odom.x, sy += s.odom.y, ++n;
    if (!nearest || std::abs(s.t - r.t) < std::abs(nearest->t - r.t)) nearest = &s;
  }
  // Seen then: Flo where Joh saw it. Not seen: where its odometry says it was, if Joh saw it
  // lately enough; else the pile is for the search of open floor.
  const bool seen = n > 0;
  std::optional<Pose> flo;
  if (seen) flo = Pose{sx / n, sy / n, nearest->odom.theta};
  else if (cfg_.reckon.piles) flo = reckon_.flo_at(r.t);
  if (!flo) {
    ++piles_unplaced;
    return;
  }
  PileEstimate e{next_pile_++, place_pile(*flo, r.pile_in_flo), r.t, now_, false};
  e.reckoned = !seen;
  add_pile(e);
  new_piles_.push_back(e);
  ++(seen ? piles_placed : piles_reckoned);
}

void Perception::update(double now_s) {
  now_ = now_s;
  for (auto it = reports_.begin(); it != reports_.end();) {
    const bool later_seen = !flo_.empty() && flo_.back().t >= it->t + 0.3;
    if (later_seen || now_s - it->arrived >= cfg_.place_wait_s) {
      place(*it);
      it = reports_.erase(it);
      if (reports_.empty()) dump_active_ = false;
    } else {
      ++it;
    }
  }
  if (dump_active_ && now_s - dump_t_ > cfg_.dump_timeout_s && reports_.empty()) dump_active_ = false;
  for (auto& p : piles_) {
    const double expire = p.look_back ? cfg_.look_back_expire_s : p.place ? cfg_.places.expire_s : cfg_.pile_expire_s;
    if (p.done || now_s - p.placed_t <= expire) continue;
    p.done = true;
    if (p.place) places_.missed(p.place);
    piles_abandoned += !p.look_back && !p.place;
  }
  // Nothing to do for a pile: look at a place where one was found before, if it is due.
  if (!dump_active_ && !pile())
    if (const auto pl = places_.take_due({pose_.x, pose_.y}, now_s)) {
      PileEstimate e{next_pile_++, pl->p, now_s, now_s, false};
      e.place = pl->id;
      add_pile(e);
    }
  targets_.erase(std::remove_if(targets_.begin(), targets_.end(),
                                [&](const LitterTarget& t) {
                                  const double age = now_s - t.last_seen;
                                  if (age < cfg_.litter_seen_hold_s + 2.0) return false;
                                  return !(in_blind_zone(t.p) && age < cfg_.litter_blind_s);
                                }),
                 targets_.end());
  blacklist_.erase(std::remove_if(blacklist_.begin(), blacklist_.end(), [&](const auto& b) { return b.second < now_s; }),
                   blacklist_.end());
}

std::vector<Point> Perception::obstacles_body() const {
  std::vector<Point> out;
  for (const auto& [t, p] : obstacles_)
    if (now_ - t < cfg_.free_space_keep_s) out.push_back(to_local(pose_, p));
  return out;
}

bool Perception::in_blind_zone(const Point& odom_p) const {
  const Point b = to_local(pose_, odom_p);
  return b.x > -0.3 && b.x < cfg_.blind_zone_m && std::abs(b.y) < 0.5;
}

const LitterTarget* Perception::target() const {
  const PileEstimate* pile = pending();
  const LitterTarget* best = nullptr;
  double bd = 1e9;
  for (const auto& t : targets_) {
    const double age = now_ - t.last_seen;
    const bool alive = age < cfg_.litter_seen_hold_s || (in_blind_zone(t.p) && age < cfg_.litter_blind_s);
    if (!alive || t.hits < 2) continue;
    double d = distance(t.p, {pose_.x, pose_.y});
    if (pile && distance(t.p, pile->p) < 1.0) d -= 10.0;  // the announced pile first
    if (d < bd) bd = d, best = &t;
  }
  return best;
}

double Perception::litter_confidence() const {
  const LitterTarget* t = target();
  if (!t) return 0.0;
  const double age = now_ - t->last_seen;
  if (age < cfg_.litter_seen_hold_s) return 1.0 - 0.2 * age / cfg_.litter_seen_hold_s;
  if (in_blind_zone(t->p) && age < cfg_.litter_blind_s) return 0.7;
  return 0.0;
}

void Perception::target_done(int id) {
  targets_.erase(std::remove_if(targets_.begin(), targets_.end(), [id](const LitterTarget& t) { return t.id == id; }),
                 targets_.end());
}

void Perception::blacklist_near(const Point& p) {
  blacklist_.emplace_back(p, now_ + cfg_.blacklist_s);
  targets_.erase(std::remove_if(targets_.begin(), targets_.end(),
                                [&](const LitterTarget& t) { return distance(t.p, p) < cfg_.blacklist_m; }),
                 targets_.end());
}

bool Perception::blacklisted(const Point& p) const {
  return std::any_of(blacklist_.begin(), blacklist_.end(),
                     [&](const auto& b) { return distance(b.first, p) < cfg_.blacklist_m; });
}

double Perception::flo_confidence() const {
  if (flo_.empty()) return 0.0;
  const double age = now_ - flo_.back().t;
  // One sighting alone may be the finder's mistake: it takes two within the hold.
  if (flo_.size() < 2 || flo_[flo_.size() - 2].t < now_ - cfg_.flo_seen_hold_s) return std::min(0.45, 1.0 - age);
  if (age < cfg_.flo_seen_hold_s) return 1.0 - 0.3 * age / cfg_.flo_seen_hold_s;
  return std::max(0.0, 0.7 - (age - cfg_.flo_seen_hold_s));
}

std::optional<FloSighting> Perception::last_flo() const {
  if (flo_.empty()) return std::nullopt;
  return flo_.back();
}

bool Perception::flo_dumping() const {
  if (!dump_active_ || !vision_ok()) return false;
  return flo_confidence() > 0.5 || !look_given_up_;
}

const PileEstimate* Perception::pending() const {
  const PileEstimate* revisit = nullptr;
  for (const auto& p : piles_) {
    if (p.done) continue;
    if (!p.place) return &p;
    if (!revisit) revisit = &p;
  }
  return revisit;
}

PileEstimate* Perception::pile() { return const_cast<PileEstimate*>(pending()); }

void Perception::pile_finished(int id, bool vacuumed) {
  for (auto& p : piles_)
    if (p.id == id && !p.done) {
      p.done = true;
      if (p.place) {
        if (!vacuumed) places_.missed(p.place);
      } else if (!p.look_back) {
        vacuumed ? ++piles_claimed : ++piles_abandoned;
      }
    }
}

void Perception::pile_recheck(int id) {
  for (auto& p : piles_)
    if (p.id == id && !p.done) p.look_back = true, p.backing = false, p.placed_t = now_, ++pile_rechecks;
}

void Perception::pile_taken(const Point& p) { places_.found(p, now_); }

void Perception::look_back_at(const Point& p) {
  for (const auto& e : piles_)
    if (e.look_back && distance(e.p, p) < cfg_.look_back_m && now_ - e.placed_t < cfg_.look_back_every_s) return;
  add_pile({next_pile_++, p, now_, now_, false, true});
  ++look_backs;
}

std::vector<PileEstimate> Perception::take_new_piles() {
  std::vector<PileEstimate> out;
  out.swap(new_piles_);
  return out;
}

}  // namespace joh
