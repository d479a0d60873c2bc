// The interest operator on synthetic carpet: isolated piles of litter of the right
// brightness are found at the right image and floor positions; a large obstacle (not
// isolated) and a dark object of pile size (wrong colouring) are not.
#include <gtest/gtest.h>

#include <cstdio>

#include "pal/core/error.hpp"
#include "synthetic.hpp"
#include "vision_server/sensing/free_space.hpp"
#include "vision_server/sensing/interest_operator.hpp"

namespace cleaning::vision {
namespace {

// A fine grid of 8x8 carpet templates (40 x 30 cells of 8 px), calibrated on bare carpet.
FreeSpaceDetector fine_grid_detector(const synth::Renderer& renderer, const synth::Floor& carpet, unsigned seed) {
  CarpetGridConfig grid;
  grid.cols = 40;
  grid.rows = 30;
  grid.template_size = 8;
  FreeSpaceDetector fs(grid, renderer.camera().width, renderer.camera().height);
  synth::Shot shot;
  fs.begin_calibration(GrayView::of(renderer.finish(renderer.floor(carpet, {0, 0}), shot)));
  for (int i = 1; i <= 5; ++i) {
    shot.seed = seed + static_cast<unsigned>(i);
    fs.add_calibration_frame(GrayView::of(renderer.finish(renderer.floor(carpet, {0.3 * i, -0.25 * i}), shot)));
  }
  fs.finish_calibration();
  return fs;
}

// Whether any of `found` lies on the floor within 0.1 m of `at`.
bool found_near(const std::vector<InterestPoint>& found, const Eigen::Vector2d& at) {
  for (const auto& p : found)
    if (p.floor && (*p.floor - at).norm() < 0.1) return true;
  return false;
}

TEST(InterestOperator, FindsIsolatedPilesAtTheirImageAndFloorPositions) {
  const CameraModel cam = synth::joh_camera();
  synth::Renderer renderer(cam);
  synth::Floor carpet = synth::make_carpet(12.0, 0.004, 7);
  FreeSpaceDetector fs = fine_grid_detector(renderer, carpet, 10);
  synth::Shot shot;

  // The scene, somewhere else on the carpet: three bright piles, one dark object of the
  // same size, and a large white box.
  const Eigen::Vector2d offset(-1.0, 0.8);
  const std::vector<Eigen::Vector2d> piles{{0.95, 0.25}, {1.35, -0.35}, {0.75, -0.12}};
  for (std::size_t i = 0; i < piles.size(); ++i) synth::draw_pile(carpet, piles[i] + offset, 0.045, 205, 50 + static_cast<unsigned>(i));
  synth::draw_pile(carpet, Eigen::Vector2d(1.1, 0.05) + offset, 0.045, 35, 60);  // a dark thing: wrong colouring
  cv::Mat1f img = renderer.floor(carpet, offset);
  img(cv::Rect(230, 10, 80, 45)).setTo(215.0f);  // a large box far away: not isolated
  shot.seed = 99;
  const cv::Mat1b frame = renderer.finish(img, shot);

  const FreeSpaceResult values = fs.detect(GrayView::of(frame));
  InterestConfig ic;
  ic.min_intensity = 140;  // litter here is paper: bright
  ic.min_strength = 0.15;
  // Bare carpet's response wanders a few hundredths either side of zero: the far pile's ring
  // stayed at +0.01 for three cells to its right (not isolated) until the crossing was taken
  // at a tenth of its peak (the vision server's litter.crossing_fraction).
  ic.crossing_fraction = 0.1;
  InterestOperator op(ic);
  const auto found = op.find(values.value, fs.grid().geometry(), GrayView::of(frame), &cam);
  int matched = 0;
  for (const auto& p : found)
    std::printf("found at (%.1f, %.1f) px, floor (%.3f, %.3f) m, strength %.2f, radius %.1f px, grey %.0f\n", p.pixel.x(),
                p.pixel.y(), p.floor ? p.floor->x() : -1, p.floor ? p.floor->y() : -1, p.strength, p.radius_px,
                p.mean_intensity);
  for (const Eigen::Vector2d& pile : piles) {
    const Eigen::Vector2d px = *cam.floor_to_image(pile);
    const InterestPoint* best = nullptr;
    for (const auto& p : found)
      if (!best || (p.pixel - px).norm() < (best->pixel - px).norm()) best = &p;
    ASSERT_NE(best, nullptr);
    const double img_err = (best->pixel - px).norm();
    ASSERT_TRUE(best->floor);
    const double floor_err = (*best->floor - pile).norm();
    std::printf("pile at floor (%.2f, %.2f) image (%.1f, %.1f): image error %.2f px, floor error %.3f m\n", pile.x(), pile.y(),
                px.x(), px.y(), img_err, floor_err);
    EXPECT_LT(img_err, 5.0);
    EXPECT_LT(floor_err, 0.04 * pile.norm() + 0.01);
    matched += img_err < 5.0;
  }
  // Precision: nothing else (the dark object and the box are rejected).
  EXPECT_EQ(static_cast<int>(found.size()), matched);
  EXPECT_EQ(op.response().rows, 30);
  // Without the colouring test the dark object is found too (so it was the colour that
  // rejected it); the box is still not isolated.
  ic.min_intensity = 0;
  const auto any = InterestOperator(ic).find(values.value, fs.grid().geometry(), GrayView::of(frame), &cam);
  EXPECT_EQ(any.size(), found.size() + 1);
  const Eigen::Vector2d dark_px = *cam.floor_to_image({1.1, 0.05});
  bool dark_found = false;
  for (const auto& p : any) dark_found |= (p.pixel - dark_px).norm() < 5 && p.mean_intensity < 100;
  EXPECT_TRUE(dark_found);
  for (const auto& p : any) EXPECT_FALSE(p.pixel.x() > 225 && p.pixel.y() < 60) << "the box is not isolated";
}

// The colour test the vision server uses: litter is paler than anything else on the floor, so
// an object needs a few pixels brighter than twice the carpet. A pile passes; a patch of a
// wall's grey (1.6 times the carpet), as much a blob in the values, does not.
TEST(InterestOperator, PalePixelsTellLitterFromAWallColouredPatch) {
  const CameraModel cam = synth::joh_camera();
  synth::Renderer renderer(cam);
  synth::Floor carpet = synth::make_carpet(12.0, 0.004, 11, 95, 25);  // the sim's carpet: litter 225 is 2.4 times it
  FreeSpaceDetector fs = fine_grid_detector(renderer, carpet, 20);
  synth::Shot shot;
  const Eigen::Vector2d offset(-1.2, 0.6), pile(0.95, 0.25), patch(0.95, -0.25);
  synth::draw_pile(carpet, pile + offset, 0.045, 225, 70);
  synth::draw_pile(carpet, patch + offset, 0.045, 150, 71);
  shot.seed = 98;
  const cv::Mat1b frame = renderer.finish(renderer.floor(carpet, offset), shot);
  const FreeSpaceResult values = fs.detect(GrayView::of(frame));
  const double floor = floor_brightness(GrayView::of(frame));
  InterestConfig no_test;  // no colour test: both objects are isolated blobs
  no_test.min_strength = 0.15;
  const auto by_mean = InterestOperator(no_test).find(values.value, fs.grid().geometry(), GrayView::of(frame), &cam);
  for (const auto& p : by_mean) std::printf("no colour test: found at floor (%.2f, %.2f), strength %.2f\n", p.floor->x(), p.floor->y(), p.strength);
  InterestConfig pale_test = no_test;
  pale_test.pale_level = 2.0 * floor;
  const auto by_pale = InterestOperator(pale_test).find(values.value, fs.grid().geometry(), GrayView::of(frame), &cam);
  for (const auto& p : by_pale) std::printf("pale test: found at floor (%.2f, %.2f), %d pale pixels\n", p.floor->x(), p.floor->y(), p.pale_pixels);
  EXPECT_TRUE(found_near(by_mean, pile));
  EXPECT_TRUE(found_near(by_mean, patch)) << "the patch is no blob: this test shows nothing";
  EXPECT_TRUE(found_near(by_pale, pile));
  EXPECT_FALSE(found_near(by_pale, patch));
  for (const auto& p : by_pale) EXPECT_GE(p.pale_pixels, pale_test.min_pale_pixels);
}

// Flo's marker: a pale pattern in a black border. The pale test passes it; the limit on dark
// pixels (none on carpet is darker than about half its grey) does not, and keeps the pile.
TEST(InterestOperator, ADarkBorderIsNoLitter) {
  const CameraModel cam = synth::joh_camera();
  synth::Renderer renderer(cam);
  synth::Floor carpet = synth::make_carpet(12.0, 0.004, 13, 95, 25);
  FreeSpaceDetector fs = fine_grid_detector(renderer, carpet, 30);
  synth::Shot shot;
  const Eigen::Vector2d offset(-0.8, 1.1), pile(0.95, 0.25), marker(0.95, -0.25);
  synth::draw_pile(carpet, pile + offset, 0.045, 225, 80);
  synth::draw_pile(carpet, marker + offset, 0.07, 20, 81);  // the border...
  synth::draw_pile(carpet, marker + offset, 0.045, 225, 82);  // ...round the pale pattern
  shot.seed = 97;
  const cv::Mat1b frame = renderer.finish(renderer.floor(carpet, offset), shot);
  const FreeSpaceResult values = fs.detect(GrayView::of(frame));
  const double floor = floor_brightness(GrayView::of(frame));
  InterestConfig pale;
  pale.min_strength = 0.15;
  pale.pale_level = 2.0 * floor;
  const auto without = InterestOperator(pale).find(values.value, fs.grid().geometry(), GrayView::of(frame), &cam);
  InterestConfig dark = pale;
  dark.dark_level = 0.35 * floor;
  dark.max_dark_pixels = 4;
  const auto with = InterestOperator(dark).find(values.value, fs.grid().geometry(), GrayView::of(frame), &cam);
  EXPECT_TRUE(found_near(without, marker)) << "the marker is not found even without the limit: this test shows nothing";
  EXPECT_TRUE(found_near(without, pile));
  EXPECT_FALSE(found_near(with, marker));
  EXPECT_TRUE(found_near(with, pile));
}

TEST(InterestOperator, RejectsBadConfigAndMismatchedGrids) {
  InterestConfig c;
  c.sigma_cells = 0;
  EXPECT_THROW(InterestOperator{c}, pal::Error);
  InterestOperator op;
  GridGeometry g;
  g.cols = 4;
  g.rows = 3;
  cv::Mat1b img(24, 32, std::uint8_t{100});
  EXPECT_THROW(op.find(cv::Mat1f::zeros(2, 2), g, GrayView::of(img)), pal::Error);
}

}  // namespace
}  // namespace cleaning::vision
