#include "vision_server/server/marker_finder.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace cleaning::vision {

MarkerFinder::MarkerFinder(const MarkerGeometry& geometry, const MarkerFinderConfig& config) : geo_(geometry), config_(config) {}

std::vector<MarkerDetection> MarkerFinder::candidates(const GrayView& frame, double gain) const {
  const cv::Mat img(frame.height, frame.width, CV_8UC1, const_cast<std::uint8_t*>(frame.data), static_cast<std::size_t>(frame.stride));
  cv::Mat dark;
  cv::adaptiveThreshold(img, dark, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY_INV, config_.block,
                        config_.dark_offset * std::max(gain, 0.2));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(dark, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const TopMarker& m = geo_.marker();
  const auto model = m.corners();
  std::vector<MarkerDetection> out;
  for (const auto& c : contours) {
    if (cv::contourArea(c) < config_.min_area_px) continue;
    std::vector<cv::Point> hull, quad;
    cv::convexHull(c, hull);
    cv::approxPolyDP(hull, quad, 0.04 * cv::arcLength(hull, true), true);
    if (quad.size() != 4) continue;
    std::array<Eigen::Vector2d, 4> px;
    std::array<Eigen::Vector2d, 4> plane;
    bool ok = true;
    for (int i = 0; i < 4 && ok; ++i) {
      px[static_cast<std::size_t>(i)] = {quad[static_cast<std::size_t>(i)].x, quad[static_cast<std::size_t>(i)].y};
      const auto p = geo_.to_plane(px[static_cast<std::size_t>(i)]);
      if (!p) ok = false;
      else plane[static_cast<std::size_t>(i)] = *p;
    }
    if (!ok) continue;
    // Make the plane polygon counter-clockwise, like the model's FL, FR, RR, RL seen from above
    // (FL -> FR -> RR -> RL is clockwise in x-ahead/y-left: reverse to match below).
    double area2 = 0;
    for (int i = 0; i < 4; ++i) {
      const auto& a = plane[static_cast<std::size_t>(i)];
      const auto& b = plane[static_cast<std::size_t>((i + 1) % 4)];
      area2 += a.x() * b.y() - a.y() * b.x();
    }
    if (area2 > 0) {  // model order is clockwise (negative area): reverse
      std::reverse(px.begin(), px.end());
      std::reverse(plane.begin(), plane.end());
    }
    for (int start = 0; start < 4; ++start) {
      std::vector<Eigen::Vector2d> from, to;
      for (int i = 0; i < 4; ++i) {
        from.push_back(model[static_cast<std::size_t>(i)]);
        to.push_back(plane[static_cast<std::size_t>((start + i) % 4)]);
      }
      // Side lengths against the model's.
      double err = 0;
      for (int i = 0; i < 4; ++i) {
        const double want = (from[static_cast<std::size_t>(i)] - from[static_cast<std::size_t>((i + 1) % 4)]).norm();
        const double got = (to[static_cast<std::size_t>(i)] - to[static_cast<std::size_t>((i + 1) % 4)]).norm();
        err = std::max(err, std::abs(got / want - 1));
      }
      if (err > config_.size_tolerance) continue;
      MarkerDetection d;
      d.pose = rigid_fit(from, to, {1, 1, 1, 1});
      for (int i = 0; i < 4; ++i) d.corners[static_cast<std::size_t>(i)] = px[static_cast<std::size_t>((start + i) % 4)];
      d.size_error = err;
      out.push_back(d);
    }
  }
  return out;
}

double MarkerFinder::half_mean(const GrayView& frame, const PlanarPose& pose, bool front) const {
  const TopMarker& m = geo_.marker();
  double sum = 0;
  int n = 0;
  const double inset = 0.04;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 12; ++j) {
      const double fx = (i + 0.5) / 8.0 * (m.length_m / 2 - inset);
      const double x = front ? fx : -fx;
      const double y = -m.width_m / 2 + inset + (j + 0.5) / 12.0 * (m.width_m - 2 * inset);
      const auto p = geo_.project(pose, {x, y});
      if (!p) continue;
      const int u = static_cast<int>(std::lround(p->x())), v = static_cast<int>(std::lround(p->y()));
      if (u < 0 || v < 0 || u >= frame.width || v >= frame.height) continue;
      sum += frame.at(u, v);
      ++n;
    }
  return n ? sum / n : -1;
}

// The side of Flo's body that faces the camera, from just below the marker down to a
// quarter of its height: the grey levels' standard deviation there (-1 if out of view).
double MarkerFinder::body_std(const GrayView& frame, const PlanarPose& pose) const {
  const TopMarker& m = geo_.marker();
  const auto model = m.corners();
  auto joh = [&](const Eigen::Vector2d& q) { return in_joh_frame(pose, q); };
  // The edge whose midpoint is nearest the camera is the top of the face in view.
  std::size_t best = 0;
  double nearest = 1e9;
  for (std::size_t i = 0; i < 4; ++i) {
    const double d = (0.5 * (joh(model[i]) + joh(model[(i + 1) % 4]))).norm();
    if (d < nearest) nearest = d, best = i;
  }
  const Eigen::Vector2d a = joh(model[best]), b = joh(model[(best + 1) % 4]);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d q = a + (b - a) * ((i + 1.0) / 7.0);
      const double z = m.height_m * (0.85 - 0.2 * j);
      const auto p = geo_.camera().project(Eigen::Vector3d(q.x(), q.y(), z));
      if (!p) continue;
      const int u = static_cast<int>(std::lround(p->x())), v = static_cast<int>(std::lround(p->y()));
      if (u < 0 || v < 0 || u >= frame.width || v >= frame.height) continue;
      const double g = frame.at(u, v);
      sum += g, sum2 += g * g, ++n;
    }
  if (n < 12) return -1;
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

std::optional<MarkerDetection> MarkerFinder::find(const GrayView& frame, const PlanarPose& guess, double gain) const {
  std::optional<MarkerDetection> best;
  double best_cost = 1e9;
  for (const MarkerDetection& d : candidates(frame, gain)) {
    const double dist = std::hypot(d.pose.x - guess.x, d.pose.y - guess.y);
    if (dist > config_.max_guess_distance_m) continue;
    const double dh = std::abs(std::remainder(d.pose.heading - guess.heading, 2 * M_PI));
    if (dh > M_PI / 4) continue;  // another corner order of the same rectangle is nearer
    // The guess is a place in Joh's view, so as Joh turns it sweeps over the furniture: a
    // seat there is no Flo either (a body side out of view is no evidence against it).
    if (config_.body_max_std > 0 && body_std(frame, d.pose) > config_.body_max_std) continue;
    const double cost = dist / 0.1 + dh / 0.3 + d.size_error / 0.1;
    if (cost < best_cost) best_cost = cost, best = d;
  }
  return best;
}

std::optional<MarkerDetection> MarkerFinder::find_anywhere(const GrayView& frame, double gain) const {
  std::optional<MarkerDetection> best;
  for (MarkerDetection d : candidates(frame, gain)) {
    const double front = half_mean(frame, d.pose, true), rear = half_mean(frame, d.pose, false);
    if (front < 0 || rear < 0) continue;
    d.front_contrast = rear - front;
    if (d.front_contrast < config_.front_contrast * gain) continue;
    if (config_.body_max_std > 0) {
      const double spread = body_std(frame, d.pose);  // without a guess a body out of view is no Flo either
      if (spread < 0 || spread > config_.body_max_std) continue;
    }
    if (!best || d.size_error < best->size_error) best = d;
  }
  return best;
}

}  // namespace cleaning::vision
