// Litter piles from real sim images: piles (clusters of the sim's litter particles) at
// known places, with furniture and a book about; the server's litter candidates against
// the true piles in view (centre in the image, within litter.max_range_m): precision and
// recall, a candidate matching a pile when its floor position is within 0.25 m of it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "tests/vision_server/accuracy/accuracy_common.hpp"
#include "vision_server/server/pipeline.hpp"

namespace cleaning::vision::simscene {
namespace {

TEST(LitterAccuracy, PilesFoundAgainstTruePilesInView) {
  SceneSpec s;
  s.seed = 9;
  s.room_w = 8, s.room_h = 9;
  s.boxes = {{6.3, 4.5, 0.8, 0.45, 0, 1.8, "cabinets"}, {1.5, 5.5, 0.7, 0.6, 20, 1.0, "equipment"},
             {3.2, 3.4, 0.25, 0.18, 30, 0.04, "books"}};
  s.piles = {{4.0, 2.2}, {4.6, 3.0}, {3.3, 2.6}, {4.2, 4.3}, {2.6, 4.2}, {5.4, 2.0}, {5.0, 5.6}, {3.0, 1.8}};
  struct JohPose {
    double x, y, deg;
  };
  const std::vector<JohPose> poses = {{4.0, 1.0, 90}, {3.5, 1.2, 70}, {4.6, 1.1, 110}, {4.0, 0.8, 80}, {3.0, 1.0, 60},
                                      {5.2, 1.0, 120}, {4.0, 1.6, 95}, {2.2, 2.5, 20}};
  int detections = 0, true_positive = 0, in_view = 0, found = 0;
  std::vector<double> err;
  for (const JohPose& jp : poses) {
    s.joh_x = jp.x, s.joh_y = jp.y, s.joh_heading_deg = jp.deg;
    auto w = make_world(s);
    const int joh = w->robotIndex("joh");
    const CameraModel cam = camera_of(*w, joh);
    PipelineConfig cfg;
    cfg.min_texture = 3.0;
    Pipeline p(cfg, calibration(4));
    p.set_camera(cam);
    const cv::Mat img = render(*w, joh);
    const FrameOutput out = p.on_frame(image_message(img));
    ASSERT_TRUE(out.litter);
    std::vector<Eigen::Vector2d> truth;
    for (const PileSpec& q : s.piles) {
      const Eigen::Vector2d r = to_robot(*w, joh, q.x, q.y);
      const auto px = cam.floor_to_image(r);
      if (r.norm() <= cfg.litter.max_range_m && px && px->x() >= 0 && px->y() >= 0 && px->x() < img.cols && px->y() < img.rows)
        truth.push_back(r);
    }
    std::vector<bool> hit(truth.size(), false);
    for (int i = 0; i < out.litter->n; ++i) {
      const Eigen::Vector2d d(out.litter->floor_x[static_cast<std::size_t>(i)], out.litter->floor_y[static_cast<std::size_t>(i)]);
      ++detections;
      int best = -1;
      for (std::size_t k = 0; k < truth.size(); ++k)
        if ((truth[k] - d).norm() < 0.25 && (best < 0 || (truth[k] - d).norm() < (truth[static_cast<std::size_t>(best)] - d).norm()))
          best = static_cast<int>(k);
      if (best >= 0) {
        ++true_positive;
        err.push_back((truth[static_cast<std::size_t>(best)] - d).norm());
        hit[static_cast<std::size_t>(best)] = true;
      }
    }
    in_view += static_cast<int>(truth.size());
    for (bool h : hit) found += h;
  }
  const double precision = static_cast<double>(true_positive) / std::max(1, detections);
  const double recall = static_cast<double>(found) / std::max(1, in_view);
  std::printf("litter over %zu views: %d piles in view, %d candidates; precision %.3f, recall %.3f; floor position error median "
              "%.3f m, p95 %.3f m\n",
              poses.size(), in_view, detections, precision, recall, percentile(err, 0.5), percentile(err, 0.95));
  EXPECT_GT(in_view, 20);
  // Measured: precision 1.0, recall 0.257, median error 0.043 m.
  EXPECT_GE(precision, 0.9);
  EXPECT_GE(recall, 0.2);
  EXPECT_LT(percentile(err, 0.5), 0.08);
}

}  // namespace
}  // namespace cleaning::vision::simscene

