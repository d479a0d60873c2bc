#include "robots/flo/landmarks.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace flo {
namespace {

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

// Where the lines (p1, a1) and (p2, a2) meet; nullopt when nearly parallel.
std::optional<std::pair<double, double>> meet(double x1, double y1, double a1, double x2, double y2, double a2) {
  const double ux = std::cos(a1), uy = std::sin(a1), vx = std::cos(a2), vy = std::sin(a2);
  const double den = ux * vy - uy * vx;
  if (std::abs(den) < 0.2) return std::nullopt;
  const double t = ((x2 - x1) * vy - (y2 - y1) * vx) / den;
  return std::make_pair(x1 + t * ux, y1 + t * uy);
}

}  // namespace

// Whether the line ended in an edge (lost, no front contact) and the point lies beyond it
// along it, by more than a line needs to count: a meeting point there is in the air.
bool LandmarkDetector::beyond_its_end(const Line& l, const std::pair<double, double>& m) const {
  return l.lost && (m.first - l.lx) * std::cos(l.alpha) + (m.second - l.ly) * std::sin(l.alpha) > cfg_.min_line;
}

std::vector<Landmark> LandmarkDetector::update(const Input& in) {
  if (first_) {
    last_x_ = in.x, last_y_ = in.y;
    first_ = false;
  }
  if (in.slipping) {  // odometry's motion is not Flo's: neither travel nor contacts
    last_x_ = in.x, last_y_ = in.y;
    return {};
  }
  s_ += std::hypot(in.x - last_x_, in.y - last_y_);
  last_x_ = in.x, last_y_ = in.y;
  std::vector<Landmark> out;
  std::erase_if(inner_ahead_, [&](const Touch& t) { return s_ - t.s > 3.0; });
  std::erase_if(outer_recent_, [&](const Touch& t) { return s_ - t.s > 3.0; });
  if (side_ && s_ - side_->end_s > 1.0) side_.reset();
  wall_update(in, out);
  arc_update(in, out);
  pole_update(in, in.filter_valid, out);
  return out;
}

