// The top-down map: walls, litter, robots and paths are drawn where they are.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

TEST(Map, DrawsWallsLitterRobotsAndPaths) {
  World w(test::room(5, "litter:\n  points: [[2.5, 4.0]]\n"
                        "robots:\n  - {name: flo, kind: flo, pose: [1, 1, 0]}\n"
                        "  - {name: joh, kind: joh, pose: [3, 3, 0]}\n"));
  w.setWheelCommand(0, 6, 6);
  w.advance(4.0);
  const double ppm = 50;
  const cv::Mat m = w.renderMap(ppm);
  ASSERT_EQ(m.type(), CV_8UC3);
  // Layout: 10 px margin, 40 px header, y up.
  auto px = [&](double x, double y) { return m.at<cv::Vec3b>(static_cast<int>((5 - y) * ppm + 50), static_cast<int>(x * ppm + 10)); };
  EXPECT_LT(px(0.0, 2.5)[0], 60);  // the west wall is dark
  EXPECT_GT(px(2.5, 2.0)[0], 240);  // open floor is light
  const cv::Vec3b litter = px(2.5, 4.0);
  EXPECT_GT(litter[2], 150);  // orange-ish dot
  EXPECT_LT(litter[0], 80);
  const Pose2 flo = w.truth().robots[0].pose;
  const cv::Vec3b f = px(flo.x - 0.1, flo.y + 0.1);
  EXPECT_GT(f[0], 150);  // Flo is blue
  EXPECT_LT(f[2], 60);
  const cv::Vec3b j = px(3.0 - 0.1, 3.1);
  EXPECT_GT(j[1], 120);  // Joh is green
  EXPECT_LT(j[0], 60);
  const cv::Vec3b path = px(1.5, 1.0);  // Flo's path behind it
  EXPECT_LT(path[2], 200);
  EXPECT_GE(w.path(0).size(), 30u);

  const std::string file = std::filesystem::temp_directory_path() / "sim_world_map_test.png";
  w.writeMap(file, ppm);
  EXPECT_EQ(cv::imread(file).size(), m.size());
  std::filesystem::remove(file);
  EXPECT_THROW(w.writeMap("/nonexistent/dir/map.png"), std::runtime_error);
}

TEST(Metrics, DistanceAndCoverage) {
  World w(test::room(6, "robots:\n  - {name: flo, kind: flo, pose: [1, 3, 0]}\n"));
  w.setWheelCommand(0, 6, 6);
  w.advance(5.0);
  const auto m = w.metrics();
  const double d = w.truth().robots[0].pose.x - 1.0;
  EXPECT_NEAR(m.robots[0].distance_m, d, 0.01);
  // The body (0.4 x 0.36) swept a strip of about (d + 0.4) x 0.36, on 2 cm cells.
  EXPECT_NEAR(m.robots[0].coverage_m2, (d + 0.4) * 0.36, 0.04);
  EXPECT_EQ(m.robots[0].collisions, 0);
}

}  // namespace
}  // namespace cleaning::sim
