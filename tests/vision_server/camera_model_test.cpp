// The camera model: image <-> floor round trips, distortion inversion, agreement with
// OpenCV's projection, YAML errors that name the file and key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <opencv2/calib3d.hpp>

#include "pal/core/error.hpp"
#include "tests/vision_server/synthetic.hpp"
#include "vision_server/sensing/camera_model.hpp"

namespace cleaning::vision {
namespace {

TEST(CameraModel, ImageToFloorAndBackRoundTrip) {
  const CameraModel c = synth::joh_camera();
  double worst = 0;
  for (int y = 0; y < c.height; y += 7)
    for (int x = 0; x < c.width; x += 7) {
      const auto f = c.image_to_floor({x, y});
      ASSERT_TRUE(f) << x << "," << y;  // tilted 0.5 rad down: the whole image is floor
      EXPECT_GT(f->x(), c.forward_m);
      const auto back = c.floor_to_image(*f);
      ASSERT_TRUE(back);
      worst = std::max(worst, (*back - Eigen::Vector2d(x, y)).norm());
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(CameraModel, GeometryMatchesTheMounting) {
  CameraModel c = synth::joh_camera();
  c.k1 = c.k2 = 0;
  // The principal point looks down at the tilt: it meets the floor at height / tan(tilt) ahead of the lens.
  const auto f = c.image_to_floor({c.cx, c.cy});
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->x(), c.forward_m + c.height_m / std::tan(c.tilt_rad), 1e-9);
  EXPECT_NEAR(f->y(), 0, 1e-9);
  // Left in the image is left of the robot (y > 0).
  EXPECT_GT(c.image_to_floor({10, c.cy})->y(), 0);
  // A point above the horizon has no floor.
  c.tilt_rad = 0.05;
  EXPECT_FALSE(c.image_to_floor({c.cx, 0}));
}

TEST(CameraModel, ProjectionAgreesWithOpenCv) {
  const CameraModel c = synth::joh_camera();
  std::vector<cv::Point3d> pts;
  std::vector<Eigen::Vector3d> robot;
  const Eigen::Matrix3d r = c.robot_from_camera();
  for (double x : {0.8, 1.5, 3.0})
    for (double y : {-0.5, 0.0, 0.4})
      for (double z : {0.0, 0.3}) {
        robot.emplace_back(x, y, z);
        const Eigen::Vector3d pc = r.transpose() * (robot.back() - c.lens_position());
        pts.emplace_back(pc.x(), pc.y(), pc.z());
      }
  std::vector<cv::Point2d> cv_px;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.camera_matrix(), c.distortion(), cv_px);
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const auto p = c.project(robot[i]);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->x(), cv_px[i].x, 1e-9);
    EXPECT_NEAR(p->y(), cv_px[i].y, 1e-9);
  }
}

TEST(CameraModel, YamlRoundTripAndErrors) {
  const CameraModel c = synth::joh_camera();
  const std::string path = std::string(CLEANING_BINARY_DIR) + "/camera_model_test.yaml";
  { std::ofstream(path) << c.to_yaml(); }
  const CameraModel d = CameraModel::load(path);
  EXPECT_EQ(d.width, c.width);
  EXPECT_DOUBLE_EQ(d.k1, c.k1);
  EXPECT_DOUBLE_EQ(d.tilt_rad, c.tilt_rad);
  EXPECT_DOUBLE_EQ(d.forward_m, c.forward_m);
  { std::ofstream(path) << "camera:\n  width: 320\n  height: 240\n  fx: -3\n"; }
  try {
    (void)CameraModel::load(path);
    FAIL();
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera.fy"), std::string::npos) << e.what();
  }
  std::string text = c.to_yaml();
  text.replace(text.find("fx: 300"), 7, "fx: -300");
  { std::ofstream(path) << text; }
  try {
    (void)CameraModel::load(path);
    FAIL();
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cleaning::vision
