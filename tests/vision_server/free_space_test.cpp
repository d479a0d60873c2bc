// Free floor space on synthetic carpet: calibration flattens the lens's effect on the
// bare-carpet values (Figure 3), lighting is normalised out, obstacles are occupied.
#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "pal/core/error.hpp"
#include "synthetic.hpp"
#include "vision_server/sensing/free_space.hpp"

namespace cleaning::vision {
namespace {

CameraModel camera() {
  CameraModel c = synth::joh_camera();
  c.forward_m = 0.0;
  return c;
}

double spread(const cv::Mat1f& v) {
  cv::Scalar m, s;
  cv::meanStdDev(v, m, s);
  return s[0] / m[0];
}

struct Scene {
  synth::Renderer renderer{camera()};
  synth::Floor carpet = synth::make_carpet(12.0, 0.004, 1997);  // x -3..9 m, y -6..6 m
  cv::Mat1b bare(double dx, double dy, unsigned seed, double gain = 1.0) {
    synth::Shot s;
    s.seed = seed;
    s.gain = gain;
    return renderer.finish(renderer.floor(carpet, {dx, dy}), s);
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

FreeSpaceDetector calibrated(int degree) {
  FreeSpaceDetector d(CarpetGridConfig{}, 320, 240);
  d.begin_calibration(GrayView::of(scene().bare(0, 0, 1)));
  for (int i = 1; i < 6; ++i) d.add_calibration_frame(GrayView::of(scene().bare(0.3 * i, -0.2 * i, 1 + i)));
  d.finish_calibration(degree);
  return d;
}

TEST(FreeSpace, CalibrationFlattensBareCarpetValues) {
  FreeSpaceDetector d = calibrated(4);
  const FreeSpaceCalibration& cal = d.calibration();
  std::printf("calibration frames: bare-carpet spread (sd/mean over cells and frames) raw %.3f, normalised %.3f, "
              "threshold %.3f\n", cal.spread_raw, cal.spread_normalised, cal.threshold);
  // On carpet the calibration has not seen, the lens's pattern (Figure 3) is the
  // per-cell mean over frames; its spread must mostly go.
  const int frames = 8;
  cv::Mat1f raw = cv::Mat1f::zeros(12, 16), norm = cv::Mat1f::zeros(12, 16);
  double free = 0;
  for (int i = 0; i < frames; ++i) {
    const cv::Mat1b f = scene().bare(-0.25 * i - 0.3, 0.3 * i - 1.0, 100 + i);
    const FreeSpaceResult r = d.detect(GrayView::of(f));
    raw += r.raw / frames;
    norm += r.value / frames;
    free += cv::mean(r.free)[0] / frames;
  }
  double lo, hi;
  cv::minMaxLoc(raw, &lo, &hi);
  std::printf("unseen bare carpet, per-cell mean of %d frames: raw spread %.3f (min %.1f max %.1f), normalised spread "
              "%.3f; free fraction %.3f\n", frames, spread(raw), lo, hi, spread(norm), free);
  EXPECT_GT(spread(raw), 0.1) << "the synthetic lens should leave a clear pattern";
  EXPECT_LT(spread(norm), 0.4 * spread(raw));
  EXPECT_LT(cal.spread_normalised, cal.spread_raw);
  EXPECT_GT(free, 0.97);
}

TEST(FreeSpace, CalibrationBeatsAFlatModelOnBareCarpet) {
  // A degree-0 fit is the uncalibrated detector (one mean for the whole image); with the
  // same threshold it calls much more bare carpet occupied.
  FreeSpaceDetector flat = calibrated(0), lens = calibrated(4);
  flat.set_threshold(1.2);
  lens.set_threshold(1.2);
  double occ_flat = 0, occ_lens = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Mat1b f = scene().bare(0.5 * i + 0.2, -0.6, 200 + i);
    occ_flat += 1 - cv::mean(flat.detect(GrayView::of(f)).free)[0];
    occ_lens += 1 - cv::mean(lens.detect(GrayView::of(f)).free)[0];
  }
  std::printf("bare carpet called occupied at threshold 1.2: flat %.3f, lens-calibrated %.3f\n", occ_flat / 4, occ_lens / 4);
  EXPECT_LT(occ_lens, 0.5 * occ_flat);
}

TEST(FreeSpace, BrightnessIsNormalised) {
  FreeSpaceDetector d = calibrated(4);
  for (double gain : {0.6, 0.8, 1.25}) {
    const FreeSpaceResult r = d.detect(GrayView::of(scene().bare(1.1, 0.4, 300, gain)));
    const double m = cv::mean(r.value)[0], free = cv::mean(r.free)[0];
    std::printf("gain %.2f: mean normalised value %.3f, free %.3f\n", gain, m, free);
    EXPECT_NEAR(r.gain, gain, 0.05 * gain);
    EXPECT_NEAR(m, 1.0, 0.12);
    EXPECT_GT(free, 0.95);
  }
}

// The light is measured on the floor ahead (floor_brightness), not over the frame: a pale
// flat wall over the top half, under lights dimmed to 0.6, raised the frame's mean to a gain
// of about 0.8; the templates were then too bright for the carpet, which read 2-3 (occupied).
TEST(FreeSpace, GainFollowsTheFloorNotAPaleWallInView) {
  FreeSpaceDetector d = calibrated(4);
  for (double light : {0.6, 1.0}) {
    synth::Shot s;
    s.seed = 500;
    s.gain = light;
    cv::Mat1f img = scene().renderer.floor(scene().carpet, {0.7, 0.3});
    img(cv::Rect(0, 0, 320, 100)).setTo(230.0f);  // the wall: flat, paler than the carpet
    const cv::Mat1b f = scene().renderer.finish(img, s);
    const double frame_gain = cv::mean(f)[0] / d.calibration().frame_brightness;
    const FreeSpaceResult r = d.detect(GrayView::of(f));
    const cv::Rect floor_rows(0, 7, 16, 5);  // rows 7-11: carpet only
    const double m = cv::mean(r.value(floor_rows))[0], free = cv::mean(r.free(floor_rows))[0];
    std::printf("light %.1f, pale wall in view: gain %.3f (frame mean / reference %.3f), carpet rows' value %.3f, free %.3f\n",
                light, r.gain, frame_gain, m, free);
    EXPECT_NEAR(r.gain, light, 0.05 * light);
    EXPECT_GT(frame_gain, light * 1.1) << "the wall no longer raises the frame's mean: this test shows nothing";
    EXPECT_NEAR(m, 1.0, 0.15);
    EXPECT_GT(free, 0.95);
  }
}

TEST(FreeSpace, FloorBrightnessIsTheMedianOfTheLowerMiddle) {
  cv::Mat1b f(240, 320, std::uint8_t{200});  // the top two thirds and the sides: not the floor
  f(cv::Rect(80, 160, 160, 80)).setTo(90);
  f(cv::Rect(80, 160, 40, 80)).setTo(250);  // a quarter of the region pale (a pile): the median stays
  EXPECT_NEAR(floor_brightness(GrayView::of(f)), 90.0, 0.6);
  f(cv::Rect(80, 160, 160, 40)).setTo(60);  // the upper half darker: the median lies between
  const double b = floor_brightness(GrayView::of(f));
  EXPECT_GT(b, 59.0);
  EXPECT_LT(b, 91.0);
}

TEST(FreeSpace, ObstaclesAreOccupied) {
  FreeSpaceDetector d = calibrated(4);
  cv::Mat1b f = scene().bare(0.8, -0.3, 400);
  cv::Mat1b truth = cv::Mat1b::zeros(240, 320);
  cv::RNG rng(5);
  // A dark piece of furniture and a white box, each with a little texture.
  const cv::Rect dark(20, 30, 90, 110), light(200, 120, 70, 80);
  for (const auto& [rect, grey] : {std::pair{dark, 45.0}, std::pair{light, 215.0}}) {
    cv::Mat1f tex(rect.size());
    rng.fill(tex, cv::RNG::NORMAL, grey, 6);
    tex.convertTo(f(rect), CV_8U);
    truth(rect).setTo(1);
  }
  const FreeSpaceResult r = d.detect(GrayView::of(f));
  const GridGeometry& g = d.grid().geometry();
  int tp = 0, fp = 0, fn = 0, tn = 0;
  for (int row = 0; row < g.rows; ++row)
    for (int col = 0; col < g.cols; ++col) {
      const cv::Rect cell(col * 20, row * 20, 20, 20);
      const double cover = cv::mean(truth(cell))[0];
      if (cover > 0.1 && cover < 0.9) continue;  // straddles an edge: either answer is fair
      const bool occupied = cover >= 0.9, said = !r.free(row, col);
      tp += occupied && said;
      fp += !occupied && said;
      fn += occupied && !said;
      tn += !occupied && !said;
    }
  const double iou = static_cast<double>(tp) / (tp + fp + fn);
  std::printf("obstacles: occupied IoU %.3f (tp %d fp %d fn %d tn %d)\n", iou, tp, fp, fn, tn);
  EXPECT_GT(iou, 0.9);
  EXPECT_EQ(fn, 0);
}

TEST(FreeSpace, CalibrationSavesAndLoads) {
  FreeSpaceDetector d = calibrated(4);
  const std::string path = std::string(CLEANING_BINARY_DIR) + "/free_space_test.yaml";
  d.calibration().save(path);
  FreeSpaceDetector e(FreeSpaceCalibration::load(path));
  const cv::Mat1b f = scene().bare(0.1, 0.9, 500);
  const FreeSpaceResult a = d.detect(GrayView::of(f)), b = e.detect(GrayView::of(f));
  EXPECT_DOUBLE_EQ(a.threshold, b.threshold);
  EXPECT_LT(cv::norm(a.value, b.value, cv::NORM_INF), 1e-4);
  EXPECT_EQ(cv::countNonZero(a.free != b.free), 0);
  // A broken file names the key.
  std::string text = d.calibration().to_yaml();
  text.replace(text.find("degree: 4"), 9, "degree: 9");
  try {
    (void)FreeSpaceCalibration::parse(text, "bad.yaml");
    FAIL();
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find("free_space.lens"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FreeSpaceCalibration::parse("free_space: {image_width: 320}\n", "short.yaml"), pal::Error);
  std::remove(path.c_str());
  FreeSpaceDetector raw(CarpetGridConfig{}, 320, 240);
  EXPECT_THROW(raw.detect(GrayView::of(f)), pal::Error);
}

}  // namespace
}  // namespace cleaning::vision
