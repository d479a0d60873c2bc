// Tracking Flo's marker with the Kalman template network through changes of scale
// (1.0 m to 2.2 m), heading (+-30 degrees), lighting (to 60 % and back to 80 %) and one
// occluded template, and Flo's pose from the tracked points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <opencv2/imgproc.hpp>

#include "pal/core/error.hpp"
#include "synthetic.hpp"
#include "vision_server/sensing/flo_tracker.hpp"

namespace cleaning::vision {
namespace {

CameraModel camera() {
  CameraModel c = synth::joh_camera();
  c.tilt_rad = 0.25;   // looking further ahead, for Flo at up to several metres
  return c;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * v.size())))];
}

struct Truth {
  double x, y, heading, gain;
};

Truth truth_at(int f, int frames) {
  const double s = static_cast<double>(f) / (frames - 1);
  double gain = 1.0;
  if (f >= 40 && f < 60) gain = 1.0 - 0.4 * (f - 40) / 20.0;
  if (f >= 60) gain = 0.6;
  if (f >= 110) gain = 0.8;
  return {1.0 + 1.2 * s, 0.1 - 0.3 * s, 0.5 * std::sin(2 * M_PI * f / 100.0), gain};
}

TEST(FloTracker, FollowsTheMarkerThroughScaleHeadingLightAndOcclusion) {
  const CameraModel cam = camera();
  const MarkerModel marker;
  synth::Renderer renderer(cam);
  const synth::Floor carpet = synth::make_carpet(12.0, 0.004, 3);
  FloTracker tracker(cam, marker);
  constexpr int kFrames = 150, kOccluded = 6, kOccFrom = 60, kOccTo = 100;
  std::vector<double> point_err, occluded_err, pos_err, rel_err, head_err;
  int occluded_matched = 0;
  for (int f = 0; f < kFrames; ++f) {
    const Truth t = truth_at(f, kFrames);
    cv::Mat1f img = renderer.floor(carpet, {0.002 * f, 0});
    renderer.marker(img, marker, t.x, t.y, t.heading);
    const auto truth_px = tracker.expected_points(t.x, t.y, t.heading);
    if (f >= kOccFrom && f < kOccTo) {
      // Something grey in front of one side template (a cable, a hand).
      const Eigen::Vector2d p = *truth_px[kOccluded];
      cv::circle(img, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), 7, cv::Scalar(128), cv::FILLED);
    }
    synth::Shot shot;
    shot.gain = t.gain;
    shot.seed = 1000 + static_cast<unsigned>(f);
    const cv::Mat1b frame = renderer.finish(img, shot);
    if (f == 0) {
      tracker.initialise(GrayView::of(frame), t.x, t.y, t.heading);
      continue;
    }
    const FloPose pose = tracker.update(GrayView::of(frame));
    const auto& pts = tracker.network().points();
    for (int i = 0; i < MarkerModel::kPoints; ++i) {
      const double e = (pts[static_cast<std::size_t>(i)].position - *truth_px[static_cast<std::size_t>(i)]).norm();
      if (i == kOccluded && f >= kOccFrom && f < kOccTo) {
        occluded_err.push_back(e);
        occluded_matched += pts[static_cast<std::size_t>(i)].matched;
      } else {
        point_err.push_back(e);
      }
    }
    if (std::getenv("VISION_DEBUG")) {
      std::printf("f%3d:", f);
      for (int i = 0; i < MarkerModel::kPoints; ++i) {
        const auto& p = pts[static_cast<std::size_t>(i)];
        std::printf(" %5.1f%c%d", (p.position - *truth_px[static_cast<std::size_t>(i)]).norm(), p.matched ? '+' : '-', p.magnification);
      }
      std::printf(" | sad %.0f light %.2f\n", pts[0].sad_per_pixel, tracker.network().light_level());
    }
    ASSERT_TRUE(pose.valid) << "frame " << f;
    EXPECT_GE(pose.n_used, 4);
    const double dist = std::hypot(t.x, t.y);
    pos_err.push_back(std::hypot(pose.x - t.x, pose.y - t.y));
    rel_err.push_back(pos_err.back() / dist);
    head_err.push_back(std::abs(std::remainder(pose.heading - t.heading, 2 * M_PI)));
    EXPECT_GT(pose.cov(0, 0), 0);
  }
  std::printf("template error px: median %.2f p95 %.2f p99 %.2f max %.2f; occluded template: median %.2f max %.2f, matched in %d of %d frames\n",
              percentile(point_err, 0.5), percentile(point_err, 0.95), percentile(point_err, 0.99), percentile(point_err, 1.0),
              percentile(occluded_err, 0.5), percentile(occluded_err, 1.0), occluded_matched, kOccTo - kOccFrom);
  std::printf("pose: position error median %.3f m p95 %.3f m (relative p95 %.3f); heading error median %.2f deg p95 %.2f deg; "
              "light level %.2f\n",
              percentile(pos_err, 0.5), percentile(pos_err, 0.95), percentile(rel_err, 0.95),
              percentile(head_err, 0.5) * 180 / M_PI, percentile(head_err, 0.95) * 180 / M_PI, tracker.network().light_level());
  EXPECT_LT(percentile(point_err, 0.95), 1.5);
  // At 2 m the marker is 45 px wide and a side template's footprint reaches the corner:
  // brief excursions of a few pixels, which the network pulls back.
  EXPECT_LT(percentile(point_err, 0.99), 2.5);
  EXPECT_LT(percentile(point_err, 1.0), 6.0);
  EXPECT_LT(percentile(occluded_err, 1.0), 3.0);
  EXPECT_LT(occluded_matched, (kOccTo - kOccFrom) / 5) << "the occluder's matches should be gated out";
  EXPECT_LT(percentile(rel_err, 0.95), 0.03);
  EXPECT_LT(percentile(head_err, 0.95), 5.0 * M_PI / 180);
  EXPECT_NEAR(tracker.network().light_level(), 0.8, 0.06);
}

