#include "vision_server/server/marker_finder.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace cleaning::vision {

namespace {
// Metres from the marker's edge: its black frame is 0.036 m wide, its marks lie 0.04-0.076 m in.
constexpr double kFrameInset = 0.04, kPatternInset = 0.05;
}  // namespace

MarkerFinder::MarkerFinder(const MarkerGeometry& geometry, const MarkerFinderConfig& config) : geo_(geometry), config_(config) {}

void MarkerFinder::read_pattern(const GrayView& frame, MarkerDetection& d) const {
  // Just inside the frame (where an order across the marker reaches onto it), and the
  // pattern further in (the frame's edge blurs into the first centimetres when seen
  // obliquely).
  const HalfDark edge = half_dark(frame, d.pose, kFrameInset), inner = half_dark(frame, d.pose, kPatternInset);
  d.interior_dark = edge.valid ? (edge.front + edge.rear + edge.left + edge.right) / 4 : std::nan("");
  d.pattern_score = inner.valid ? (inner.left - inner.right) + (inner.front - inner.rear) : std::nan("");
}

std::optional<std::size_t> MarkerFinder::pattern_order(const std::vector<MarkerDetection>& orders) const {
  // The pattern's order, where it is clear: the marker's inside is white with black marks
  // and its frame black, so an order turned by 90 degrees (the rectangle is nearly square)
  // samples the frame and is darker inside; of the two aligned orders, Flo's front and
  // left carry more black than its rear and right.
  if (orders.empty() || std::hypot(orders[0].pose.x, orders[0].pose.y) > config_.pattern_max_range_m) return std::nullopt;
  double dmin = 1.0;
  for (const MarkerDetection& o : orders)
    if (std::isnan(o.interior_dark)) return std::nullopt;
    else dmin = std::min(dmin, o.interior_dark);
  std::vector<std::size_t> aligned;
  for (std::size_t i = 0; i < orders.size(); ++i) {
    if (orders[i].interior_dark <= dmin + config_.alignment_margin / 2) aligned.push_back(i);
    else if (orders[i].interior_dark < dmin + config_.alignment_margin) return std::nullopt;  // not separated
  }
  if (aligned.empty() || aligned.size() > 2) return std::nullopt;
  std::sort(aligned.begin(), aligned.end(),
            [&](std::size_t a, std::size_t b) { return orders[a].pattern_score > orders[b].pattern_score; });
  const double best = orders[aligned[0]].pattern_score;
  if (std::isnan(best) || best <= config_.orientation_margin) return std::nullopt;
  if (aligned.size() == 2 && !(best - orders[aligned[1]].pattern_score > 2 * config_.orientation_margin)) return std::nullopt;
  return aligned[0];
}

std::optional<int> MarkerFinder::pattern_turn(const GrayView& frame, const PlanarPose& pose) const {
  std::vector<MarkerDetection> turns(4);
  for (int k = 0; k < 4; ++k) {
    turns[static_cast<std::size_t>(k)].pose = {pose.x, pose.y, pose.heading + k * M_PI / 2};
    read_pattern(frame, turns[static_cast<std::size_t>(k)]);
  }
  const auto k = pattern_order(turns);
  if (!k) return std::nullopt;
  return static_cast<int>(*k);
}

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
    std::vector<MarkerDetection> fits;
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
      if (std::hypot(d.pose.x, d.pose.y) <= config_.pattern_max_range_m) read_pattern(frame, d);  // else not read
      fits.push_back(d);
    }
    if (const auto k = pattern_order(fits)) {
      fits = {fits[*k]};
      fits[0].oriented = true;
    }
    out.insert(out.end(), fits.begin(), fits.end());
  }
  return out;
}

MarkerFinder::HalfDark MarkerFinder::half_dark(const GrayView& frame, const PlanarPose& pose, double inset) const {
  HalfDark h;
  h.front = half_dark_fraction(frame, pose, Half::kFront, inset);
  h.rear = half_dark_fraction(frame, pose, Half::kRear, inset);
  h.left = half_dark_fraction(frame, pose, Half::kLeft, inset);
  h.right = half_dark_fraction(frame, pose, Half::kRight, inset);
  h.valid = h.front >= 0 && h.rear >= 0 && h.left >= 0 && h.right >= 0;
  return h;
}

std::vector<std::uint8_t> MarkerFinder::half_samples(const GrayView& frame, const PlanarPose& pose, Half half, int n_out,
                                                     int n_across, double inset) const {
  const TopMarker& m = geo_.marker();
  std::vector<std::uint8_t> g;
  const bool along = half == Half::kFront || half == Half::kRear;
  const double sign = half == Half::kFront || half == Half::kLeft ? 1.0 : -1.0;
  const double hx = m.length_m / 2 - inset, hy = m.width_m / 2 - inset;
  for (int i = 0; i < n_out; ++i)
    for (int j = 0; j < n_across; ++j) {
      // i: from the middle line out to the half's edge; j: across the half.
      const double out = (i + 0.5) / n_out, across = -1.0 + (j + 0.5) * 2.0 / n_across;
      const double x = along ? sign * out * hx : across * hx;
      const double y = along ? across * hy : sign * out * hy;
      const auto p = geo_.project(pose, {x, y});
      if (!p) continue;
      const int u = static_cast<int>(std::lround(p->x())), v = static_cast<int>(std::lround(p->y()));
      if (u < 0 || v < 0 || u >= frame.width || v >= frame.height) continue;
      g.push_back(frame.at(u, v));
    }
  return g;
}

double MarkerFinder::half_mean(const GrayView& frame, const PlanarPose& pose, Half half) const {
  const auto g = half_samples(frame, pose, half, 8, 12, kFrameInset);
  double sum = 0;
  for (std::uint8_t v : g) sum += v;
  return g.empty() ? -1 : sum / static_cast<double>(g.size());
}

double MarkerFinder::half_dark_fraction(const GrayView& frame, const PlanarPose& pose, Half half, double inset) const {
  constexpr int kOut = 16, kAcross = 24;
  auto g = half_samples(frame, pose, half, kOut, kAcross, inset);
  if (g.size() < kOut * kAcross) return -1;  // partly out of view
  // Black marks on white: darker than half the half's own white is a mark, whatever the
  // light and the lens's fall-off across the marker (the count needs no order).
  const auto k = static_cast<std::ptrdiff_t>(g.size() * 9 / 10);
  std::nth_element(g.begin(), g.begin() + k, g.end());
  const double limit = 0.5 * g[static_cast<std::size_t>(k)];
  int dark = 0;
  for (std::uint8_t v : g) dark += v < limit;
  return static_cast<double>(dark) / static_cast<double>(g.size());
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
    // The pattern's order stands; else the order nearest the guessed heading.
    const double dh = d.oriented ? 0.0 : std::abs(std::remainder(d.pose.heading - guess.heading, 2 * M_PI));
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
    const double front = half_mean(frame, d.pose, Half::kFront), rear = half_mean(frame, d.pose, Half::kRear);
    if (front < 0 || rear < 0) continue;
    d.front_contrast = rear - front;
    if (!d.oriented && d.front_contrast < config_.front_contrast * gain) continue;  // the pattern read already
    if (config_.body_max_std > 0) {
      const double spread = body_std(frame, d.pose);  // without a guess a body out of view is no Flo either
      if (spread < 0 || spread > config_.body_max_std) continue;
    }
    if (!best || d.size_error < best->size_error) best = d;
  }
  return best;
}

}  // namespace cleaning::vision
