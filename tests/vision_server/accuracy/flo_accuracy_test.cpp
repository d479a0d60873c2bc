// Flo's pose from real sim images: Flo placed at known poses in front of Joh (0.75 to
// 4 m, several headings), tracking started from a perturbed pose as Joh would have it
// from Flo's announcement; the error of the tracked pose against the sim's truth.
// Then tracking kept through a change of lighting and while Flo turns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "tests/vision_server/accuracy/accuracy_common.hpp"
#include "vision_server/server/pipeline.hpp"

namespace cleaning::vision::simscene {
namespace {

constexpr double kDeg = M_PI / 180;

struct Track {
  int frames = 0, visible = 0;
  std::vector<double> pos_err, head_err;  // per visible frame after the first
  int64_t pattern_turns = 0;              // tracks the pattern set right (FloTrack::pattern_turns)
};

// Joh at (4, 1) looking along +y; Flo `d` m ahead, `lat` m to Joh's left, heading
// `head` relative to Joh.
SceneSpec flo_ahead(double d, double lat, double head_deg) {
  SceneSpec s;
  s.seed = 5;
  s.room_w = 8, s.room_h = 9;
  s.joh_x = 4, s.joh_y = 1, s.joh_heading_deg = 90;
  s.flo = true;
  s.flo_x = 4 - lat, s.flo_y = 1 + d, s.flo_heading_deg = 90 + head_deg;
  return s;
}

// Asks `p` to track Flo from its true pose relative to Joh, perturbed by (dx, dy, dh).
void start_tracking(Pipeline& p, const sim::World& w, int joh, int flo, double dx, double dy, double dh) {
  const Pose t0 = relative_pose(w, joh, flo);
  vision_track_t req{};
  req.client = "joh";
  req.on = true;
  req.x = t0.x + dx, req.y = t0.y + dy, req.heading = t0.heading + dh;
  ASSERT_TRUE(p.on_track(req).ok());
}

// Flo as flo_ahead places it; tracking starts from the truth perturbed by (dx, dy, dh).
Track track(double d, double lat, double head_deg, int frames, double left = 0, double right = 0,
          std::vector<std::pair<double, double>> lighting = {}, double dx = 0.08, double dy = -0.06, double dh = 0.15) {
  SceneSpec s = flo_ahead(d, lat, head_deg);
  s.lighting = std::move(lighting);
  auto w = make_world(s);
  const int joh = w->robotIndex("joh"), flo = w->robotIndex("flo");
  w->setWheelCommand(flo, left, right);
  PipelineConfig cfg;
  Pipeline p(cfg, calibration(4));
  p.set_camera(camera_of(*w, joh));
  start_tracking(p, *w, joh, flo, dx, dy, dh);
  Track r;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) w->advance(1.0 / 30);
    cv::Mat img = render(*w, joh);
    const FrameOutput out = p.on_frame(image_message(img, f, f * 33333));
    ++r.frames;
    if (!out.flo || !out.flo->visible) continue;
    ++r.visible;
    if (f == 0) continue;
    const Pose t = relative_pose(*w, joh, flo);
    r.pos_err.push_back(std::hypot(out.flo->x - t.x, out.flo->y - t.y));
    r.head_err.push_back(std::abs(std::remainder(out.flo->heading - t.heading, 2 * M_PI)) / kDeg);
  }
  if (p.flo()) r.pattern_turns = p.flo()->pattern_turns();
  return r;
}

