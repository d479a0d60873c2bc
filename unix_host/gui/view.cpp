#include "unix_host/gui/view.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

namespace unix_host {

namespace {
constexpr int kMargin = 10;
const cv::Scalar kText(30, 30, 30);
cv::Scalar litter_colour(int8_t state) {
  switch (state) {
    case cleaning::sim_litter_t::FLOOR: return {40, 90, 160};      // brown-ish
    case cleaning::sim_litter_t::IN_BRUSH: return {200, 120, 0};   // blue: with Flo
    case cleaning::sim_litter_t::IN_PILE: return {0, 0, 220};      // red: a pile for Joh
    default: return {0, 180, 0};
  }
}
}  // namespace

LiveView::LiveView(const cleaning::sim::Scenario& s, double ppm) : scenario_(s), ppm_(ppm) {
  const int w = static_cast<int>(std::ceil((s.xmax - s.xmin) * ppm)) + 2 * kMargin;
  const int h = static_cast<int>(std::ceil((s.ymax - s.ymin) * ppm)) + 2 * kMargin;
  background_ = cv::Mat(h, w, CV_8UC3, cv::Scalar(205, 205, 205));
  const cleaning::sim::FloorPlan plan(s, 0.02);
  for (int r = kMargin; r < h - kMargin; ++r) {
    auto* row = background_.ptr<cv::Vec3b>(r);
    const double y = s.ymax - (r - kMargin + 0.5) / ppm;
    for (int c = kMargin; c < w - kMargin; ++c) {
      const double x = s.xmin + (c - kMargin + 0.5) / ppm;
      if (!plan.reachable(x, y)) continue;
      row[c] = plan.wallDistance(x, y) < s.litter.wall_zone_m ? cv::Vec3b(225, 238, 248) : cv::Vec3b(248, 248, 248);
    }
  }
  for (const auto& b : plan.boxes()) {
    std::vector<cv::Point> pts;
    for (const auto& q : b.corners()) pts.push_back(px(q.x, q.y));
    const bool top = b.kind == cleaning::sim::ObstacleKind::DeskTop || b.kind == cleaning::sim::ObstacleKind::ChairSeat;
    if (top) cv::polylines(background_, pts, true, cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
    else cv::fillConvexPoly(background_, pts, cv::Scalar(b.shade, b.shade, b.shade), cv::LINE_AA);
  }
  for (const auto& c : plan.cylinders())
    cv::circle(background_, px(c.center.x, c.center.y), std::max(2, static_cast<int>(c.radius * ppm)),
               cv::Scalar(c.shade, c.shade, c.shade), cv::FILLED, cv::LINE_AA);
}

cv::Point LiveView::px(double x, double y) const {
  return {static_cast<int>(std::lround((x - scenario_.xmin) * ppm_ + kMargin)),
          static_cast<int>(std::lround((scenario_.ymax - y) * ppm_ + kMargin))};
}

void LiveView::on_truth(const cleaning::sim_truth_t& m) {
  truth_ = m;
  have_truth_ = true;
  for (const auto& r : m.robots) {
    auto& t = trails_[r.name];
    const cv::Point p = px(r.pose.x, r.pose.y);
    if (t.empty() || cv::norm(t.back() - p) >= 2) t.push_back(p);
    if (t.size() > 20000) t.erase(t.begin(), t.begin() + 10000);
  }
}

cv::Mat LiveView::render() const {
  cv::Mat map = background_.clone();
  if (have_litter_)
    for (int i = 0; i < litter_.n; ++i) {
      if (litter_.state[static_cast<size_t>(i)] == cleaning::sim_litter_t::VACUUMED) continue;
      cv::circle(map, px(litter_.x[static_cast<size_t>(i)], litter_.y[static_cast<size_t>(i)]), 2,
                 litter_colour(litter_.state[static_cast<size_t>(i)]), cv::FILLED);
    }
  if (have_truth_) {
    for (const auto& [name, t] : trails_)
      cv::polylines(map, t, false, name == "flo" ? cv::Scalar(200, 140, 60) : cv::Scalar(60, 160, 60), 1, cv::LINE_AA);
    for (const auto& p : truth_.people) {
      cv::circle(map, px(p.pose.x, p.pose.y), static_cast<int>(0.2 * ppm_), cv::Scalar(90, 90, 200), 2, cv::LINE_AA);
    }
    for (const auto& r : truth_.robots) {
      const cv::Point c = px(r.pose.x, r.pose.y);
      const cv::Scalar col = r.name == "flo" ? cv::Scalar(200, 100, 0) : cv::Scalar(0, 140, 0);
      cv::circle(map, c, static_cast<int>(0.2 * ppm_), col, 2, cv::LINE_AA);
      const cv::Point h = px(r.pose.x + 0.3 * std::cos(r.pose.theta), r.pose.y + 0.3 * std::sin(r.pose.theta));
      cv::line(map, c, h, col, 2, cv::LINE_AA);
      cv::putText(map, r.name, c + cv::Point(12, -12), cv::FONT_HERSHEY_SIMPLEX, 0.45, col, 1, cv::LINE_AA);
    }
  }
  cv::Mat img(std::max(map.rows, 480), map.cols + panel_w_, CV_8UC3, cv::Scalar(240, 240, 240));
  map.copyTo(img(cv::Rect(0, 0, map.cols, map.rows)));
  draw_panel(img);
  return img;
}

void LiveView::draw_panel(cv::Mat& img) const {
  const int x0 = img.cols - panel_w_ + 10;
  int y = 22;
  auto line = [&](const std::string& s, double scale = 0.45, cv::Scalar col = kText) {
    cv::putText(img, s, {x0, y}, cv::FONT_HERSHEY_SIMPLEX, scale, col, 1, cv::LINE_AA);
    y += static_cast<int>(34 * scale + 4);
  };
  line(fmt::format("{}  t = {:.1f} s", scenario_.name, have_clock_ ? clock_.sim_utime * 1e-6 : 0.0), 0.55);
  if (have_metrics_)
    line(fmt::format("litter {} | floor {} brush {} piles {} vacuumed {}", metrics_.initial, metrics_.on_floor,
                     metrics_.in_brush, metrics_.in_piles, metrics_.vacuumed), 0.4);
  y += 6;
  for (const auto& [robot, a] : abba_) {
    line(fmt::format("{}: {}  (theta {:.1f})", robot, a.active.empty() ? "-" : a.active, a.theta), 0.5);
    std::vector<std::pair<double, std::string>> top;
    for (int i = 0; i < a.n_cm; ++i) top.emplace_back(a.activation[static_cast<size_t>(i)], a.cm[static_cast<size_t>(i)]);
    std::sort(top.rbegin(), top.rend());
    for (size_t i = 0; i < std::min<size_t>(top.size(), 5); ++i) {
      const int w = static_cast<int>(std::min(150.0, top[i].first * 2.0));
      cv::rectangle(img, {x0 + 150, y - 10}, {x0 + 150 + w, y - 1}, cv::Scalar(180, 130, 60), cv::FILLED);
      line(fmt::format("  {} {:.1f}", top[i].second, top[i].first), 0.38);
    }
    y += 4;
  }
  y += 6;
  line("processes", 0.5);
  for (const auto& [name, h] : health_) {
    const cv::Scalar col = h.state == "running" ? cv::Scalar(0, 120, 0) : cv::Scalar(0, 0, 190);
    line(fmt::format("  {:14s} {}{}", name, h.state, h.decode_errors ? fmt::format(" ({} bad msgs)", h.decode_errors) : ""),
         0.38, col);
  }
}

}  // namespace unix_host
