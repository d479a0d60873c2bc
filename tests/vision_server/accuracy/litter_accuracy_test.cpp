// Litter piles from real sim images: piles (clusters of the sim's litter particles) at
// known places, with furniture and a book about; the server's litter candidates against
// the true piles in view (centre in the image, within litter.max_range_m): precision and
// recall, a candidate matching a pile when its floor position is within 0.25 m of it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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
  // Measured: precision 1.0, recall 0.229, median error 0.041 m (the default config: the mean grey
  // colour test, the crossing at zero; 0.257 while the grid's light was the frame's mean).
  EXPECT_GE(precision, 0.9);
  EXPECT_GE(recall, 0.2);
  EXPECT_LT(percentile(err, 0.5), 0.08);
}

}  // namespace
}  // namespace cleaning::vision::simscene

namespace cleaning::vision::simscene {
namespace {

// Joh's first frame of scene `s` through a fresh pipeline, and the scene's first pile in Joh's frame.
std::pair<FrameOutput, Eigen::Vector2d> first_frame(const SceneSpec& s, const PipelineConfig& cfg, const FreeSpaceCalibration& cal) {
  auto w = make_world(s);
  const int joh = w->robotIndex("joh");
  Pipeline p(cfg, cal);
  p.set_camera(camera_of(*w, joh));
  return {p.on_frame(image_message(render(*w, joh))), to_robot(*w, joh, s.piles[0].x, s.piles[0].y)};
}

using Ranges = std::array<double, 5>;
constexpr Ranges kRanges = {1.2, 1.6, 2.0, 2.4, 2.8};
// Where a look back stands (robots/joh pile.look_back.view_m): the camera's blind zone ends
// at 0.95 m, but a pile whose near half lies in it is cut by the image's bottom edge.
constexpr Ranges kNearRanges = {0.95, 1.05, 1.15, 1.25, 1.35};

// Piles found (a candidate within 0.25 m) of 12 views at each range: 0.3 rad left, ahead
// and right, from four places and headings; and the candidates that were no pile.
struct ByRange {
  Ranges range{};
  int found[5] = {}, views[5] = {}, off = 0, other = 0;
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
        const auto [o, truth] = first_frame(s, cfg, cal);
        if (!o.litter) continue;
        bool hit = false;
        for (int c = 0; c < o.litter->n; ++c) {
          const auto j = static_cast<std::size_t>(c);
          const Eigen::Vector2d d(o.litter->floor_x[j], o.litter->floor_y[j]);
          if ((truth - d).norm() < 0.25) {
            hit = true;
          } else if ((truth - d).norm() < 0.4) {
            ++out.off;  // the pile, placed a little beyond it (the coarse grid's centroid, far off)
          } else {
            ++out.other;
            if (std::getenv("VISION_DEBUG"))
              std::printf("    other: range %.2f bearing %.2f seed %d: candidate (%.2f, %.2f) strength %.2f, pile (%.2f, %.2f)\n", r, b,
                          k, d.x(), d.y(), o.litter->strength[j], truth.x(), truth.y());
          }
        }
        ++out.views[i];
        out.found[i] += hit;
      }
  return out;
}

void print(const char* what, int particles, const ByRange& r) {
  std::printf("%s, pile of %d particles:", what, particles);
  for (int i = 0; i < 5; ++i) std::printf("  %.2f m %d/%d", r.range[static_cast<std::size_t>(i)], r.found[i], r.views[i]);
  std::printf("  (%d candidates 0.25-0.4 m off the pile, %d no pile)\n", r.off, r.other);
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
  // Measured: 45 particles 11 10 11 3 0, 86 particles 12 12 12 11 0 (of 12), 5 candidates 0.25-0.3 m
  // beyond piles at 2.4 m; with the flat cells' own values 12 12 12 7 0. (Until the grid's light was measured on the
  // floor and the crossing taken at a tenth of the peak: 8 9 8 0 0, 11 10 12 7 0; before 11 10 6 0 0.)
  EXPECT_GE(small.found[1], 9);
  EXPECT_GE(small.found[2], 10);
  EXPECT_GE(small.found[3], 2);
  EXPECT_GE(large.found[2], 12);
  EXPECT_GE(large.found[3], 10);
  EXPECT_EQ(small.other + large.other, 0);
  EXPECT_LT(before.found[3], large.found[3]) << "the horizon no longer hides far piles: this test shows nothing";
}

// The same piles just beyond the blind zone, where GoToPile stands for a look back.
TEST(LitterAccuracy, FloSizedPilesNearTheBlindZone) {
  const PipelineConfig cfg = server_config();
  const FreeSpaceCalibration cal = server_calibration();
  const ByRange small = recall_by_range(cfg, cal, 45, kNearRanges), large = recall_by_range(cfg, cal, 86, kNearRanges);
  print("near the blind zone", 45, small);
  print("near the blind zone", 86, large);
  // Measured: 45 particles 0 12 12 9 11, 86 particles 0 12 12 12 12 (of 12); before the light was
  // measured on the floor and the crossing at a tenth of the peak, 0 6 8 8 12 and 0 10 12 11 12.
  EXPECT_LE(small.found[0] + large.found[0], 2) << "the view's edge no longer cuts a pile at 0.95 m";
  EXPECT_GE(small.found[1], 10);
  EXPECT_GE(small.found[4], 11);
  EXPECT_GE(large.found[4], 11);
  EXPECT_EQ(small.other + large.other, 0);
}

}  // namespace
}  // namespace cleaning::vision::simscene

