// The top-down picture of the laboratory (map.png): floor, wall zone, walls and
// furniture, doors as they stand, people, litter by state, the robots and their paths.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sim/world/actors.hpp"
#include "sim/world/world_impl.hpp"

namespace cleaning::sim {

namespace {
const cv::Scalar kRobotColour[2] = {cv::Scalar(200, 90, 0), cv::Scalar(0, 150, 0)};  // Flo blue, Joh green

cv::Scalar boxColour(ObstacleKind k) {
  switch (k) {
    case ObstacleKind::Wall: return {40, 40, 40};
    case ObstacleKind::Cabinet: return {150, 160, 175};
    case ObstacleKind::Equipment: return {110, 100, 140};
    case ObstacleKind::Book: return {60, 110, 170};
    case ObstacleKind::DeskTop: return {120, 150, 190};
    case ObstacleKind::ChairSeat: return {150, 150, 150};
    case ObstacleKind::Cable: return {20, 50, 110};
    default: return {90, 90, 90};
  }
}
}  // namespace

cv::Mat World::renderMap(double ppm) const {
  const Impl& m = *impl_;
  const auto& s = m.scenario;
  const int header = 40, margin = 10;
  const int w = static_cast<int>(std::ceil((s.xmax - s.xmin) * ppm)) + 2 * margin;
  const int h = static_cast<int>(std::ceil((s.ymax - s.ymin) * ppm)) + 2 * margin + header;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(205, 205, 205));
  constexpr int kShift = 3;
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(((x - s.xmin) * ppm + margin) * (1 << kShift))),
                     static_cast<int>(std::lround(((s.ymax - y) * ppm + margin + header) * (1 << kShift))));
  };
  auto ipx = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - s.xmin) * ppm + margin)),
                     static_cast<int>(std::lround((s.ymax - y) * ppm + margin + header)));
  };
  // Floor (reachable), with the wall zone tinted.
  const FloorPlan& plan = *m.plan;
  const double zone = s.litter.wall_zone_m;
  for (int r = header + margin; r < h - margin; ++r) {
    auto* row = img.ptr<cv::Vec3b>(r);
    const double y = s.ymax - (r - header - margin + 0.5) / ppm;
    for (int c = margin; c < w - margin; ++c) {
      const double x = s.xmin + (c - margin + 0.5) / ppm;
      if (!plan.reachable(x, y)) continue;
      row[c] = plan.wallDistance(x, y) < zone ? cv::Vec3b(225, 238, 248) : cv::Vec3b(248, 248, 248);
    }
  }
  auto poly = [&](const std::vector<cv::Point2d>& pts, const cv::Scalar& colour, bool fill) {
    std::vector<cv::Point> p;
    for (const auto& q : pts) p.push_back(px(q.x, q.y));
    if (fill) {
      cv::fillConvexPoly(img, p, colour, cv::LINE_AA, kShift);
    } else {
      cv::polylines(img, std::vector<std::vector<cv::Point>>{p}, true, colour, 1, cv::LINE_AA, kShift);
    }
  };
  for (const auto& b : plan.boxes()) {
    const bool outline = b.kind == ObstacleKind::DeskTop || b.kind == ObstacleKind::ChairSeat;
    poly(b.corners(), boxColour(b.kind), !outline);
  }
  for (const auto& c : plan.cylinders())
    cv::circle(img, px(c.center.x, c.center.y), std::max(1 << kShift, static_cast<int>(c.radius * ppm * (1 << kShift))),
               cv::Scalar(70, 70, 70), cv::FILLED, cv::LINE_AA, kShift);
  const Truth truth = this->truth();
  for (size_t i = 0; i < s.doors.size(); ++i) {
    const auto& d = s.doors[i];
    const double a = d.closed_heading + d.swing * truth.doors[i].open;
    cv::line(img, px(d.hinge.x, d.hinge.y), px(d.hinge.x + std::cos(a) * d.width, d.hinge.y + std::sin(a) * d.width),
             cv::Scalar(30, 30, 170), std::max(2, static_cast<int>(d.thickness * ppm)), cv::LINE_AA, kShift);
  }
  // Litter by state.
  for (const auto& q : m.litter->particles()) {
    cv::Scalar col;
    switch (q.state) {
      case LitterState::Floor: col = q.wall_zone ? cv::Scalar(0, 120, 230) : cv::Scalar(0, 170, 220); break;
      case LitterState::InPile: col = cv::Scalar(20, 20, 220); break;
      case LitterState::InBrush: col = cv::Scalar(220, 120, 0); break;
      case LitterState::Vacuumed: continue;
    }
    cv::circle(img, px(q.x, q.y), 2 << kShift, col, cv::FILLED, cv::LINE_AA, kShift);
  }
  for (const auto& p : m.litter->piles())
    cv::circle(img, px(p.x, p.y), static_cast<int>(0.12 * ppm * (1 << kShift)),
               p.size > 0 ? cv::Scalar(20, 20, 220) : cv::Scalar(170, 170, 170), 1, cv::LINE_AA, kShift);
  // Paths, then the robots on top.
  for (size_t i = 0; i < m.robots.size(); ++i) {
    const RobotRt& r = m.robots[i];
    std::vector<cv::Point> path;
    for (const auto& p : r.path) path.push_back(px(p.x, p.y));
    path.push_back(px(truth.robots[i].pose.x, truth.robots[i].pose.y));
    const cv::Scalar col = kRobotColour[r.spec.kind == RobotKind::Flo ? 0 : 1];
    cv::polylines(img, std::vector<std::vector<cv::Point>>{path}, false, col * 0.6 + cv::Scalar(100, 100, 100), 1,
                  cv::LINE_AA, kShift);
  }
  for (size_t i = 0; i < m.robots.size(); ++i) {
    const RobotRt& r = m.robots[i];
    const Pose2 p = truth.robots[i].pose;
    const double c = std::cos(p.theta), sn = std::sin(p.theta), hx = r.spec.length / 2, hy = r.spec.width / 2;
    std::vector<cv::Point2d> body;
    for (auto [a, b] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
      body.emplace_back(p.x + c * a - sn * b, p.y + sn * a + c * b);
    const cv::Scalar col = kRobotColour[r.spec.kind == RobotKind::Flo ? 0 : 1];
    poly(body, col, true);
    cv::line(img, px(p.x, p.y), px(p.x + c * hx * 1.3, p.y + sn * hx * 1.3), cv::Scalar(255, 255, 255), 2, cv::LINE_AA,
             kShift);
    cv::putText(img, r.spec.name, ipx(p.x + 0.25, p.y + 0.25), cv::FONT_HERSHEY_SIMPLEX, 0.45, col, 1, cv::LINE_AA);
  }
  for (const auto& person : truth.people) {
    cv::circle(img, px(person.pose.x, person.pose.y), static_cast<int>(0.22 * ppm * (1 << kShift)),
               cv::Scalar(170, 40, 170), 2, cv::LINE_AA, kShift);
    cv::putText(img, person.name, ipx(person.pose.x + 0.25, person.pose.y - 0.1), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(170, 40, 170), 1, cv::LINE_AA);
  }
  const Metrics mt = metrics();
  char line1[160], line2[160];
  std::snprintf(line1, sizeof line1, "%s  t=%.1f s   litter %d: floor %d, in brush %d, in piles %d, vacuumed %d", s.name.c_str(),
                truth.t, mt.litter.initial, mt.litter.on_floor, mt.litter.in_brush, mt.litter.in_piles, mt.litter.vacuumed);
  std::snprintf(line2, sizeof line2, "wall zone on floor %d/%d   (blue Flo, green Joh, purple people)",
                mt.litter.wall_zone_on_floor, mt.litter.wall_zone_initial);
  cv::putText(img, line1, {margin, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, line2, {margin, 33}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return img;
}

}  // namespace cleaning::sim
