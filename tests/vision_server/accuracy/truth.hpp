#pragma once
// What Joh's camera truly sees, from the sim's geometry: for a pixel, whether its ray
// reaches the carpet before any obstacle (walls, furniture, the other robot), by exact
// ray-box and ray-cylinder intersection; and per grid cell, the fraction of such pixels.
#include <opencv2/core.hpp>

#include "sim/world/world.hpp"
#include "vision_server/sensing/camera_model.hpp"
#include "vision_server/sensing/carpet_grid.hpp"

namespace cleaning::vision::simscene {

class FloorTruth {
 public:
  FloorTruth(const sim::World& world, int camera_robot);
  // True when pixel (u, v) sees the floor (carpet) first.
  bool sees_floor(double u, double v) const;
  // rows x cols: the fraction of each cell's sample pixels (n x n per cell) that see carpet.
  cv::Mat1f cell_fraction(const GridGeometry& g, int n = 5) const;

 private:
  struct Box {
    double cx, cy, c, s, hx, hy, z0, z1;
  };
  struct Cyl {
    double x, y, r, z0, z1;
  };
  CameraModel cam_;
  double px_, py_, pth_;  // the camera robot's pose
  std::vector<Box> boxes_;
  std::vector<Cyl> cyls_;
};

}  // namespace cleaning::vision::simscene