namespace cleaning::vision::simscene {
namespace {

// Flo's piles lie 0.62 m from a wall, and Joh meets them facing the wall, often under the
// dimmed lights (the lab's 0.6). There the frame's mean followed the pale wall, not the light:
// the templates were too bright for the carpet, bare carpet near Joh read 2-3, and a pile in
// plain view 1.5-2 m off was not isolated (team seed 5 at 443 s: 0 candidates in 11 s of view);
// and the wall's base, a row of high values across the image, kept it from being isolated.
struct WallViews {
  int views = 0, found = 0, other = 0;
};

WallViews piles_by_a_wall(const PipelineConfig& cfg, const FreeSpaceCalibration& cal, double light) {
  WallViews out;
  for (double x : {2.5, 4.0, 5.5})
    for (double r : {1.5, 2.0})
      for (double b : {-0.2, 0.0, 0.2}) {
        SceneSpec s;
        s.seed = 300 + static_cast<uint64_t>(10 * x + r);
        s.room_w = 8, s.room_h = 8;
        s.lighting = {{0, light}, {100, light}};
        s.piles = {{x, 0.62, 51, 0.06 * std::sqrt(51 / 50.0)}};
        s.joh_x = x + r * std::sin(b), s.joh_y = 0.62 + r * std::cos(b), s.joh_heading_deg = -90 - b * 57.29578;  // facing the pile, from 0.2 rad either side of the wall's normal
        const auto [o, truth] = first_frame(s, cfg, cal);
        if (!o.litter) continue;
        bool hit = false;
        for (int c = 0; c < o.litter->n; ++c) {
          const auto j = static_cast<std::size_t>(c);
          const double e = (truth - Eigen::Vector2d(o.litter->floor_x[j], o.litter->floor_y[j])).norm();
          hit |= e < 0.3;
          out.other += e >= 0.4;
        }
        ++out.views;
        out.found += hit;
      }
  return out;
}

TEST(LitterAccuracy, PilesByAWallSeenUnderDimmedLights) {
  const PipelineConfig cfg = server_config();
  const FreeSpaceCalibration cal = server_calibration();
  PipelineConfig own = cfg;  // flat cells and the wall's base with their own values
  own.litter.flat_neutral = false;
  for (double light : {1.0, 0.6}) {
    const WallViews v = piles_by_a_wall(cfg, cal, light), z = piles_by_a_wall(own, cal, light);
    std::printf("pile of 51 particles 0.62 m from a wall, 1.5-2 m off, light %.1f: found in %d of %d views (%d other candidates); "
                "with the wall's own values %d of %d\n", light, v.found, v.views, v.other, z.found, z.views);
    EXPECT_EQ(v.views, 18);
    // Measured: 11 of 18 at both lights, 2 other candidates (the pile, placed 0.4 m and more off
    // it); with the wall's own values 3-4. Until the grid's light was the floor's and the wall's
    // base counted as carpet: 3 of 18 with the crossing at a tenth of the peak, 1 at zero.
    EXPECT_GE(v.found, 10) << light;
    EXPECT_LE(v.other, 2) << light;
    EXPECT_GT(v.found, z.found + 5) << light;
  }
}

// Flo's marker is pale, on top of its body: its flat sides count as carpet for the interest
// operator, so the marker passed for an isolated pale blob on the floor 2.5-3 m off. Its
// pattern lies in a black border; litter on carpet has nothing so dark round it.
TEST(LitterAccuracy, FlosMarkerIsNoLitter) {
  const PipelineConfig cfg = server_config();
  const PipelineConfig anywhere = [&] {
    PipelineConfig c = cfg;
    c.litter.dark_ratio = 0;
    return c;
  }();
  const FreeSpaceCalibration cal = server_calibration();
  int on_flo = 0, on_flo_anywhere = 0, views = 0;
  for (double d : {1.2, 1.6, 2.0, 2.4})
    for (double h : {0.0, 60.0, 120.0, 200.0}) {
      SceneSpec s;
      s.seed = 400 + static_cast<uint64_t>(10 * d);
      s.room_w = 8, s.room_h = 8;
      s.joh_x = 4.0, s.joh_y = 1.5, s.joh_heading_deg = 90;
      s.flo = true, s.flo_x = 4.0 + 0.2 * std::sin(h), s.flo_y = 1.5 + d, s.flo_heading_deg = h;
      auto w = make_world(s);
      const int joh = w->robotIndex("joh");
      const Eigen::Vector2d flo = to_robot(*w, joh, s.flo_x, s.flo_y);
      for (const PipelineConfig* c : {&cfg, &anywhere}) {
        Pipeline p(*c, cal);
        p.set_camera(camera_of(*w, joh));
        const FrameOutput o = p.on_frame(image_message(render(*w, joh)));
        ASSERT_TRUE(o.litter);
        for (int k = 0; k < o.litter->n; ++k) {
          const auto j = static_cast<std::size_t>(k);
          // The marker's floor position lies beyond Flo (it is 0.33 m up): anywhere within 1.5 m behind.
          const Eigen::Vector2d at(o.litter->floor_x[j], o.litter->floor_y[j]);
          const bool near_flo = std::abs(at.y() - flo.y()) < 0.5 && at.x() > flo.x() - 0.3 && at.x() < flo.x() + 1.5;
          (c == &cfg ? on_flo : on_flo_anywhere) += near_flo;
        }
      }
      ++views;
    }
  std::printf("Flo 1.2-2.4 m ahead, no litter, %d views: candidates on Flo %d (with no limit on dark pixels %d)\n", views, on_flo,
              on_flo_anywhere);
  EXPECT_GT(on_flo_anywhere, 0) << "the marker no longer passes for litter: this test shows nothing";
  EXPECT_EQ(on_flo, 0);
}

}  // namespace
}  // namespace cleaning::vision::simscene
