// Free space from real sim images of the laboratory against the true layout in view
// (which pixels see carpet before any obstacle), before calibration (a flat lens model)
// and after (the degree-4 polynomial), with the same carpet templates and frames; and the
// committed config/vision/free_space_joh.yaml is what the calibration tool gives.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/vision_server/accuracy/accuracy_common.hpp"
#include "tests/vision_server/accuracy/truth.hpp"
#include "vision_server/server/pipeline.hpp"

namespace cleaning::vision::simscene {
namespace {

struct Counts {
  int tp_free = 0, fp_free = 0, fn_free = 0, tp_occ = 0, cells = 0, correct = 0;
  double iou_free() const { return tp_free / static_cast<double>(tp_free + fp_free + fn_free); }
  double iou_occupied() const { return tp_occ / static_cast<double>(tp_occ + fp_free + fn_free); }
  double accuracy() const { return correct / static_cast<double>(cells); }
};

struct Pose {
  double x, y, deg;
};
// Joh around the lab (config/scenarios/lab.yaml), looking at walls, cabinets, equipment,
// desks and chairs, the pole, the book and open floor.
const std::vector<Pose> kPoses = {{4.0, 1.0, 90},  {2.5, 5.2, 0},   {7.0, 3.0, 180}, {6.0, 6.9, -80}, {3.0, 2.8, 45},
                                  {8.6, 2.4, 90},  {1.8, 1.6, 20},  {5.5, 1.3, 0},   {6.8, 5.4, 30},  {2.2, 4.5, -60},
                                  {8.0, 6.8, 200}, {4.2, 6.0, 150}};

// The server's free-space grid for one frame.
cv::Mat1b server_free(const FreeSpaceCalibration& cal, double min_texture, const image_t& img) {
  PipelineConfig cfg;
  cfg.min_texture = min_texture;
  Pipeline p(cfg, cal);
  const FrameOutput out = p.on_frame(img);
  EXPECT_TRUE(out.free_space.has_value());
  cv::Mat1b f(out.free_space->rows, out.free_space->cols);
  for (int i = 0; i < out.free_space->n; ++i) f(i / f.cols, i % f.cols) = out.free_space->is_free[static_cast<std::size_t>(i)];
  return f;
}

TEST(FreeSpaceAccuracy, LabViewsBeforeAndAfterCalibration) {
  // before: a flat lens model; after: the lens polynomial (the paper's method); server:
  // the polynomial and the texture test (config/vision_server.yaml, min_texture 3).
  Counts before, after, server;
  for (const Pose& p : kPoses) {
    auto w = lab_world("lab", p.x, p.y, p.deg, 1997);
    const int joh = w->robotIndex("joh");
    const image_t img = image_message(render(*w, joh), 1, 33333);
    const cv::Mat1b fb = server_free(calibration(0), 0, img), fa = server_free(calibration(4), 0, img),
                    fs = server_free(calibration(4), 3.0, img);
    const CarpetGrid grid(calibration(4).grid, img.width, img.height);
    const cv::Mat1f truth = FloorTruth(*w, joh).cell_fraction(grid.geometry());
    Counts one;
    for (auto [res, c] : {std::pair{&fb, &before}, std::pair{&fa, &after}, std::pair{&fs, &server}})
      for (int r = 0; r < truth.rows; ++r)
        for (int k = 0; k < truth.cols; ++k) {
          const bool t = truth(r, k) >= 0.5, f = (*res)(r, k) != 0;
          for (Counts* x : {c, res == &fs ? &one : nullptr}) {
            if (!x) continue;
            ++x->cells;
            x->correct += t == f;
            x->tp_free += t && f;
            x->fp_free += f && !t;
            x->fn_free += t && !f;
            x->tp_occ += !t && !f;
          }
        }
    std::printf("  Joh at (%.1f, %.1f, %3.0f deg): server free-space IoU %.3f, occupied IoU %.3f\n", p.x, p.y, p.deg,
                one.iou_free(), one.iou_occupied());
  }
  std::printf("free space over %zu lab views (%d cells each):\n", kPoses.size(), after.cells);
  for (auto [name, c] : {std::pair{"before calibration (flat)", &before}, std::pair{"after calibration (lens)", &after},
                         std::pair{"server (lens + texture)", &server}})
    std::printf("  %-28s IoU(free) %.3f  IoU(occupied) %.3f  cell accuracy %.3f\n", name, c->iou_free(), c->iou_occupied(),
                c->accuracy());
  EXPECT_GT(server.iou_free(), after.iou_free());
  EXPECT_GT(server.iou_occupied(), after.iou_occupied());
  // Measured 0.885 and 0.643 (seeded: the same every run).
  EXPECT_GE(server.iou_free(), 0.87);
  EXPECT_GE(server.iou_occupied(), 0.62);
  EXPECT_GE(server.accuracy(), 0.89);
}

TEST(FreeSpaceAccuracy, CalibrationFlattensBareCarpet) {
  const FreeSpaceCalibration& lens = calibration(4);
  const FreeSpaceCalibration& flat = calibration(0);
  std::printf("bare-carpet spread (std/mean of the grid values): raw %.3f, flat model %.3f, lens polynomial %.3f\n", lens.spread_raw,
              flat.spread_normalised, lens.spread_normalised);
  EXPECT_NEAR(flat.spread_normalised, flat.spread_raw, 1e-9);
  EXPECT_LT(lens.spread_normalised, 0.9 * lens.spread_raw);
}

TEST(FreeSpaceAccuracy, CommittedCalibrationIsTheToolsOutput) {
  const auto committed = server_calibration();
  const FreeSpaceCalibration& lens = calibration(4);
  EXPECT_EQ(committed.lens.degree(), lens.lens.degree());
  ASSERT_EQ(committed.lens.coefficients().size(), lens.lens.coefficients().size());
  for (std::size_t i = 0; i < lens.lens.coefficients().size(); ++i)
    EXPECT_NEAR(committed.lens.coefficients()[i], lens.lens.coefficients()[i], 1e-6 * (1 + std::abs(lens.lens.coefficients()[i])));
  EXPECT_NEAR(committed.threshold, lens.threshold, 1e-6);
  ASSERT_EQ(committed.carpet.size(), lens.carpet.size());
  for (std::size_t i = 0; i < lens.carpet.size(); ++i)
    EXPECT_TRUE(std::equal(lens.carpet[i].pixels(), lens.carpet[i].pixels() + 256, committed.carpet[i].pixels()));
}

}  // namespace
}  // namespace cleaning::vision::simscene
