#include "tests/vision_server/accuracy/truth.hpp"

#include <cmath>
#include <limits>

#include "sim/world/floor_plan.hpp"
#include "tests/vision_server/accuracy/sim_scenes.hpp"

namespace cleaning::vision::simscene {

FloorTruth::FloorTruth(const sim::World& w, int self) : cam_(camera_of(w, self)) {
  const sim::Truth t = w.truth();
  const sim::Pose2& p = t.robots[static_cast<std::size_t>(self)].pose;
  px_ = p.x, py_ = p.y, pth_ = p.theta;
  for (const auto& b : w.floorPlan().boxes())
    boxes_.push_back({b.center.x, b.center.y, std::cos(b.heading), std::sin(b.heading), b.size.x / 2, b.size.y / 2, b.z0, b.z1});
  for (const auto& c : w.floorPlan().cylinders()) cyls_.push_back({c.center.x, c.center.y, c.radius, c.z0, c.z1});
  for (int r = 0; r < w.robotCount(); ++r) {
    if (r == self) continue;
    const sim::RobotSpec& s = w.robotSpec(r);
    const sim::Pose2& q = t.robots[static_cast<std::size_t>(r)].pose;
    boxes_.push_back({q.x, q.y, std::cos(q.theta), std::sin(q.theta), s.length / 2, s.width / 2, 0.0,
                      s.ground_clearance + s.body_height + 0.002});
  }
}

bool FloorTruth::sees_floor(double u, double v) const {
  const Eigen::Vector3d d_r = cam_.ray({u, v});
  const Eigen::Vector3d o_r = cam_.lens_position();
  if (d_r.z() >= -1e-9) return false;  // at or above the horizon
  const double c = std::cos(pth_), s = std::sin(pth_);
  const Eigen::Vector3d o(px_ + c * o_r.x() - s * o_r.y(), py_ + s * o_r.x() + c * o_r.y(), o_r.z());
  const Eigen::Vector3d d(c * d_r.x() - s * d_r.y(), s * d_r.x() + c * d_r.y(), d_r.z());
  const double t_floor = -o.z() / d.z();
  for (const Box& b : boxes_) {
    // Ray in the box's frame; slab test.
    const double ox = b.c * (o.x() - b.cx) + b.s * (o.y() - b.cy), oy = -b.s * (o.x() - b.cx) + b.c * (o.y() - b.cy);
    const double dx = b.c * d.x() + b.s * d.y(), dy = -b.s * d.x() + b.c * d.y();
    double t0 = 0, t1 = t_floor;
    auto slab = [&](double oo, double dd, double lo, double hi) {
      if (std::abs(dd) < 1e-12) return oo >= lo && oo <= hi;
      double a = (lo - oo) / dd, bb = (hi - oo) / dd;
      if (a > bb) std::swap(a, bb);
      t0 = std::max(t0, a);
      t1 = std::min(t1, bb);
      return t0 <= t1;
    };
    if (slab(ox, dx, -b.hx, b.hx) && slab(oy, dy, -b.hy, b.hy) && slab(o.z(), d.z(), b.z0, b.z1) && t0 < t_floor - 1e-6) return false;
  }
  for (const Cyl& k : cyls_) {
    const double fx = o.x() - k.x, fy = o.y() - k.y;
    const double a = d.x() * d.x() + d.y() * d.y(), b = 2 * (fx * d.x() + fy * d.y()), cc = fx * fx + fy * fy - k.r * k.r;
    const double disc = b * b - 4 * a * cc;
    if (disc < 0 || a < 1e-12) continue;
    const double sq = std::sqrt(disc);
    double ta = (-b - sq) / (2 * a), tb = (-b + sq) / (2 * a);
    // The part of the segment inside the circle, then inside the z range.
    ta = std::max(ta, 0.0);
    tb = std::min(tb, t_floor);
    if (ta > tb) continue;
    double za = o.z() + ta * d.z(), zb = o.z() + tb * d.z();
    if (std::max(za, zb) >= k.z0 && std::min(za, zb) <= k.z1 && ta < t_floor - 1e-6) return false;
  }
  return true;
}

cv::Mat1f FloorTruth::cell_fraction(const GridGeometry& g, int n) const {
  cv::Mat1f out(g.rows, g.cols);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      int k = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const cv::Point2d p = g.centre(c - 0.5 + (i + 0.5) / n, r - 0.5 + (j + 0.5) / n);
          k += sees_floor(p.x, p.y);
        }
      out(r, c) = static_cast<float>(k) / static_cast<float>(n * n);
    }
  return out;
}

}  // namespace cleaning::vision::simscene