TEST(FloAccuracy, PoseErrorByDistanceAndHeading) {
  const std::vector<double> distances = {0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  const std::vector<double> headings = {0, 45, 90, 135, 180, -90};
  std::map<double, Track> by_d;
  for (double d : distances)
    for (double h : headings) {
      const Track r = track(d, 0.0, h, 12);
      if (std::getenv("VISION_DEBUG")) std::printf("    d %.2f h %4.0f: visible %d/%d, p95 %.3f m %.1f deg\n", d, h, r.visible, r.frames, percentile(r.pos_err, 0.95), percentile(r.head_err, 0.95));
      Track& a = by_d[d];
      a.frames += r.frames;
      a.visible += r.visible;
      a.pos_err.insert(a.pos_err.end(), r.pos_err.begin(), r.pos_err.end());
      a.head_err.insert(a.head_err.end(), r.head_err.begin(), r.head_err.end());
    }
  std::printf("Flo's pose from Joh's camera (6 headings per distance, 12 frames each, start perturbed 0.1 m / 8.6 deg):\n");
  std::printf("  distance  visible   position error median / p95    heading error median / p95\n");
  for (double d : distances) {
    const Track& a = by_d[d];
    std::printf("  %5.2f m   %5.1f %%   %6.3f m / %6.3f m             %6.2f deg / %6.2f deg\n", d, 100.0 * a.visible / a.frames,
                percentile(a.pos_err, 0.5), percentile(a.pos_err, 0.95), percentile(a.head_err, 0.5), percentile(a.head_err, 0.95));
  }
  // Measured (seeded): to 2 m visible in 49-67 % of the frames (the finder starts tracking
  // at three of the six headings), median errors <= 0.010 m and 1.9 deg; none beyond 3 m.
  for (double d : {0.75, 1.0, 1.5, 2.0}) {
    const Track& a = by_d[d];
    EXPECT_GE(static_cast<double>(a.visible) / a.frames, 0.45) << d;
    EXPECT_LT(percentile(a.pos_err, 0.5), 0.02) << d;
    EXPECT_LT(percentile(a.pos_err, 0.95), 0.05) << d;
    EXPECT_LT(percentile(a.head_err, 0.5), 3.0) << d;
  }
}

TEST(FloAccuracy, TrackingKeptThroughALightingChange) {
  const Track r = track(1.5, 0.1, 30, 90, 0, 0, {{0, 1.0}, {0.8, 1.0}, {1.6, 0.55}, {3.0, 0.55}});
  std::printf("lighting 1.0 -> 0.55 over 0.8 s, Flo at 1.5 m: visible %d of %d frames, position error median %.3f m p95 %.3f m, "
              "heading median %.2f deg p95 %.2f deg\n",
              r.visible, r.frames, percentile(r.pos_err, 0.5), percentile(r.pos_err, 0.95), percentile(r.head_err, 0.5),
              percentile(r.head_err, 0.95));
  EXPECT_GE(r.visible, 85);  // measured 90 of 90, median 0.005 m, p95 1.0 deg
  EXPECT_LT(percentile(r.pos_err, 0.95), 0.02);
  EXPECT_LT(percentile(r.head_err, 0.95), 3.0);
}

TEST(FloAccuracy, TrackingKeptWhileFloTurns) {
  // Wheels at -+3 rad/s: Flo turns on the spot at about 50 deg/s.
  const Track r = track(1.6, -0.1, 0, 90, -3.0, 3.0);
  std::printf("Flo turning on the spot at 1.6 m: visible %d of %d frames, position error median %.3f m p95 %.3f m, heading median "
              "%.2f deg p95 %.2f deg\n",
              r.visible, r.frames, percentile(r.pos_err, 0.5), percentile(r.pos_err, 0.95), percentile(r.head_err, 0.5),
              percentile(r.head_err, 0.95));
  EXPECT_GE(r.visible, 65);  // measured 69 of 90, median 0.006 m, p95 6.9 deg
  EXPECT_LT(percentile(r.pos_err, 0.5), 0.02);
  EXPECT_LT(percentile(r.head_err, 0.95), 10.0);
}

// The marker finder's corner order from the pattern (Flo's front and left), Flo 1 to 3 m
// ahead at twelve headings: of the rectangles found where Flo is, how many are ordered by
// the pattern, and how many of those point Flo's front the wrong way. The rectangle is
// nearly square (0.36 x 0.30 m): without the pattern any of its four orders fits, and the
// tracker's heading came out 90 or 180 degrees off (team runs: median 83-175 deg). The
// pattern is read to flo.finder.pattern_max_range_m (1.8 m); beyond, the guess orders.
TEST(FloAccuracy, TheMarkersPatternGivesFlosFront) {
  const PipelineConfig cfg = server_config();
  int views = 0, found = 0, found_near = 0, oriented = 0, wrong = 0;
  for (double d : {1.0, 1.5, 2.0, 2.4, 3.0})
    for (int k = 0; k < 12; ++k) {
      const double head = -165.0 + 30.0 * k + (std::getenv("PATTERN_OFFSET") ? std::atof(std::getenv("PATTERN_OFFSET")) : 7.0);
      auto w = make_world(flo_ahead(d, -0.1, head));
      const int joh = w->robotIndex("joh"), flo = w->robotIndex("flo");
      const MarkerGeometry geo(camera_of(*w, joh), cfg.marker);
      const MarkerFinder finder(geo, cfg.flo.finder);
      const cv::Mat img = render(*w, joh);
      const GrayView g{img.data, img.cols, img.rows, static_cast<std::ptrdiff_t>(img.step)};
      const Pose t = relative_pose(*w, joh, flo);
      ++views;
      if (std::getenv("PATTERN_DEBUG")) {
        std::printf("  d %.1f head %6.1f: black shares at the truth +0/90/180/270:", d, head);
        for (int q = 0; q < 4; ++q) {
          const auto h = finder.half_dark(g, PlanarPose{t.x, t.y, t.heading + q * M_PI / 2}, 0.05);
          std::printf("  F %.3f R %.3f L %.3f Ri %.3f", h.front, h.rear, h.left, h.right);
        }
        std::printf("\n");
      }
      bool here = false;
      for (const MarkerDetection& c : finder.candidates(g)) {
        if (std::hypot(c.pose.x - t.x, c.pose.y - t.y) > 0.15) continue;
        here = true;
        if (std::getenv("PATTERN_DEBUG"))
          std::printf("    candidate heading %7.1f (truth %7.1f) size %.2f dark %.3f score %.3f %s\n", c.pose.heading / kDeg,
                      t.heading / kDeg, c.size_error, c.interior_dark, c.pattern_score, c.oriented ? "oriented" : "");
        if (!c.oriented) continue;
        ++oriented;
        const double e = std::abs(std::remainder(c.pose.heading - t.heading, 2 * M_PI)) / kDeg;
        if (e > 30) {
          ++wrong;
          std::printf("  wrong: d %.1f head %.1f: found %.1f deg, score %.3f\n", d, head, c.pose.heading / kDeg,
                      c.pattern_score);
        }
      }
      found += here;
      found_near += here && d <= cfg.flo.finder.pattern_max_range_m;
    }
  std::printf("Flo's marker in %d views: found in %d (%d within 1.8 m), ordered by its pattern in %d, %d of those the wrong way\n",
              views, found, found_near, oriented, wrong);
  // Measured (four sets of headings): found within 1.8 m in 15-20 views, ordered by the pattern in
  // all of them, none the wrong way (2-2.5 m, sideways: some were, before the range limit).
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(oriented, found_near * 9 / 10);
  EXPECT_GE(found_near, 12);
}

// A track started turned round (the guess 180 degrees off, Flo 2.3 m away: beyond the
// pattern's range the guess orders the corners) is set right by the pattern once Flo,
// driving towards Joh, is near enough (flo.pattern_check_frames).
TEST(FloAccuracy, ATrackStartedTurnedRoundIsSetRightByThePattern) {
  const Track r = track(2.3, 0.0, 180, 150, 5.0, 5.0, {}, 0.05, -0.05, M_PI);
  ASSERT_GE(r.head_err.size(), 60u);
  const std::vector<double> first(r.head_err.begin(), r.head_err.begin() + 5), last(r.head_err.end() - 20, r.head_err.end());
  std::printf("Flo driving at Joh from 2.3 m, tracked from a guess turned round: visible %d of %d, heading error first %.0f deg, "
              "last 20 frames median %.1f deg max %.1f deg\n",
              r.visible, r.frames, percentile(first, 0.5), percentile(last, 0.5), percentile(last, 1.0));
  EXPECT_GT(percentile(first, 0.5), 150.0);  // the guess's order, far off
  EXPECT_LT(percentile(last, 1.0), 10.0);    // the pattern's, near
  EXPECT_EQ(r.pattern_turns, 1);             // set right once, and left so
}

// Joh turning on the spot (wheels at -+w rad/s) with Flo standing `d` m ahead and `lat` m
// to its left: Flo sweeps across the image. Tracking starts from the truth perturbed as in
// track(). Per frame: Flo's bearing (truth), and the pose's error if one was reported.
struct TurnFrame {
  double bearing_deg = 0, rate_deg_s = 0;
  bool visible = false;
  int matched = 0;
  double err = 0;
};
std::vector<TurnFrame> joh_turning(double d, double lat, double w, int frames, const NetworkConfig& net = {}) {
  SceneSpec s = flo_ahead(d, lat, 0);
  auto world = make_world(s);
  const int joh = world->robotIndex("joh"), flo = world->robotIndex("flo");
  world->setWheelCommand(joh, -w, w);
  PipelineConfig cfg;
  cfg.flo.network = net;
  Pipeline p(cfg, calibration(4));
  p.set_camera(camera_of(*world, joh));
  start_tracking(p, *world, joh, flo, 0.08, -0.06, 0.15);
  std::vector<TurnFrame> r;
  double last_heading = relative_pose(*world, joh, flo).heading;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) world->advance(1.0 / 30);
    const FrameOutput out = p.on_frame(image_message(render(*world, joh), f, f * 33333));
    const Pose t = relative_pose(*world, joh, flo);
    TurnFrame tf;
    tf.bearing_deg = std::atan2(t.y, t.x) / kDeg;
    tf.rate_deg_s = -std::remainder(t.heading - last_heading, 2 * M_PI) * 30 / kDeg;  // Flo's relative heading turns against Joh
    last_heading = t.heading;
    tf.visible = out.flo && out.flo->visible;
    tf.matched = out.flo ? out.flo->n_tracked : 0;
    if (tf.visible) tf.err = std::hypot(out.flo->x - t.x, out.flo->y - t.y);
    r.push_back(tf);
  }
  return r;
}