void LandmarkDetector::wall_update(const Input& in, std::vector<Landmark>& out) {
  const double c = std::cos(in.theta), s = std::sin(in.theta);
  auto contact = [&](double mx, double dist) {
    return std::make_pair(in.x + c * mx - s * (cfg_.mount_y + dist), in.y + s * mx + c * (cfg_.mount_y + dist));
  };
  // A line followed less than min_line is no wall to judge by (a touch on the way round
  // a corner): the last established one stays the reference.
  auto end_line = [&](bool front) {
    // Lost without a front contact: the end of a surface wider than a leg (a pole's
    // contacts spread less) may be an outer corner (arc_update).
    if (!front && cur_->contact) {
      const double dx = cur_->lx - cur_->cx0, dy = cur_->ly - cur_->cy0;
      if (std::hypot(dx, dy) >= cfg_.pole_span) arc_ = Arc{cur_->lx, cur_->ly, std::atan2(dy, dx), in.theta, s_};
    }
    cur_->lost = !front && !in.front_contact;
    if (cur_->hi - cur_->lo >= cfg_.min_line) {
      prev_ = cur_;
      front_seen_ = prev_->front_ended || front;
    } else {
      front_seen_ = front_seen_ || cur_->front_ended || front;
    }
    cur_.reset();
  };
  // Both front whiskers on a surface across the wall just followed: the corner ahead is
  // where the two lines meet (reported once; the turn round it then reports nothing new).
  const Line* ref = cur_ && cur_->hi - cur_->lo >= cfg_.min_line ? &*cur_
                    : side_                                      ? &*side_
                    : prev_ && s_ - prev_->end_s < 0.5         ? &*prev_
                                                                : nullptr;
  if (in.fl_touch && in.fr_touch && ref) {
    const double ax = in.x + c * (cfg_.fwd_x + in.fl_m) - s * cfg_.fwd_y, ay = in.y + s * (cfg_.fwd_x + in.fl_m) + c * cfg_.fwd_y;
    const double bx = in.x + c * (cfg_.fwd_x + in.fr_m) + s * cfg_.fwd_y, by = in.y + s * (cfg_.fwd_x + in.fr_m) - c * cfg_.fwd_y;
    const double ahead = std::atan2(ay - by, ax - bx);  // from the right contact to the left one
    if (std::abs(wrap(ahead - (ref->alpha + M_PI / 2))) < cfg_.angle_tol / 2)
      if (auto m = meet(ref->fx, ref->fy, ref->alpha, bx, by, ahead);
          m && !seen_near(inner_ahead_, m->first, m->second) && !beyond_its_end(*ref, *m)) {
        out.push_back({"inner_corner", 0.9, m->first, m->second, ref->alpha});
        inner_ahead_.push_back({m->first, m->second, s_, 0});
        side_.reset();
      }
  }
  if (!in.filter_valid) {
    if (cur_) end_line(false);
    if (in.front_contact) front_seen_ = true;
    return;
  }
  const double alpha = wrap(in.theta - in.psi);
  const double fx = in.x - in.d * std::sin(alpha), fy = in.y + in.d * std::cos(alpha);
  if (cur_) {
    const double perp = -(fx - cur_->fx) * std::sin(cur_->alpha) + (fy - cur_->fy) * std::cos(cur_->alpha);
    if (std::abs(wrap(alpha - cur_->alpha)) > 0.2 || std::abs(perp) > 0.05) {
      // A new wall without a gap in contact (the filter started again from the whiskers).
      end_line(in.front_contact);
    }
  }
  if (!cur_) cur_ = Line{fx, fy, alpha, s_, s_, fx, fy, false, false, fx, fy, 0, 0};
  Line& l = *cur_;

  l.fx = fx, l.fy = fy, l.alpha = alpha, l.end_s = s_;
  const double u = (fx - l.x0) * std::cos(alpha) + (fy - l.y0) * std::sin(alpha);
  l.lo = std::min(l.lo, u), l.hi = std::max(l.hi, u);
  // The new wall, once established, against the last one: what lay between them.
  if (prev_ && cur_->hi - cur_->lo >= cfg_.min_line) {
    {
      const Line& p = *prev_;
      const double turn = wrap(alpha - p.alpha);
      const double gap = cur_->start_s - p.end_s;
      const double tol = cfg_.angle_tol;
      if (std::abs(turn + M_PI / 2) < tol && gap <= cfg_.corner_window) {
        const auto m = meet(p.fx, p.fy, p.alpha, fx, fy, alpha);
        if (m && beyond_its_end(p, *m)) {
          // The old wall ended in an edge and this one lies across the gap beyond it (a
          // cabinet's end short of the wall): the lines meet in the air.
          if (new_outer(p.lx, p.ly)) out.push_back({"outer_corner", 0.8, p.lx, p.ly, p.alpha});
        } else if (m) {
          if (!seen_near(inner_ahead_, m->first, m->second))
            out.push_back({"inner_corner", front_seen_ ? 0.9 : 0.6, m->first, m->second, alpha});
          inner_ = Corner{m->first, m->second, p.alpha, s_};
        }
      } else if (std::abs(turn - M_PI / 2) < tol && gap <= cfg_.corner_window + 1.0) {
        if (auto m = meet(p.fx, p.fy, p.alpha, fx, fy, alpha); m && new_outer(m->first, m->second))
          out.push_back({"outer_corner", front_seen_ ? 0.6 : 0.9, m->first, m->second, alpha});
      } else if (std::abs(std::abs(turn) - M_PI) < tol && gap <= cfg_.corner_window + 1.0) {
        if (new_outer(p.lx, p.ly)) out.push_back({"outer_corner", 0.7, p.lx, p.ly, p.alpha});
        // A thin end a door's width from an inner corner: an open door's leaf; the gap it
        // opened lies along the wall before the corner.
        if (inner_ && s_ - inner_->s < 2 * cfg_.door_gap_max + cfg_.corner_window) {
          const double leaf = std::hypot(p.lx - inner_->x, p.ly - inner_->y);
          if (leaf >= cfg_.door_gap_min && leaf <= cfg_.door_gap_max)
            out.push_back({"door", 0.7, inner_->x + 0.5 * leaf * std::cos(inner_->alpha),
                           inner_->y + 0.5 * leaf * std::sin(inner_->alpha), inner_->alpha});
          inner_.reset();
        }
      } else if (std::abs(turn) < tol / 2) {
        const double perp = -(fx - p.fx) * std::sin(p.alpha) + (fy - p.fy) * std::cos(p.alpha);
        const double along = (fx - p.lx) * std::cos(p.alpha) + (fy - p.ly) * std::sin(p.alpha);
        if (std::abs(perp) < 0.1 && along >= cfg_.door_gap_min && along <= cfg_.door_gap_max)
          out.push_back({"door", 0.8, p.lx + 0.5 * along * std::cos(p.alpha), p.ly + 0.5 * along * std::sin(p.alpha),
                         p.alpha});
      }
      prev_.reset();
    }
  }
  // The last contact on this wall (not one with something nearer, a pole).
  auto on_wall = [&](double mx, double dist) {
    const double expected = (in.d - mx * std::sin(in.psi) - cfg_.mount_y * std::cos(in.psi)) / std::cos(in.psi);
    return std::abs(dist - expected) < cfg_.pole_nearer;
  };
  bool touched = true;
  if (in.front_touch && on_wall(cfg_.front_x, in.front_m)) std::tie(l.lx, l.ly) = contact(cfg_.front_x, in.front_m);
  else if (in.rear_touch && on_wall(cfg_.rear_x, in.rear_m)) std::tie(l.lx, l.ly) = contact(cfg_.rear_x, in.rear_m);
  else touched = false;
  if (touched && !l.contact) {
    l.contact = true;
    l.cx0 = l.lx, l.cy0 = l.ly;
  }
  if (in.front_contact) l.front_ended = true;
  if (!l.reported && l.hi - l.lo >= cfg_.wall_length) {
    l.reported = true;
    out.push_back({"wall", 0.9, fx, fy, alpha});
  }
}