namespace cleaning::vision::simscene {
namespace {

using Ranges = std::array<double, 5>;
constexpr Ranges kRanges = {1.2, 1.6, 2.0, 2.4, 2.8};
// Where a look back stands (robots/joh pile.look_back.view_m): the camera's blind zone ends
// at 0.95 m, but a pile whose near half lies in it is cut by the image's bottom edge.
constexpr Ranges kNearRanges = {0.95, 1.05, 1.15, 1.25, 1.35};

// Piles found (a candidate within 0.25 m) of 12 views at each range: 0.3 rad left, ahead
// and right, from four places and headings; and the candidates that were no pile.
struct ByRange {
  Ranges range{};
  int found[5] = {}, views[5] = {}, other = 0;
};

ByRange recall_by_range(const PipelineConfig& cfg, const FreeSpaceCalibration& cal, int particles,
                        const Ranges& ranges = kRanges) {
  ByRange out;
  out.range = ranges;
  const double bearings[] = {-0.3, 0.0, 0.3};
  for (int i = 0; i < 5; ++i)
    for (double b : bearings)
      for (int k = 0; k < 4; ++k) {
        SceneSpec s;
        s.seed = 100 + static_cast<uint64_t>(k);
        s.room_w = 8, s.room_h = 8;
        s.joh_x = 3.55 + 0.3 * k, s.joh_y = 1.2, s.joh_heading_deg = 90 + 57.29578 * b + 3.0 * k;
        const double th = s.joh_heading_deg / 57.29578 - b, r = ranges[static_cast<std::size_t>(i)];
        // Spread as the sim's brush leaves a pile of this many particles.
        s.piles = {{s.joh_x + r * std::cos(th), s.joh_y + r * std::sin(th), particles, 0.06 * std::sqrt(particles / 50.0)}};
        auto w = make_world(s);
        const int joh = w->robotIndex("joh");
        Pipeline p(cfg, cal);
        p.set_camera(camera_of(*w, joh));
        const cv::Mat img = render(*w, joh);
        const FrameOutput o = p.on_frame(image_message(img));
        if (!o.litter) continue;
        const Eigen::Vector2d truth = to_robot(*w, joh, s.piles[0].x, s.piles[0].y);
        bool hit = false;
        for (int c = 0; c < o.litter->n; ++c) {
          const auto j = static_cast<std::size_t>(c);
          const Eigen::Vector2d d(o.litter->floor_x[j], o.litter->floor_y[j]);
          if ((truth - d).norm() < 0.25)
            hit = true;
          else
            ++out.other;
        }
        ++out.views[i];
        out.found[i] += hit;
      }
  return out;
}

void print(const char* what, int particles, const ByRange& r) {
  std::printf("%s, pile of %d particles:", what, particles);
  for (int i = 0; i < 5; ++i) std::printf("  %.2f m %d/%d", r.range[static_cast<std::size_t>(i)], r.found[i], r.views[i]);
  std::printf("  (%d candidates no pile)\n", r.other);
}

// Flo's piles as Joh meets them (45 to 86 particles), with the vision server's own
// configuration and calibration (config/vision_server.yaml), from 1.2 to 2.8 m. The flat
// cells above the floor (the room's walls at the horizon) count as carpet for the interest
// operator (litter.flat_neutral); with their own low values a pile beyond 2.2 m was never
// isolated. The grid (16 by 12 cells of 20 pixels) still loses a pile beyond about 2.5 m.
TEST(LitterAccuracy, FloSizedPilesByRange) {
  PipelineConfig cfg = server_config();
  const FreeSpaceCalibration cal = server_calibration();
  ASSERT_TRUE(cfg.litter.flat_neutral);
  const ByRange small = recall_by_range(cfg, cal, 45), large = recall_by_range(cfg, cal, 86);
  PipelineConfig own = cfg;
  own.litter.flat_neutral = false;
  const ByRange before = recall_by_range(own, cal, 86);
  print("flat cells neutral", 45, small);
  print("flat cells neutral", 86, large);
  print("flat cells their own values", 86, before);
  // Measured: 45 particles 8 9 8 0 0, 86 particles 11 10 12 7 0 (of 12); before 11 10 6 0 0.
  EXPECT_GE(small.found[1], 8);
  EXPECT_GE(small.found[2], 7);
  EXPECT_GE(large.found[2], 11);
  EXPECT_GE(large.found[3], 5);
  EXPECT_EQ(small.other + large.other, 0);
  EXPECT_LE(before.found[3], 1) << "the horizon no longer hides far piles: this test shows nothing";
}

// The same piles just beyond the blind zone, where GoToPile stands for a look back.
TEST(LitterAccuracy, FloSizedPilesNearTheBlindZone) {
  const PipelineConfig cfg = server_config();
  const FreeSpaceCalibration cal = server_calibration();
  const ByRange small = recall_by_range(cfg, cal, 45, kNearRanges), large = recall_by_range(cfg, cal, 86, kNearRanges);
  print("near the blind zone", 45, small);
  print("near the blind zone", 86, large);
  // Measured: 45 particles 0 6 8 8 12, 86 particles 0 10 12 11 12 (of 12).
  EXPECT_LE(small.found[0] + large.found[0], 2) << "the view's edge no longer cuts a pile at 0.95 m";
  EXPECT_GE(small.found[4], 11);
  EXPECT_GE(large.found[4], 11);
  EXPECT_EQ(small.other + large.other, 0);
}

}  // namespace
}  // namespace cleaning::vision::simscene