// Joh turning at its fastest (1 rad/s: the marker moves about 9 px a frame, more than the
// least search): the network's windows reach as far as its uncertainty, so it holds Flo
// across the image from the first frames on. With windows of +-8 px and a start at rest it
// lost Flo within two frames and reported poses 0.06-0.09 m off from the few templates that
// still matched something.
TEST(FloAccuracy, TrackingKeptWhileJohTurnsFast) {
  const auto r = joh_turning(1.9, 0.8, 3.4, 36);
  int in_view = 0, seen = 0;
  double worst = 0;
  for (const TurnFrame& f : r) {
    std::printf("  bearing %6.1f deg  turn %6.1f deg/s  matched %2d  %s %.3f\n", f.bearing_deg, f.rate_deg_s, f.matched,
                f.visible ? "seen" : "    ", f.err);
    in_view += std::abs(f.bearing_deg) < 18;
    seen += f.visible && std::abs(f.bearing_deg) < 18;
    if (f.visible) worst = std::max(worst, f.err);
  }
  std::printf("Joh turning, Flo at 1.9 m: seen in %d of the %d frames Flo was within 18 deg of the axis, worst error %.3f m\n",
              seen, in_view, worst);
  EXPECT_GE(seen, in_view - 2);  // measured 19 of 19, worst 0.015 m
  EXPECT_LT(worst, 0.03);
}