TEST(FloTracker, PoseFromExactPointsIsExact) {
  const FloTracker tracker(camera(), MarkerModel{});
  for (const auto& [x, y, h] : {std::tuple{0.8, 0.0, 0.0}, {2.0, 0.3, 0.6}, {3.5, -0.4, -0.9}}) {
    const auto e = tracker.expected_points(x, y, h);
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : e) pts.push_back(*p);
    // Four points are enough.
    std::vector<bool> use(10, false);
    use[0] = use[1] = use[2] = use[3] = true;
    const FloPose p = tracker.pose_from_points(pts, std::vector<Eigen::Matrix2d>(10, Eigen::Matrix2d::Identity()), use);
    ASSERT_TRUE(p.valid);
    EXPECT_NEAR(p.x, x, 1e-6);
    EXPECT_NEAR(p.y, y, 1e-6);
    EXPECT_NEAR(p.heading, h, 1e-6);
    EXPECT_LT(p.reprojection_rms_px, 1e-3);
    // The pose is less certain further away.
    EXPECT_GT(p.cov(0, 0), 0);
    std::vector<bool> three(10, false);
    three[0] = three[1] = three[2] = true;
    EXPECT_FALSE(tracker.pose_from_points(pts, std::vector<Eigen::Matrix2d>(10, Eigen::Matrix2d::Identity()), three).valid);
  }
}

TEST(FloTracker, InitialisingOffTheImageIsAnError) {
  FloTracker tracker(camera(), MarkerModel{});
  cv::Mat1b img(240, 320, std::uint8_t{100});
  EXPECT_THROW(tracker.initialise(GrayView::of(img), 1.0, 3.0, 0.0), pal::Error);
  EXPECT_THROW(tracker.update(GrayView::of(img)), pal::Error);
}

}  // namespace
}  // namespace cleaning::vision
