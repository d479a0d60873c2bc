#pragma once
// The static laboratory as 2-D/3-D primitives (boxes and vertical cylinders) built from
// a scenario, plus rasters of the floor: distance to the nearest obstacle, distance to
// the nearest wall (the wall zone), and which floor the robots can reach.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/world/scenario.hpp"

namespace cleaning::sim {

enum class ObstacleKind : uint8_t { Wall, Cabinet, Equipment, Book, DeskLeg, DeskTop, ChairLeg, ChairSeat, Pole, Cable };

struct StaticBox {
  ObstacleKind kind;
  Vec2 center, size;  // size along the box's own x (heading) and y
  double heading = 0, z0 = 0, z1 = 1;
  uint8_t shade = 150;
  std::string where;
  std::vector<cv::Point2d> corners() const;  // counter-clockwise
};

struct StaticCylinder {
  ObstacleKind kind;
  Vec2 center;
  double radius = 0.02, z0 = 0, z1 = 1;
  uint8_t shade = 80;
  std::string where;
};

const char* obstacleName(ObstacleKind k);
// "desk leg at lab.yaml:39: key 'desks[0].center'" (the name alone without a scenario line).
std::string obstacleLabel(ObstacleKind k, const std::string& where);

class FloorPlan {
 public:
  explicit FloorPlan(const Scenario& s, double resolution_m = 0.01);

  const std::vector<StaticBox>& boxes() const { return boxes_; }
  const std::vector<StaticCylinder>& cylinders() const { return cylinders_; }

  // Distance (m) to the nearest obstacle standing on the floor (walls, closed doors,
  // legs, cabinets, equipment, books, poles; not cables or table tops). 0 inside one
  // and off the floor.
  double clearance(double x, double y) const;
  // Distance (m) to the nearest wall or closed door.
  double wallDistance(double x, double y) const;
  // On the floor connected to the first robot's start (or any free floor without robots).
  bool reachable(double x, double y) const;
  // The same with every door open: the floor a robot can get to while a door stands open
  // (the corridor behind the lab's), whose walls and corners are as real as the room's.
  bool reachableThroughDoors(double x, double y) const;
  // The obstacle whose footprint contains (x, y) grown by `margin`, or nullptr.
  std::string obstacleAt(double x, double y, double margin) const;

  double resolution() const { return res_; }
  double xmin() const { return x0_; }
  double ymin() const { return y0_; }
  double xmax() const { return x0_ + cols_ * res_; }
  double ymax() const { return y0_ + rows_ * res_; }
  double floorArea() const;  // reachable floor, m^2

 private:
  bool cell(double x, double y, int& c, int& r) const;
  cv::Mat reachableFrom(const Scenario& s, const cv::Mat& free) const;  // flood fill from the first robot
  std::vector<StaticBox> boxes_;
  std::vector<StaticCylinder> cylinders_;
  double res_, x0_, y0_;
  int cols_, rows_;
  cv::Mat clearance_, wall_distance_, reachable_, through_doors_;  // CV_32F metres, CV_32F metres, CV_8U, CV_8U
};

}  // namespace cleaning::sim