// The camera covered after Flo was tracked (every pixel one grey): no template finds
// itself, and no pose is reported. The network's points still predict each other and
// keep one another's covariance small; a pose from them was the last pose carried on.
TEST(FloAccuracy, NoPoseOnceNoTemplateFindsItself) {
  auto w = make_world(flo_ahead(1.5, 0.1, 30));
  const int joh = w->robotIndex("joh"), flo = w->robotIndex("flo");
  PipelineConfig cfg;
  Pipeline p(cfg, calibration(4));
  p.set_camera(camera_of(*w, joh));
  start_tracking(p, *w, joh, flo, 0, 0, 0);
  const cv::Mat img = render(*w, joh);
  int seen = 0, seen_covered = 0;
  for (int f = 0; f < 20; ++f) {
    const cv::Mat frame = f < 10 ? img : cv::Mat(img.size(), img.type(), cv::Scalar(100));
    const FrameOutput out = p.on_frame(image_message(frame, f, f * 33333));
    const bool visible = out.flo && out.flo->visible;
    (f < 10 ? seen : seen_covered) += visible;
  }
  std::printf("Flo tracked in %d of 10 frames, then seen in %d of 10 covered frames\n", seen, seen_covered);
  EXPECT_GE(seen, 9);
  EXPECT_EQ(seen_covered, 0);
}

}  // namespace
}  // namespace cleaning::vision::simscene