void LandmarkDetector::arc_update(const Input& in, std::vector<Landmark>& out) {
  if (!arc_) return;
  if (in.front_contact || s_ - arc_->s > cfg_.corner_window) {
    arc_.reset();  // into something ahead (an inner corner's business), or too far round
    return;
  }
  // Round a corner Flo only turns left; a right turn is a dump leaving the wall, or a
  // reverse turn, which end somewhere else.
  const double turn = wrap(in.theta - arc_->theta);
  if (turn < -0.35) {
    arc_.reset();
    return;
  }
  if (!in.front_touch || in.filter_valid) return;
  // The first touch after the surface was lost: a left turn of about 90 deg since.
  if (std::abs(turn - M_PI / 2) < cfg_.angle_tol * 1.6 && new_outer(arc_->x, arc_->y)) {
    out.push_back({"outer_corner", 0.8, arc_->x, arc_->y, arc_->dir + M_PI / 2});
    side_ = Line{};
    side_->fx = arc_->x, side_->fy = arc_->y, side_->alpha = wrap(arc_->dir + M_PI / 2), side_->end_s = s_;
  }
  arc_.reset();
}

bool LandmarkDetector::seen_near(const std::vector<Touch>& recent, double x, double y) const {
  for (const auto& t : recent)
    if (s_ - t.s < 3.0 && std::hypot(t.x - x, t.y - y) < 0.4) return true;
  return false;
}

bool LandmarkDetector::new_outer(double x, double y) {
  if (seen_near(outer_recent_, x, y)) return false;
  outer_recent_.push_back({x, y, s_, 0});
  return true;
}

