// Joh's camera: the model's projections are consistent, and a rendered image of a known
// scene has Flo's marker and a litter pile where the model puts them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

// Saves an image for a person to look at when CLEANING_SIM_LOOK names a folder.
void look(const std::string& name, const cv::Mat& img) {
  if (const char* dir = std::getenv("CLEANING_SIM_LOOK")) {
    std::filesystem::create_directories(dir);
    cv::imwrite(std::string(dir) + "/" + name, img);
  }
}

TEST(CameraModel, FloorPointsRoundTripThroughTheImage) {
  const CameraModel m;
  for (double x : {0.8, 1.5, 3.0})
    for (double y : {-0.6, 0.0, 0.4}) {
      const auto px = m.projectRobotPoint({x, y, 0});
      ASSERT_TRUE(px.has_value());
      const auto back = m.pixelToFloor(px->x(), px->y());
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->x(), x, 1e-6);
      EXPECT_NEAR(back->y(), y, 1e-6);
    }
  // Straight ahead on the floor projects onto the image's vertical centre line, and a
  // point to the left to the left of it.
  EXPECT_NEAR(m.projectRobotPoint({2.0, 0, 0})->x(), m.cx, 1e-9);
  EXPECT_LT(m.projectRobotPoint({2.0, 0.3, 0})->x(), m.cx);
  // The optical axis meets the floor at height / tan(tilt) ahead of the lens.
  const auto c = m.pixelToFloor(m.cx, m.cy);
  EXPECT_NEAR(c->x(), m.forward_m + m.height_m / std::tan(m.tilt_rad), 1e-9);
  EXPECT_FALSE(m.projectRobotPoint({-1.0, 0, 0}).has_value());  // behind the lens
  const Eigen::Vector2d xd(0.4, -0.3);
  EXPECT_NEAR((m.distortNormalized(m.undistortNormalized(xd)) - xd).norm(), 0.0, 1e-9);
}

struct KnownScene {
  // Joh at (1, 3) facing east; Flo 1.6 m ahead facing east; a clump of 30 litter
  // particles 1 m ahead and 0.4 m to the right.
  static Scenario make(const std::string& lighting = "") {
    std::string pts = "litter:\n  points: [";
    for (int i = 0; i < 30; ++i) {
      const double r = 0.04 * std::sqrt((i + 0.5) / 30.0), a = i * 2.39996;
      pts += (i ? ", [" : "[") + std::to_string(2.0 + r * std::cos(a)) + ", " + std::to_string(2.6 + r * std::sin(a)) + "]";
    }
    pts += "]\n";
    return test::room(6, pts + lighting +
                             "robots:\n  - {name: joh, kind: joh, pose: [1, 3, 0]}\n"
                             "  - {name: flo, kind: flo, pose: [2.6, 3, 0]}\n");
  }
};

// Where a world point appears in Joh's image, by the published camera model.
cv::Point2d projectWorld(const World& w, int joh, double x, double y, double z) {
  const Pose2 p = w.truth().robots[static_cast<size_t>(joh)].pose;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  const Eigen::Vector3d r(c * (x - p.x) + s * (y - p.y), -s * (x - p.x) + c * (y - p.y), z);
  const auto px = w.cameraModel(joh).projectRobotPoint(r);
  if (!px) throw std::runtime_error("behind the camera");
  return {px->x(), px->y()};
}

uint8_t at(const cv::Mat& img, cv::Point2d p) { return img.at<uint8_t>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x))); }

