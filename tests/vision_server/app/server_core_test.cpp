// The vision server's request handling and per-frame pipeline, without LCM: templates
// loaded by clients are found again, ids are per client, every kind of bad request is
// refused and counted, frames are checked, free space and litter come out of a
// calibrated pipeline, and Flo tracking requests are checked.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pal/core/error.hpp"
#include "pal/core/params.hpp"
#include "vision_server/server/calibrator.hpp"
#include "vision_server/server/pipeline.hpp"
#include "vision_server/server/texture.hpp"

namespace cleaning::vision {
namespace {

cv::Mat1b noise_image(int w, int h, unsigned seed, double mean = 110, double sd = 25) {
  cv::Mat1f f(h, w);
  cv::RNG rng(seed);
  rng.fill(f, cv::RNG::NORMAL, mean, sd);
  cv::GaussianBlur(f, f, cv::Size(3, 3), 0.7);
  cv::Mat1b out;
  f.convertTo(out, CV_8U);
  return out;
}

image_t to_msg(const cv::Mat1b& img, int64_t frame) {
  image_t m;
  m.utime = frame * 33333;
  m.frame = frame;
  m.width = static_cast<int16_t>(img.cols);
  m.height = static_cast<int16_t>(img.rows);
  m.size = img.cols * img.rows;
  m.data.assign(img.begin(), img.end());
  return m;
}

vision_template_t load(const std::string& client, int id, int x, int y, int size = 16, int mag = 1, int r = 8) {
  vision_template_t t{};
  t.client = client;
  t.id = id;
  t.op = vision_template_t::OP_LOAD;
  t.size = static_cast<int8_t>(size);
  t.mag_x = t.mag_y = static_cast<int8_t>(mag);
  t.src_x = static_cast<int16_t>(x);
  t.src_y = static_cast<int16_t>(y);
  t.win_x = static_cast<int16_t>(x - r);
  t.win_y = static_cast<int16_t>(y - r);
  t.win_w = t.win_h = static_cast<int16_t>(2 * r + 1);
  t.track = true;
  return t;
}

TEST(TemplateService, LoadedTemplatesAreFoundWhereThePatchMoved) {
  const cv::Mat1b a = noise_image(320, 240, 1);
  cv::Mat1b b;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 3, 0, 1, -2);  // everything 3 right, 2 up
  cv::warpAffine(a, b, shift, a.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  TemplateService s;
  const GrayView ga{a.data, a.cols, a.rows, static_cast<std::ptrdiff_t>(a.step)};
  ASSERT_TRUE(s.handle(load("joh", 1, 100, 80), &ga).ok());
  ASSERT_TRUE(s.handle(load("joh", 2, 200, 150, 8, 2), &ga).ok());
  ASSERT_TRUE(s.handle(load("gui", 1, 50, 50, 8, 3), &ga).ok());  // the same id, another client
  EXPECT_EQ(s.size(), 3u);
  EXPECT_EQ(s.clients(), 2u);
  const GrayView gb{b.data, b.cols, b.rows, static_cast<std::ptrdiff_t>(b.step)};
  const auto res = s.match(gb, 5, 7);
  ASSERT_EQ(res.size(), 2u);
  EXPECT_EQ(res[0].client, "gui");
  EXPECT_EQ(res[1].client, "joh");
  EXPECT_EQ(res[1].frame, 7);
  ASSERT_EQ(res[1].n, 2);
  EXPECT_EQ(res[1].id[0], 1);
  EXPECT_EQ(res[1].x[0], 103);
  EXPECT_EQ(res[1].y[0], 78);
  EXPECT_EQ(res[1].sad[0], 0);
  EXPECT_EQ(res[1].id[1], 2);
  EXPECT_EQ(res[1].x[1], 203);
  EXPECT_EQ(res[1].y[1], 148);
  EXPECT_EQ(res[0].x[0], 53);
  EXPECT_EQ(res[0].y[0], 48);
  // Tracking: the window followed the match, so a further shift is still found.
  const auto again = s.match(gb, 6, 8);
  EXPECT_EQ(again[1].x[0], 103);
  EXPECT_EQ(s.engine().window(*s.engine_id("joh", 1)).centre_x(), 103);
}

TEST(TemplateService, MoveReloadAndRemove) {
  const cv::Mat1b a = noise_image(320, 240, 2);
  const GrayView g{a.data, a.cols, a.rows, static_cast<std::ptrdiff_t>(a.step)};
  TemplateService s;
  ASSERT_TRUE(s.handle(load("joh", 4, 100, 100), &g).ok());
  vision_template_t mv{};
  mv.client = "joh";
  mv.id = 4;
  mv.op = vision_template_t::OP_MOVE;
  mv.win_x = 150;
  mv.win_y = 120;  // size 0: keep the 17 x 17 window
  ASSERT_TRUE(s.handle(mv, &g).ok());
  const Window& w = s.engine().window(*s.engine_id("joh", 4));
  EXPECT_EQ(w, (Window{150, 120, 17, 17}));
  // The patch is now outside the window: the best match is elsewhere, SAD > 0.
  auto r = s.match(g, 0, 0);
  EXPECT_GT(r[0].sad[0], 0);
  // Reloading the id from the window's place makes it match there exactly.
  ASSERT_TRUE(s.handle(load("joh", 4, 158, 128), &g).ok());
  EXPECT_EQ(s.size(), 1u);
  r = s.match(g, 0, 0);
  EXPECT_EQ(r[0].sad[0], 0);
  EXPECT_EQ(r[0].x[0], 158);
  // A window wholly outside the frame: no valid position, sad -1.
  mv.win_x = 400;
  mv.win_w = 5;
  mv.win_h = 5;
  ASSERT_TRUE(s.handle(mv, &g).ok());
  r = s.match(g, 0, 0);
  EXPECT_EQ(r[0].sad[0], -1);
  vision_template_t rm = mv;
  rm.op = vision_template_t::OP_REMOVE;
  ASSERT_TRUE(s.handle(rm, &g).ok());
  EXPECT_EQ(s.size(), 0u);
  EXPECT_TRUE(s.match(g, 0, 0).empty());
  EXPECT_EQ(s.total_errors(), 0);
}

TEST(TemplateService, BadRequestsAreRefusedWithAReasonAndCounted) {
  const cv::Mat1b a = noise_image(320, 240, 3);
  const GrayView g{a.data, a.cols, a.rows, static_cast<std::ptrdiff_t>(a.step)};
  TemplateService s(2);
  struct Case {
    vision_template_t req;
    RequestError want;
    const char* says;
  };
  std::vector<Case> cases;
  auto with = [](vision_template_t t, auto f) {
    f(t);
    return t;
  };
  cases.push_back({with(load("joh", 1, 10, 10), [](auto& t) { t.op = 9; }), RequestError::kUnknownOp, "unknown op 9"});
  cases.push_back({with(load("joh", 1, 10, 10), [](auto& t) { t.op = vision_template_t::OP_MOVE; }), RequestError::kIdNotFound,
                   "has not loaded"});
  cases.push_back({with(load("joh", 1, 10, 10), [](auto& t) { t.op = vision_template_t::OP_REMOVE; }), RequestError::kIdNotFound,
                   "remove template 1"});
  cases.push_back({load("joh", 1, 310, 10), RequestError::kOutside, "outside the 320x240 frame"});
  cases.push_back({load("joh", 1, 10, 200, 16, 3), RequestError::kOutside, "magnified 3x3"});
  cases.push_back({load("joh", 1, -1, 10), RequestError::kOutside, "outside"});
  cases.push_back({load("joh", 1, 10, 10, 12), RequestError::kBadSize, "size 12"});
  cases.push_back({load("joh", 1, 10, 10, 8, 0), RequestError::kBadMag, "magnification 0x0"});
  cases.push_back({load("joh", 1, 10, 10, 8, 5), RequestError::kBadMag, "1..4"});
  cases.push_back({with(load("joh", 1, 10, 10), [](auto& t) { t.win_w = 0; }), RequestError::kBadWindow, "no positions"});
  cases.push_back({load("", 1, 10, 10), RequestError::kNoClient, "empty client"});
  cases.push_back({load("joh", -3, 10, 10), RequestError::kBadId, "negative"});
  for (const Case& c : cases) {
    const RequestOutcome o = s.handle(c.req, &g);
    EXPECT_EQ(o.error, c.want) << o.message;
    EXPECT_NE(o.message.find(c.says), std::string::npos) << o.message;
  }
  EXPECT_EQ(s.handle(load("joh", 1, 10, 10), nullptr).error, RequestError::kNoFrame);
  ASSERT_TRUE(s.handle(load("joh", 1, 10, 10), &g).ok());
  ASSERT_TRUE(s.handle(load("joh", 2, 10, 10), &g).ok());
  EXPECT_EQ(s.handle(load("joh", 3, 10, 10), &g).error, RequestError::kTooMany);
  EXPECT_TRUE(s.handle(load("joh", 2, 30, 30), &g).ok());  // a reload is not a new template
  EXPECT_EQ(s.errors(RequestError::kOutside), 3);
  EXPECT_EQ(s.errors(RequestError::kIdNotFound), 2);
  EXPECT_EQ(s.errors(RequestError::kBadMag), 2);
  EXPECT_EQ(s.total_errors(), static_cast<int64_t>(cases.size()) + 2);
  EXPECT_EQ(s.size(), 2u);
}

// A calibration from frames of a noise "carpet" (each a different part of it).
FreeSpaceCalibration noise_calibration() {
  CalibratorConfig cc;
  cc.frames = 8;
  cc.every = 1;
  cc.degree = 2;
  Calibrator cal(cc, 320, 240);
  for (unsigned i = 0; !cal.done(); ++i) {
    const cv::Mat1b f = noise_image(320, 240, 100 + i);
    cal.add(GrayView{f.data, f.cols, f.rows, static_cast<std::ptrdiff_t>(f.step)});
  }
  return cal.finish();
}

CameraModel camera() {
  CameraModel c;
  c.fx = c.fy = 290;
  c.height_m = 0.8;
  c.tilt_rad = 0.4363;
  c.forward_m = 0.12;
  return c;
}

TEST(Pipeline, FreeSpaceAndLitterFromACalibratedGrid) {
  PipelineConfig cfg;
  cfg.min_texture = 3.0;
  Pipeline p(cfg, noise_calibration());
  p.set_camera(camera());
  cv::Mat1b f = noise_image(320, 240, 999);
  cv::rectangle(f, cv::Rect(0, 0, 320, 40), cv::Scalar(110), cv::FILLED);          // a flat wall of carpet grey
  cv::circle(f, cv::Point(200, 170), 9, cv::Scalar(230), cv::FILLED);              // a pale pile
  const FrameOutput out = p.on_frame(to_msg(f, 1));
  ASSERT_TRUE(out.accepted) << out.error;
  ASSERT_TRUE(out.free_space);
  const free_space_t& fs = *out.free_space;
  ASSERT_EQ(fs.rows, 12);
  ASSERT_EQ(fs.cols, 16);
  int free_top = 0, free_rest = 0;
  for (int i = 0; i < fs.n; ++i) (i < 2 * 16 ? free_top : free_rest) += fs.is_free[static_cast<std::size_t>(i)];
  EXPECT_EQ(free_top, 0);            // flat: not carpet, although its SAD is low
  EXPECT_GT(free_rest, 10 * 16 - 12);  // the carpet, but for the pile's cells
  ASSERT_TRUE(out.litter);
  ASSERT_GE(out.litter->n, 1);
  EXPECT_NEAR(out.litter->u[0], 200, 12);
  EXPECT_NEAR(out.litter->v[0], 170, 12);
  const auto floor = camera().image_to_floor({out.litter->u[0], out.litter->v[0]});
  ASSERT_TRUE(floor);
  EXPECT_NEAR(out.litter->floor_x[0], floor->x(), 1e-4);
  EXPECT_NEAR(out.litter->floor_y[0], floor->y(), 1e-4);
  EXPECT_LT(out.litter->floor_y[0], 0);  // right of the image centre: to Joh's right
  EXPECT_GT(p.time(Stage::kFreeSpace).runs, 0);
  EXPECT_GT(p.time(Stage::kTotal).last_ms, 0);
}

// The texture test under dimmed lights: the carpet's texture falls with the light, the
// camera's noise on a flat wall does not, so min_texture * gain alone let the wall pass for
// textured at 0.6; noise_texture is the floor under it.
TEST(Pipeline, AFlatWallInDimLightIsNotFree) {
  cv::Mat1f f;
  noise_image(320, 240, 998).convertTo(f, CV_32F, 0.6);  // the carpet at light 0.6
  cv::Mat1f noise(40, 320);
  cv::RNG(5).fill(noise, cv::RNG::NORMAL, 0.6 * 110, 2.4);  // a flat wall of the carpet's grey, and the sensor's noise
  noise.copyTo(f(cv::Rect(0, 0, 320, 40)));
  cv::Mat1b img;
  f.convertTo(img, CV_8U);
  auto free_top = [&](double noise_texture) {
    PipelineConfig cfg;
    cfg.min_texture = 3.0;
    cfg.noise_texture = noise_texture;
    Pipeline p(cfg, noise_calibration());
    const FrameOutput out = p.on_frame(to_msg(img, 1));
    int n = 0;
    for (int i = 0; i < 2 * 16; ++i) n += out.free_space->is_free[static_cast<std::size_t>(i)];
    return n;
  };
  EXPECT_GT(free_top(0.0), 4) << "the wall no longer passes for carpet without the floor: this test shows nothing";
  EXPECT_EQ(free_top(2.4), 0);
}

TEST(Pipeline, ConfigValuesOutOfRangeNameTheirKey) {
  for (const auto& [key, yaml] : std::vector<std::pair<std::string, std::string>>{
           {"free_space.noise_texture", "free_space: {noise_texture: -1}"},
           {"litter.pale_ratio", "litter: {pale_ratio: -0.5}"},
           {"litter.min_pale_pixels", "litter: {min_pale_pixels: 0}"},
           {"litter.dark_ratio", "litter: {dark_ratio: 1.5}"},
           {"litter.max_dark_pixels", "litter: {max_dark_pixels: -1}"},
           {"litter.crossing_fraction", "litter: {crossing_fraction: 1.0}"},
           {"litter.min_carpet_around", "litter: {min_carpet_around: 2}"}}) {
    pal::Params p = pal::Params::parse(yaml, "test.yaml");
    try {
      PipelineConfig::from_params(p);
      ADD_FAILURE() << key << ": no error";
    } catch (const pal::Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(Pipeline, InconsistentFramesAreRefusedAndGapsCountedAsDropped) {
  Pipeline p(PipelineConfig{});
  image_t bad = to_msg(noise_image(32, 24, 1), 1);
  bad.size = 10;
  FrameOutput o = p.on_frame(bad);
  EXPECT_FALSE(o.accepted);
  EXPECT_NE(o.error.find("inconsistent"), std::string::npos);
  EXPECT_EQ(p.rejected_frames(), 1);
  EXPECT_TRUE(p.on_frame(to_msg(noise_image(32, 24, 1), 1)).accepted);
  EXPECT_TRUE(p.on_frame(to_msg(noise_image(32, 24, 1), 2)).accepted);
  EXPECT_TRUE(p.on_frame(to_msg(noise_image(32, 24, 1), 6)).accepted);
  EXPECT_EQ(p.frames(), 3);
  EXPECT_EQ(p.dropped_frames(), 3);
  // No calibration: no free space and no litter.
  EXPECT_FALSE(p.on_frame(to_msg(noise_image(32, 24, 1), 7)).free_space);
}

TEST(Pipeline, FreeSpaceNeedsFramesOfTheCalibratedSize) {
  Pipeline p(PipelineConfig{}, noise_calibration());
  const FrameOutput o = p.on_frame(to_msg(noise_image(160, 120, 1), 1));
  EXPECT_TRUE(o.accepted);
  EXPECT_FALSE(o.free_space);
  EXPECT_NE(o.error.find("calibration is for 320x240"), std::string::npos) << o.error;
}

TEST(Pipeline, TrackRequestsAreChecked) {
  Pipeline p(PipelineConfig{});
  vision_track_t t{};
  t.client = "joh";
  t.on = true;
  t.x = NAN;
  t.y = 0;
  t.heading = 0;
  EXPECT_FALSE(p.on_track(t).ok());
  EXPECT_EQ(p.bad_track_requests(), 1);
  t.x = t.y = t.heading = NAN;  // anywhere
  EXPECT_TRUE(p.on_track(t).ok());
  t.x = 1.5, t.y = 0.1, t.heading = 0.3;
  EXPECT_TRUE(p.on_track(t).ok());
  p.set_camera(camera());
  p.on_frame(to_msg(noise_image(320, 240, 5), 1));
  EXPECT_EQ(p.flo_state(), TrackState::kSearching);  // no marker in a noise image
  t.on = false;
  EXPECT_TRUE(p.on_track(t).ok());
  p.on_frame(to_msg(noise_image(320, 240, 5), 2));
  EXPECT_EQ(p.flo_state(), TrackState::kOff);
}

TEST(Texture, FlatIsZeroAndNoiseIsItsMeanDeviation) {
  cv::Mat1b flat(240, 320, uchar(90));
  GridGeometry g;
  g.cols = 4, g.rows = 3, g.dx = 80, g.dy = 80, g.x0 = 39.5, g.y0 = 39.5;
  const cv::Mat1f t0 = cell_texture(GrayView{flat.data, 320, 240, 320}, g);
  EXPECT_EQ(cv::countNonZero(t0), 0);
  cv::Mat1b checker(240, 320);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) checker(y, x) = (x + y) % 2 ? 100 : 80;
  const cv::Mat1f t1 = cell_texture(GrayView{checker.data, 320, 240, 320}, g);
  for (float v : t1) EXPECT_FLOAT_EQ(v, 10.0f);
}

}  // namespace
}  // namespace cleaning::vision