bool LandmarkDetector::off_walls(double x, double y) const {
  // A wall's end the whisker slides off (an outer corner) also gives a point contact: a
  // pole stands clear of the walls just followed.
  for (const auto* l : {cur_ ? &*cur_ : nullptr, prev_ ? &*prev_ : nullptr}) {
    if (!l) continue;
    const double perp = -(x - l->fx) * std::sin(l->alpha) + (y - l->fy) * std::cos(l->alpha);
    if (std::abs(perp) < 0.025) return false;
    if (l == &*prev_ && std::hypot(x - l->lx, y - l->ly) < 0.1) return false;  // the end of the last wall
  }
  return true;
}

void LandmarkDetector::report_pole(double x, double y, double confidence, std::vector<Landmark>& out) {
  std::erase_if(poles_, [&](const Touch& t) { return s_ - t.s > 2.0; });
  for (const auto& t : poles_)  // the same pole, felt by the other whisker (legs can be 0.2 m apart)
    if (std::hypot(t.x - x, t.y - y) < cfg_.pole_span) return;
  poles_.push_back({x, y, s_});
  out.push_back({"pole", confidence, x, y, 0.0});
}

void LandmarkDetector::pole_update(const Input& in, bool wall, std::vector<Landmark>& out) {
  const double c = std::cos(in.theta), s = std::sin(in.theta);
  auto point = [&](double mx, double dist) {
    return std::make_pair(in.x + c * mx - s * (cfg_.mount_y + dist), in.y + s * mx + c * (cfg_.mount_y + dist));
  };
  if (!wall) {
    pole_[0].reset(), pole_[1].reset();
    std::erase_if(front_hist_, [&](const Touch& t) { return s_ - t.s > 0.6; });
    if (in.front_touch && !in.rear_touch) {
      const auto [px, py] = point(cfg_.front_x, in.front_m);
      front_hist_.push_back({px, py, s_, in.theta});
    } else if (in.rear_touch && !in.front_touch) {
      const auto [qx, qy] = point(cfg_.rear_x, in.rear_m);
      for (const auto& t : front_hist_)
        // Driven past it (not pivoting round a corner, where both whiskers touch it too).
        if (s_ - t.s >= 0.15 && std::hypot(t.x - qx, t.y - qy) < 0.04 && std::abs(wrap(in.theta - t.theta)) < 0.35 &&
            off_walls(qx, qy)) {
          report_pole(qx, qy, 0.7, out);
          break;
        }
    }
    return;
  }
  front_hist_.clear();
  // With a wall: something much nearer than it, over a span no wider than a leg.
  WallFilterConfig fc;
  fc.front_x = cfg_.front_x, fc.rear_x = cfg_.rear_x, fc.mount_y = cfg_.mount_y;
  WallFilter f(fc);
  f.set(WallFilter::Vec(in.d, in.psi), WallFilter::Mat::Identity());
  auto consider = [&](int k, bool touch, double mx, double dist) {
    auto& cl = pole_[k];
    const bool near = touch && dist < f.expected(mx) - cfg_.pole_nearer;
    if (near) {
      const auto [px, py] = point(mx, dist);
      if (!cl) cl = Cluster{};
      cl->pts.emplace_back(px, py);
      if (dist < cl->nearest) cl->nearest = dist, cl->nx = px, cl->ny = py;
      for (const auto& [qx, qy] : cl->pts) cl->too_wide = cl->too_wide || std::hypot(qx - cl->nx, qy - cl->ny) > cfg_.pole_span;
      return;
    }
    if (!cl) return;
    // Let go: the wall goes on behind it (at a corner the whisker would find no wall, or
    // another), and it was narrow.
    const bool back_on_wall = touch && std::abs(dist - f.expected(mx)) < cfg_.pole_nearer;
    if (!cl->too_wide && cl->pts.size() >= 3 && back_on_wall && off_walls(cl->nx, cl->ny))
      report_pole(cl->nx, cl->ny, 0.9, out);
    cl.reset();
  };
  consider(0, in.front_touch, cfg_.front_x, in.front_m);
  consider(1, in.rear_touch, cfg_.rear_x, in.rear_m);
}

}  // namespace flo
