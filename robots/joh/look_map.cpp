#include "robots/joh/look_map.hpp"

#include <algorithm>
#include <cmath>

namespace joh {

LookMap::LookMap(double cell_m, double half_extent_m)
    : cell_(cell_m), half_(half_extent_m), n_(static_cast<int>(std::ceil(2 * half_extent_m / cell_m))),
      t_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), static_cast<float>(kNever)),
      tried_(t_.size(), static_cast<float>(kNever)), blocked_(t_.size(), static_cast<float>(kNever)) {}

int LookMap::index(const Point& p) const {
  const int i = static_cast<int>(std::floor((p.x + half_) / cell_)), j = static_cast<int>(std::floor((p.y + half_) / cell_));
  if (i < 0 || j < 0 || i >= n_ || j >= n_) return -1;
  return j * n_ + i;
}

void LookMap::seen(const Point& p, double t) {
  if (const int k = index(p); k >= 0) t_[static_cast<std::size_t>(k)] = static_cast<float>(t);
}

void LookMap::blocked(const Point& p, double t) {
  if (const int k = index(p); k >= 0) blocked_[static_cast<std::size_t>(k)] = static_cast<float>(t);
}

bool LookMap::near_blocked(int i, int j, int r) const {
  for (int b = std::max(0, j - r); b <= std::min(n_ - 1, j + r); ++b)
    for (int a = std::max(0, i - r); a <= std::min(n_ - 1, i + r); ++a) {
      if ((a - i) * (a - i) + (b - j) * (b - j) > r * r) continue;
      const auto k = static_cast<std::size_t>(b * n_ + a);
      if (blocked_[k] > kNever && blocked_[k] >= t_[k]) return true;
    }
  return false;
}

double LookMap::last_seen(const Point& p) const {
  const int k = index(p);
  return k < 0 ? kNever : t_[static_cast<std::size_t>(k)];
}

double LookMap::stale_along(const Pose& pose, double phi, double near, double far, double w, double now,
                            double stale_s) const {
  // Sample the corridor at half a cell and count each cell once (the samples of one heading
  // are few: a short list of visited indices is enough).
  std::vector<int> counted;
  const double step = cell_ / 2;
  for (double a = near; a <= far; a += step)
    for (double l = -w; l <= w + 1e-9; l += step) {
      const double x = a * std::cos(phi) - l * std::sin(phi), y = a * std::sin(phi) + l * std::cos(phi);
      const int k = index(compose(pose, Point{x, y}));
      if (k < 0) continue;
      bool dup = false;
      for (int c : counted) dup = dup || c == k;
      if (dup) continue;
      counted.push_back(k);
    }
  double stale = 0;
  for (int k : counted)
    if (now - t_[static_cast<std::size_t>(k)] > stale_s) stale += cell_ * cell_;
  return stale;
}

std::optional<Point> LookMap::oldest_seen(const Point& from, double now, double min_age_s, double per_m,
                                          double max_age_s, double clear_m) const {
  const int r = static_cast<int>(std::ceil(clear_m / cell_ - 0.5));
  std::optional<Point> best;
  double best_score = -1e18;
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<std::size_t>(j * n_ + i);
      if (t_[k] <= kNever || now - t_[k] < min_age_s || now - tried_[k] < min_age_s) continue;
      const Point c{(i + 0.5) * cell_ - half_, (j + 0.5) * cell_ - half_};
      const double score = std::min(now - t_[k], max_age_s) - per_m * distance(c, from);
      if (score > best_score && !(r > 0 && near_blocked(i, j, r))) best_score = score, best = c;
    }
  return best;
}

void LookMap::tried(const Point& p, double radius, double now) {
  for (double dy = -radius; dy <= radius + 1e-9; dy += cell_)
    for (double dx = -radius; dx <= radius + 1e-9; dx += cell_) {
      if (std::hypot(dx, dy) > radius + 1e-9) continue;
      if (const int k = index({p.x + dx, p.y + dy}); k >= 0) tried_[static_cast<std::size_t>(k)] = static_cast<float>(now);
    }
}

}  // namespace joh