namespace cleaning::vision::simscene {
namespace {

// Flo looked for without a guess: reports in the lab without Flo, and Flo itself found.
struct FindAnywhere {
  int lab_frames = 0, lab_sightings = 0;  // the lab without Flo
  int views = 0, found = 0;               // Flo 1 to 2.4 m ahead at six headings
};

FindAnywhere find_anywhere(const PipelineConfig& cfg, const FreeSpaceCalibration& cal) {
  auto anywhere = [] {
    vision_track_t req{};
    req.client = "joh";
    req.on = true;
    req.x = req.y = req.heading = std::nan("");
    return req;
  };
  FindAnywhere r;
  struct JohPose {
    double x, y, deg;
  };
  const std::vector<JohPose> poses = {{6.15, 5.86, 164}, {6.12, 5.87, 161}, {6.36, 5.83, 173}, {3.07, 4.82, 130},
                                      {3.03, 4.87, 134}, {2.98, 4.92, 126}};
  for (const JohPose& jp : poses) {
    auto w = lab_world("lab", jp.x, jp.y, jp.deg, 1997);
    const int joh = w->robotIndex("joh");
    Pipeline p(cfg, cal);
    p.set_camera(camera_of(*w, joh));
    EXPECT_TRUE(p.on_track(anywhere()).ok());
    for (int f = 0; f < 3; ++f) {
      const FrameOutput out = p.on_frame(image_message(render(*w, joh), f, f * 33333));
      ++r.lab_frames;
      r.lab_sightings += out.flo && out.flo->visible;
    }
  }
  for (double d : {1.0, 1.5, 2.0, 2.4})
    for (double head : {0.0, 45.0, 90.0, 135.0, 180.0, 270.0}) {
      auto w = make_world(flo_ahead(d, -0.1, head));
      const int joh = w->robotIndex("joh"), flo = w->robotIndex("flo");
      Pipeline p(cfg, cal);
      p.set_camera(camera_of(*w, joh));
      EXPECT_TRUE(p.on_track(anywhere()).ok());
      const FrameOutput out = p.on_frame(image_message(render(*w, joh), 0, 0));
      const Pose t = relative_pose(*w, joh, flo);
      ++r.views;
      r.found += out.flo && out.flo->visible && std::hypot(out.flo->x - t.x, out.flo->y - t.y) < 0.3;
    }
  return r;
}

// Flo looked for without a guess (Joh's track request), with the server's configuration:
// in the standard lab without Flo, seen from where Joh took chair[1]'s seat for Flo in team
// runs (seed 3 at 517 s and 800 s, "Flo" 1.8-2.0 m ahead, tracked with 9-10 templates); and
// Flo itself. The seat passes the marker's shape and pattern tests; what it lacks is Flo's
// body under it (flo.body_max_std).
TEST(FloAccuracy, NoFloInTheLabWhereFurnitureWasTakenForIt) {
  const PipelineConfig cfg = server_config();
  const FreeSpaceCalibration cal = server_calibration();
  ASSERT_GT(cfg.flo.finder.body_max_std, 0.0);
  PipelineConfig unchecked = cfg;
  unchecked.flo.finder.body_max_std = 0;
  const FindAnywhere with = find_anywhere(cfg, cal), without = find_anywhere(unchecked, cal);
  std::printf("the lab without Flo: Flo reported in %d of %d frames (%d without the body check)\n", with.lab_sightings,
              with.lab_frames, without.lab_sightings);
  std::printf("Flo found without a guess in %d of %d views (%d without the body check)\n", with.found, with.views,
              without.found);
  // Measured: 0 and 2 of 18 frames; Flo found in 11 of 24 views either way.
  EXPECT_EQ(with.lab_sightings, 0);
  EXPECT_GT(without.lab_sightings, 0) << "the seat is no longer taken for Flo: this test shows nothing";
  EXPECT_EQ(with.found, without.found);
  EXPECT_GE(with.found, 10);
}

}  // namespace
}  // namespace cleaning::vision::simscene
