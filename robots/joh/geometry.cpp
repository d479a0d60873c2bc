#include "robots/joh/geometry.hpp"

#include <cmath>

namespace joh {

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

Pose compose(const Pose& a, const Pose& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap(a.theta + b.theta)};
}

Point compose(const Pose& a, const Point& p) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * p.x - s * p.y, a.y + s * p.x + c * p.y};
}

Point to_local(const Pose& a, const Point& p) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = p.x - a.x, dy = p.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

double distance(const Point& a, const Point& b) { return std::hypot(a.x - b.x, a.y - b.y); }

void OdometryHistory::add(int64_t utime, const Pose& p) {
  if (!h_.empty() && utime <= h_.back().first) {
    if (utime == h_.back().first) h_.back().second = p;
    return;
  }
  h_.emplace_back(utime, p);
  while (h_.size() > 2 && h_.front().first < utime - keep_us_) h_.pop_front();
}

std::optional<Pose> OdometryHistory::at(int64_t utime, double slack_s) const {
  if (h_.empty()) return std::nullopt;
  const auto slack = static_cast<int64_t>(slack_s * 1e6);
  if (utime <= h_.front().first) {
    if (h_.front().first - utime > slack) return std::nullopt;
    return h_.front().second;
  }
  if (utime >= h_.back().first) {
    if (utime - h_.back().first > slack) return std::nullopt;
    return h_.back().second;
  }
  // Binary search for the first sample after utime.
  std::size_t lo = 0, hi = h_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (h_[mid].first <= utime) lo = mid;
    else hi = mid;
  }
  const auto& [t0, p0] = h_[lo];
  const auto& [t1, p1] = h_[hi];
  const double f = static_cast<double>(utime - t0) / static_cast<double>(t1 - t0);
  return Pose{p0.x + f * (p1.x - p0.x), p0.y + f * (p1.y - p0.y), wrap(p0.theta + f * wrap(p1.theta - p0.theta))};
}

Point place_pile(const Pose& flo_in_odom, const Point& pile_in_flo) { return compose(flo_in_odom, pile_in_flo); }

}  // namespace joh