TEST(CameraImage, MarkerAndPileAppearWhereTheModelPutsThem) {
  World w(KnownScene::make());
  const int joh = w.robotIndex("joh"), flo = w.robotIndex("flo");
  w.advance(0.3);
  cv::Mat img;
  w.renderCamera(joh, img);
  look("camera_known_scene.png", img);
  ASSERT_EQ(img.cols, 320);
  ASSERT_EQ(img.rows, 240);
  ASSERT_EQ(img.type(), CV_8U);

  // The marker on Flo's top: white in the middle, a black frame along its sides.
  const Pose2 f = w.truth().robots[static_cast<size_t>(flo)].pose;
  const MarkerGeometry& mk = *w.marker(flo);
  auto onFlo = [&](double a, double b) {
    return projectWorld(w, joh, f.x + std::cos(f.theta) * a - std::sin(f.theta) * b,
                        f.y + std::sin(f.theta) * a + std::cos(f.theta) * b, mk.height_m);
  };
  const double band = 0.12 * std::min(mk.length_m, mk.width_m);  // frame thickness
  EXPECT_GT(at(img, onFlo(0, 0)), 170);
  EXPECT_GT(at(img, onFlo(0, mk.width_m / 4)), 170);
  EXPECT_GT(at(img, onFlo(0, -mk.width_m / 4)), 170);
  EXPECT_LT(at(img, onFlo(0, mk.width_m / 2 - band / 2)), 80);
  EXPECT_LT(at(img, onFlo(0, -mk.width_m / 2 + band / 2)), 80);
  // Its corners: the bright interior lies between them.
  const cv::Point2d fl = onFlo(mk.length_m / 2, mk.width_m / 2), fr = onFlo(mk.length_m / 2, -mk.width_m / 2);
  const cv::Point2d rl = onFlo(-mk.length_m / 2, mk.width_m / 2), rr = onFlo(-mk.length_m / 2, -mk.width_m / 2);
  EXPECT_LT(fl.x, fr.x);  // seen from behind, Flo's left is on the image's left
  EXPECT_LT(fl.y, rl.y);  // and its front is farther, higher in the image
  double sx = 0, sy = 0, n = 0;
  const cv::Rect box = cv::Rect(cv::Point(static_cast<int>(std::min(rl.x, fl.x)), static_cast<int>(fl.y)),
                                cv::Point(static_cast<int>(std::max(rr.x, fr.x)) + 1, static_cast<int>(rl.y) + 1));
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u)
      if (img.at<uint8_t>(v, u) > 170) sx += u, sy += v, ++n;
  const cv::Point2d centre = onFlo(0, 0);
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sx / n, centre.x, 3.0);
  EXPECT_NEAR(sy / n, centre.y, 3.0);

  // The pile: a bright blob on the carpet centred where the model projects it.
  const cv::Point2d pile = projectWorld(w, joh, 2.0, 2.6, 0.0);
  const cv::Rect win(static_cast<int>(pile.x) - 20, static_cast<int>(pile.y) - 20, 41, 41);
  ASSERT_TRUE((win & cv::Rect(0, 0, img.cols, img.rows)) == win);
  const cv::Mat patch = img(win);
  const double carpet = cv::mean(img(cv::Rect(win.x - 45, win.y, 41, 41)))[0];
  double px = 0, py = 0, m = 0;
  for (int v = 0; v < patch.rows; ++v)
    for (int u = 0; u < patch.cols; ++u)
      if (patch.at<uint8_t>(v, u) > carpet + 60) px += u + win.x, py += v + win.y, ++m;
  ASSERT_GT(m, 30);
  EXPECT_NEAR(px / m, pile.x, 2.5);
  EXPECT_NEAR(py / m, pile.y, 2.5);
}

TEST(CameraImage, LightingScalesBrightness) {
  World w(KnownScene::make("lighting: {keys: [[0, 1.0], [1, 0.5]]}\n"));
  const int joh = w.robotIndex("joh");
  cv::Mat bright, dim;
  w.renderCamera(joh, bright);
  w.advance(1.0);
  w.renderCamera(joh, dim);
  look("camera_dim.png", dim);
  EXPECT_NEAR(cv::mean(dim)[0] / cv::mean(bright)[0], 0.5, 0.03);
}

TEST(CameraImage, VignettingDarkensCornersAndNoiseVaries) {
  World w(test::room(6, "robots:\n  - {name: joh, kind: joh, pose: [1, 3, 0]}\n"));
  cv::Mat a, b;
  w.renderCamera(0, a);
  w.renderCamera(0, b);
  const double centre = cv::mean(a(cv::Rect(140, 100, 40, 40)))[0];
  const double corner = cv::mean(a(cv::Rect(0, 200, 40, 40)))[0];
  EXPECT_LT(corner, centre * 0.85);
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  EXPECT_GT(cv::mean(diff)[0], 0.5);  // sensor noise differs frame to frame
  EXPECT_LT(cv::mean(diff)[0], 5.0);
}

TEST(CameraImage, LabViewsForAPersonToLookAt) {
  World w(loadScenario(test::scenarioPath("lab.yaml")));
  const int joh = w.robotIndex("joh"), flo = w.robotIndex("flo");
  cv::Mat img;
  w.renderCamera(joh, img);
  look("camera_lab_start.png", img);
  // Turn Joh towards Flo and look again after a while.
  w.setWheelCommand(joh, 2.0, -2.0);
  w.setWheelCommand(flo, 4.0, 4.0);
  w.advance(2.0);
  w.setWheelCommand(joh, 0, 0);
  w.advance(1.0);
  w.renderCamera(joh, img);
  look("camera_lab_turned.png", img);
  EXPECT_GT(cv::mean(img)[0], 30.0);
  EXPECT_LT(cv::mean(img)[0], 220.0);
  look("map_lab.png", w.renderMap());
}

}  // namespace
}  // namespace cleaning::sim
