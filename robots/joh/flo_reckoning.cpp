#include "robots/joh/flo_reckoning.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace joh {

namespace {
constexpr double kKeepOdometryS = 600.0;
constexpr std::size_t kMinPairs = 3;  // a rigid fit of fewer checks nothing
}

void FloReckoning::add_odometry(double t, const Pose& p) {
  if (!odo_.empty() && t <= odo_.back().t) return;
  odo_.push_back({t, p});
  while (odo_.size() > 2 && odo_.front().t < t - kKeepOdometryS) odo_.pop_front();
  relink();  // a sighting may have waited for the sample after it
}

void FloReckoning::add_sighting(double t, const Pose& in_joh) {
  if (!sightings_.empty() && t <= sightings_.back().t) return;
  sightings_.push_back({t, in_joh});
  while (sightings_.front().t < t - cfg_.spell_s - cfg_.max_gap_s) sightings_.pop_front();
  relink();
}

std::optional<Pose> FloReckoning::odometry_at(double t, bool extrapolate) const {
  if (odo_.empty()) return std::nullopt;
  const auto it = std::lower_bound(odo_.begin(), odo_.end(), t, [](const Sample& s, double v) { return s.t < v; });
  if (it == odo_.end()) {
    if (extrapolate && t - odo_.back().t <= cfg_.max_gap_s) return odo_.back().p;
    return std::nullopt;
  }
  if (it->t == t) return it->p;
  if (it == odo_.begin()) return std::nullopt;
  const Sample& a = *(it - 1);
  const Sample& b = *it;
  if (b.t - a.t > cfg_.max_gap_s) return std::nullopt;
  const double f = (t - a.t) / (b.t - a.t);
  return Pose{a.p.x + f * (b.p.x - a.p.x), a.p.y + f * (b.p.y - a.p.y), wrap(a.p.theta + f * wrap(b.p.theta - a.p.theta))};
}

namespace {
struct Pair {
  double t;
  Pose joh, flo;
};

struct Fit {
  Pose flo_to_joh;
  std::size_t worst = 0;  // the pair farthest from the fit
  double worst_m = 0;
  double travel_m = 0;    // Flo's travel in the pairs: twice its farthest position from their mean
};

// The rigid motion that takes Flo's positions onto Joh's sightings of them in the least-squares
// sense (the 2-D Kabsch solution: the rotation from the centred cross and dot sums).
Fit fit(const std::vector<Pair>& pairs) {
  const double n = static_cast<double>(pairs.size());
  double fx = 0, fy = 0, jx = 0, jy = 0;
  for (const auto& p : pairs) fx += p.flo.x, fy += p.flo.y, jx += p.joh.x, jy += p.joh.y;
  fx /= n, fy /= n, jx /= n, jy /= n;
  Fit f;
  double dot = 0, cross = 0, far = 0;
  for (const auto& p : pairs) {
    const double ax = p.flo.x - fx, ay = p.flo.y - fy, bx = p.joh.x - jx, by = p.joh.y - jy;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
    far = std::max(far, std::hypot(ax, ay));
  }
  f.travel_m = 2 * far;  // the length of a straight run
  f.flo_to_joh.theta = std::atan2(cross, dot);
  const double c = std::cos(f.flo_to_joh.theta), s = std::sin(f.flo_to_joh.theta);
  f.flo_to_joh.x = jx - (c * fx - s * fy);
  f.flo_to_joh.y = jy - (s * fx + c * fy);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Pose m = compose(f.flo_to_joh, pairs[i].flo);
    const double r = std::hypot(pairs[i].joh.x - m.x, pairs[i].joh.y - m.y);
    if (r > f.worst_m) f.worst_m = r, f.worst = i;
  }
  return f;
}

}  // namespace

// At each sighting and report, not when asked: the sightings of a spell are dropped
// spell_s after it, and its link must have been made by then.
void FloReckoning::relink() {
  if (sightings_.empty()) return;
  std::vector<Pair> pairs;
  const double last = sightings_.back().t;
  for (const auto& s : sightings_) {
    if (s.t < last - cfg_.spell_s) continue;
    if (const auto o = odometry_at(s.t, false)) pairs.push_back({s.t, s.p, *o});
  }
  // The finder's mistakes (a sighting of something else, metres off: 24 of 454 on a team run)
  // would turn the frames: the farthest from the fit goes until every sighting agrees with it.
  std::size_t rejected = 0;
  std::optional<Fit> f;
  while (pairs.size() >= kMinPairs) {
    f = fit(pairs);
    if (f->worst_m <= cfg_.max_residual_m) break;
    pairs.erase(pairs.begin() + static_cast<std::ptrdiff_t>(f->worst));
    ++rejected;
    f.reset();
  }
  // Too few that agree (or none yet: Flo's sample after the sightings is still on its way),
  // or a spell in which Flo hardly moved (turning on the spot at a dump: its positions give
  // no rotation, and the marker's heading is no substitute, the header): the last link holds.
  if (!f || f->travel_m < cfg_.min_baseline_m) return;
  FloLink l;
  l.flo_to_joh = f->flo_to_joh;
  l.last_sighting_t = pairs.back().t;
  l.sightings = pairs.size();
  l.rejected = rejected;
  link_ = l;
}

std::optional<FloLink> FloReckoning::link() const { return link_; }

std::optional<Pose> FloReckoning::flo_at(double t) const {
  if (!cfg_.on) return std::nullopt;
  const auto l = link();
  if (!l || t - l->last_sighting_t > cfg_.max_age_s) return std::nullopt;
  const auto o = odometry_at(t, true);
  if (!o) return std::nullopt;
  return compose(l->flo_to_joh, *o);
}

}  // namespace joh
