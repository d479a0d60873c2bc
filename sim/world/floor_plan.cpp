#include "sim/world/floor_plan.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace cleaning::sim {

const char* obstacleName(ObstacleKind k) {
  switch (k) {
    case ObstacleKind::Wall: return "wall";
    case ObstacleKind::Cabinet: return "cabinet";
    case ObstacleKind::Equipment: return "equipment";
    case ObstacleKind::Book: return "book";
    case ObstacleKind::DeskLeg: return "desk leg";
    case ObstacleKind::DeskTop: return "desk top";
    case ObstacleKind::ChairLeg: return "chair leg";
    case ObstacleKind::ChairSeat: return "chair seat";
    case ObstacleKind::Pole: return "pole";
    case ObstacleKind::Cable: return "cable";
  }
  return "obstacle";
}

std::vector<cv::Point2d> StaticBox::corners() const {
  const double c = std::cos(heading), s = std::sin(heading), hx = size.x / 2, hy = size.y / 2;
  std::vector<cv::Point2d> out;
  for (auto [a, b] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
    out.emplace_back(center.x + c * a - s * b, center.y + s * a + c * b);
  return out;
}

namespace {
// Stands on the floor and blocks a robot's body (cables and table tops do not).
bool blocksFloor(ObstacleKind k) {
  return k != ObstacleKind::Cable && k != ObstacleKind::DeskTop && k != ObstacleKind::ChairSeat;
}

Vec2 local(const Vec2& c, double heading, double x, double y) {
  const double co = std::cos(heading), si = std::sin(heading);
  return {c.x + co * x - si * y, c.y + si * x + co * y};
}
}  // namespace

FloorPlan::FloorPlan(const Scenario& s, double resolution_m) : res_(resolution_m), x0_(s.xmin), y0_(s.ymin) {
  for (const auto& w : s.walls) {
    const double dx = w.to.x - w.from.x, dy = w.to.y - w.from.y, len = std::hypot(dx, dy);
    // Walls are extended by half their thickness so that corners close.
    boxes_.push_back({ObstacleKind::Wall, {(w.from.x + w.to.x) / 2, (w.from.y + w.to.y) / 2},
                      {len + w.thickness, w.thickness}, std::atan2(dy, dx), 0, w.height, 200, ""});
  }
  for (const auto& b : s.boxes) {
    ObstacleKind k = b.kind == "cabinet" ? ObstacleKind::Cabinet
                     : b.kind == "book"  ? ObstacleKind::Book
                                         : ObstacleKind::Equipment;
    boxes_.push_back({k, b.center, b.size, b.heading, b.z0, b.z0 + b.height, static_cast<uint8_t>(b.shade), b.where});
  }
  for (const auto& d : s.desks) {
    const double hx = d.size.x / 2 - 0.05, hy = d.size.y / 2 - 0.05;
    for (auto [a, b] : {std::pair{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}})
      cylinders_.push_back({ObstacleKind::DeskLeg, local(d.center, d.heading, a, b), d.leg_radius, 0,
                            d.height - d.top_thickness, 70, d.where});
    boxes_.push_back({ObstacleKind::DeskTop, d.center, d.size, d.heading, d.height - d.top_thickness, d.height, 165,
                      d.where});
  }
  for (const auto& c : s.chairs) {
    const double hx = c.size.x / 2 - 0.03, hy = c.size.y / 2 - 0.03;
    for (auto [a, b] : {std::pair{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}})
      cylinders_.push_back({ObstacleKind::ChairLeg, local(c.center, c.heading, a, b), c.leg_radius, 0,
                            c.seat_height - 0.04, 50, c.where});
    boxes_.push_back({ObstacleKind::ChairSeat, c.center, c.size, c.heading, c.seat_height - 0.04, c.seat_height, 80,
                      c.where});
    boxes_.push_back({ObstacleKind::ChairSeat, local(c.center, c.heading, -c.size.x / 2 + 0.02, 0), {0.04, c.size.y},
                      c.heading, c.seat_height, c.back_height, 75, c.where});
  }
  for (const auto& p : s.poles)
    cylinders_.push_back({ObstacleKind::Pole, p.center, p.radius, 0, p.height, 120, p.where});
  for (const auto& c : s.cables)
    for (size_t i = 0; i + 1 < c.points.size(); ++i) {
      const Vec2 a = c.points[i], b = c.points[i + 1];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      if (len < 1e-3) continue;
      boxes_.push_back({ObstacleKind::Cable, {(a.x + b.x) / 2, (a.y + b.y) / 2}, {len + c.width, c.width},
                        std::atan2(b.y - a.y, b.x - a.x), 0, c.height, 30, ""});
    }

  cols_ = static_cast<int>(std::ceil((s.xmax - s.xmin) / res_));
  rows_ = static_cast<int>(std::ceil((s.ymax - s.ymin) / res_));
  cv::Mat free(rows_, cols_, CV_8U, cv::Scalar(255)), nowall(rows_, cols_, CV_8U, cv::Scalar(255));
  auto toPx = [&](cv::Point2d p) {
    return cv::Point(static_cast<int>(std::lround((p.x - x0_) / res_ * 16)),
                     static_cast<int>(std::lround((p.y - y0_) / res_ * 16)));
  };
  auto fillBox = [&](cv::Mat& m, const std::vector<cv::Point2d>& corners) {
    std::vector<cv::Point> poly;
    for (const auto& c : corners) poly.push_back(toPx(c));
    cv::fillConvexPoly(m, poly, cv::Scalar(0), cv::LINE_8, 4);
  };
  for (const auto& b : boxes_) {
    if (!blocksFloor(b.kind)) continue;
    fillBox(free, b.corners());
    if (b.kind == ObstacleKind::Wall) fillBox(nowall, b.corners());
  }
  for (const auto& c : cylinders_)
    cv::circle(free, toPx({c.center.x, c.center.y}), static_cast<int>(std::lround(c.radius / res_ * 16)), cv::Scalar(0),
               cv::FILLED, cv::LINE_8, 4);
  const cv::Mat free_open = free.clone();  // with every door open
  for (const auto& d : s.doors) {  // a closed door is part of its wall
    const cv::Point2d a(d.hinge.x, d.hinge.y);
    const cv::Point2d b = a + cv::Point2d(std::cos(d.closed_heading), std::sin(d.closed_heading)) * d.width;
    StaticBox leaf{ObstacleKind::Wall, {(a.x + b.x) / 2, (a.y + b.y) / 2}, {d.width, d.thickness},
                   d.closed_heading, 0, d.height, 0, ""};
    fillBox(free, leaf.corners());
    fillBox(nowall, leaf.corners());
  }
  // The floor's edge counts as an obstacle so nothing is placed off it.
  cv::rectangle(free, cv::Rect(0, 0, cols_, rows_), cv::Scalar(0), 1);
  cv::rectangle(nowall, cv::Rect(0, 0, cols_, rows_), cv::Scalar(0), 1);
  cv::distanceTransform(free, clearance_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::distanceTransform(nowall, wall_distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  clearance_ *= res_;
  wall_distance_ *= res_;

  reachable_ = reachableFrom(s, free);
  through_doors_ = reachableFrom(s, free_open);
}

cv::Mat FloorPlan::reachableFrom(const Scenario& s, const cv::Mat& free) const {
  if (s.robots.empty()) return free.clone();
  int c = 0, r = 0;
  if (!cell(s.robots.front().pose.x, s.robots.front().pose.y, c, r) || !free.at<uint8_t>(r, c))
    return cv::Mat(rows_, cols_, CV_8U, cv::Scalar(0));
  cv::Mat mask(rows_ + 2, cols_ + 2, CV_8U, cv::Scalar(0));
  cv::Mat work = free.clone();
  cv::floodFill(work, mask, cv::Point(c, r), cv::Scalar(128), nullptr, cv::Scalar(0), cv::Scalar(0),
                4 | cv::FLOODFILL_MASK_ONLY | (255 << 8));
  return mask(cv::Rect(1, 1, cols_, rows_)).clone();
}

bool FloorPlan::cell(double x, double y, int& c, int& r) const {
  c = static_cast<int>(std::floor((x - x0_) / res_));
  r = static_cast<int>(std::floor((y - y0_) / res_));
  return c >= 0 && r >= 0 && c < cols_ && r < rows_;
}

double FloorPlan::clearance(double x, double y) const {
  int c, r;
  return cell(x, y, c, r) ? clearance_.at<float>(r, c) : 0.0;
}

double FloorPlan::wallDistance(double x, double y) const {
  int c, r;
  return cell(x, y, c, r) ? wall_distance_.at<float>(r, c) : 0.0;
}

bool FloorPlan::reachableThroughDoors(double x, double y) const {
  int c = 0, r = 0;
  return cell(x, y, c, r) && through_doors_.at<uint8_t>(r, c) != 0;
}

bool FloorPlan::reachable(double x, double y) const {
  int c, r;
  return cell(x, y, c, r) && reachable_.at<uint8_t>(r, c) != 0;
}

double FloorPlan::floorArea() const { return cv::countNonZero(reachable_) * res_ * res_; }

std::string obstacleLabel(ObstacleKind k, const std::string& where) {
  return where.empty() ? std::string(obstacleName(k)) : std::string(obstacleName(k)) + " at " + where;
}

std::string FloorPlan::obstacleAt(double x, double y, double margin) const {
  for (const auto& b : boxes_) {
    if (!blocksFloor(b.kind)) continue;
    const double c = std::cos(b.heading), s = std::sin(b.heading);
    const double lx = c * (x - b.center.x) + s * (y - b.center.y), ly = -s * (x - b.center.x) + c * (y - b.center.y);
    if (std::abs(lx) <= b.size.x / 2 + margin && std::abs(ly) <= b.size.y / 2 + margin)
      return obstacleLabel(b.kind, b.where);
  }
  for (const auto& cy : cylinders_)
    if (std::hypot(x - cy.center.x, y - cy.center.y) <= cy.radius + margin)
      return obstacleLabel(cy.kind, cy.where);
  return {};
}

}  // namespace cleaning::sim
