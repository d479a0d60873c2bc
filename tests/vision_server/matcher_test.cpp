// The tracking engine: every ISA equals the pixel-by-pixel definition, windows clip at
// the borders, the first minimum is found, tracking windows follow a moving patch.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "pal/core/error.hpp"
#include "vision_server/matcher/engine.hpp"

namespace cleaning::vision {

// Readable failure messages for windows.
void PrintTo(const Window& w, std::ostream* os) { *os << "{" << w.x << ", " << w.y << ", " << w.width << "x" << w.height << "}"; }

namespace {

cv::Mat random_image(int w, int h, std::mt19937& rng) {
  cv::Mat m(h, w, CV_8UC1);
  std::uniform_int_distribution<int> d(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(d(rng));
  return m;
}

Template random_template(int size, int mx, int my, std::mt19937& rng) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(size * size));
  std::uniform_int_distribution<int> d(0, 255);
  for (auto& p : px) p = static_cast<std::uint8_t>(d(rng));
  return Template(size, mx, my, px);
}

std::vector<Isa> supported_isas() {
  std::vector<Isa> v;
  for (Isa i : {Isa::kScalar, Isa::kSse2, Isa::kAvx2})
    if (isa_supported(i)) v.push_back(i);
  return v;
}

TEST(Matcher, EveryIsaEqualsTheDefinitionAtEveryPosition) {
  ASSERT_TRUE(isa_supported(Isa::kSse2));
  if (!isa_supported(Isa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2; SSE2 checked by the other tests";
  std::mt19937 rng(1997);
  int checked = 0;
  for (int size : {8, 16})
    for (int mx = 1; mx <= 4; ++mx)
      for (int my = 1; my <= 4; ++my)
        for (int trial = 0; trial < 3; ++trial) {
          const int w = 70 + trial * 37, h = 66 + trial * 13;  // odd sizes and strides
          cv::Mat img = random_image(w, h, rng);
          const GrayView v = GrayView::of(img);
          // Half the templates are random, half are patches (so the minimum is 0 somewhere).
          Template t = random_template(size, mx, my, rng);
          if (trial == 1) t = Template::capture(v, 5, 3, size, mx, my);
          // A window larger than the valid range, so it is clipped on every side.
          const Window win{-7, -5, w + 9, h + 6};
          std::vector<MatchResult> per_isa;
          std::vector<Surface> surfaces;
          for (Isa isa : supported_isas()) {
            TemplateMatcher m(isa);
            const int id = m.add(t, win);
            m.keep_surface(id, true);
            per_isa.push_back(m.match(v).at(0));
            surfaces.push_back(m.surface(id));
          }
          const Window& c = surfaces[0].window;
          ASSERT_EQ(c, (Window{0, 0, w - t.span_x() + 1, h - t.span_y() + 1}));
          std::uint32_t ref_best = UINT32_MAX;
          int ref_x = -1, ref_y = -1;
          for (int y = c.y; y < c.y + c.height; ++y)
            for (int x = c.x; x < c.x + c.width; ++x) {
              const std::uint32_t ref = sad_reference(v, t, x, y);
              if (ref < ref_best) ref_best = ref, ref_x = x, ref_y = y;
              for (std::size_t k = 0; k < surfaces.size(); ++k)
                ASSERT_EQ(surfaces[k].at(x, y), ref) << "isa " << isa_name(supported_isas()[k]) << " size " << size
                                                     << " mag " << mx << "x" << my << " at " << x << "," << y;
              ++checked;
            }
          for (const MatchResult& r : per_isa) {
            EXPECT_TRUE(r.valid);
            EXPECT_EQ(r.x, ref_x);
            EXPECT_EQ(r.y, ref_y);
            EXPECT_EQ(r.sad, ref_best);
          }
          if (trial == 1) {
            EXPECT_EQ(ref_best, 0u);
          }
        }
  EXPECT_GT(checked, 100000);
}

TEST(Matcher, ManySmallWindowsAgreeAcrossIsas) {
  // The benchmark's shape (many +-8 windows) on a 320x240 frame, with mixed sizes.
  std::mt19937 rng(7);
  cv::Mat img = random_image(320, 240, rng);
  const GrayView v = GrayView::of(img);
  std::vector<TemplateMatcher> ms;
  for (Isa isa : supported_isas()) ms.emplace_back(isa);
  std::uniform_int_distribution<int> px(-12, 330), py(-12, 250), sz(0, 1), mg(1, 4);
  for (int i = 0; i < 400; ++i) {
    const int size = sz(rng) ? 16 : 8;
    const Template t = random_template(size, mg(rng), mg(rng), rng);
    const Window w = Window::around(px(rng), py(rng), 8, 8);
    for (auto& m : ms) m.add(t, w);
  }
  const auto ref = ms[0].match(v);
  int valid = 0;
  for (std::size_t k = 1; k < ms.size(); ++k) {
    const auto& got = ms[k].match(v);
    ASSERT_EQ(got.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
      ASSERT_EQ(got[i].valid, ref[i].valid) << i;
      ASSERT_EQ(got[i].searched, ref[i].searched) << i;
      if (!ref[i].valid) continue;
      EXPECT_EQ(got[i].x, ref[i].x) << i;
      EXPECT_EQ(got[i].y, ref[i].y) << i;
      EXPECT_EQ(got[i].sad, ref[i].sad) << i;
      EXPECT_EQ(ref[i].sad, sad_reference(v, ms[0].templ(ref[i].id), ref[i].x, ref[i].y));
      ++valid;
    }
  }
  EXPECT_GT(valid, 300);
}

TEST(Matcher, WindowsClipAtTheImageBorders) {
  std::mt19937 rng(3);
  cv::Mat img = random_image(64, 48, rng);
  const GrayView v = GrayView::of(img);
  for (Isa isa : supported_isas()) {
    TemplateMatcher m(isa);
    // A patch touching the bottom-right corner: its position is the last valid one.
    const Template corner = Template::capture(v, 64 - 31, 48 - 16, 16, 2, 1);
    const int a = m.add(corner, Window::around(36, 36, 8, 8));
    const Template origin = Template::capture(v, 0, 0, 8, 1, 3);
    const int b = m.add(origin, Window::around(-3, -2, 8, 8));
    const int outside = m.add(origin, Window{70, 10, 5, 5});
    const int left = m.add(origin, Window{-20, 10, 15, 5});  // ends at x = -6
    m.match(v);
    const MatchResult& ra = m.result(a);
    EXPECT_TRUE(ra.valid);
    EXPECT_EQ(ra.searched, (Window{28, 28, 33 - 28 + 1, 32 - 28 + 1}));
    EXPECT_EQ(ra.x, 33);
    EXPECT_EQ(ra.y, 32);
    EXPECT_EQ(ra.sad, 0u);
    const MatchResult& rb = m.result(b);
    EXPECT_TRUE(rb.valid);
    EXPECT_EQ(rb.searched, (Window{0, 0, 6, 7}));
    EXPECT_EQ(rb.x, 0);
    EXPECT_EQ(rb.y, 0);
    EXPECT_EQ(rb.sad, 0u);
    EXPECT_FALSE(m.result(outside).valid);
    EXPECT_EQ(m.result(outside).searched.count(), 0);
    EXPECT_FALSE(m.result(left).valid);
  }
}

TEST(Matcher, FindsThePlantedMinimumAndTheFirstOfTies) {
  std::mt19937 rng(11);
  for (Isa isa : supported_isas())
    for (int size : {8, 16}) {
      cv::Mat img = random_image(120, 90, rng);
      const Template t = random_template(size, 1, 1, rng);
      // Plant two copies; the search must return the first in raster order.
      auto plant = [&](int x0, int y0) {
        for (int j = 0; j < size; ++j)
          for (int i = 0; i < size; ++i) img.at<std::uint8_t>(y0 + j, x0 + i) = t.at(i, j);
      };
      plant(61, 40);
      plant(37, 52);  // lower row, further left: comes second in raster order
      TemplateMatcher m(isa);
      const int id = m.add(t, Window{20, 30, 60, 30});
      const MatchResult r = m.match(GrayView::of(img)).at(0);
      EXPECT_EQ(r.sad, 0u);
      EXPECT_EQ(r.x, 61) << isa_name(isa);
      EXPECT_EQ(r.y, 40);
      plant(20, 40);  // same row, further left: now first
      m.set_window(id, Window{20, 30, 60, 30});
      const MatchResult r2 = m.match(GrayView::of(img)).at(0);
      EXPECT_EQ(r2.x, 20);
      EXPECT_EQ(r2.y, 40);
    }
}

TEST(Matcher, TrackingWindowFollowsAMovingPatch) {
  std::mt19937 rng(5);
  const cv::Mat background = random_image(200, 160, rng);
  const cv::Mat patch = random_image(24, 24, rng);
  for (Isa isa : supported_isas()) {
    TemplateMatcher m(isa);
    int px = 30, py = 40;
    cv::Mat frame = background.clone();
    patch.copyTo(frame(cv::Rect(px, py, 24, 24)));
    const int tracked = m.add(Template::capture(GrayView::of(frame), px + 4, py + 4, 16), Window::around(px + 4, py + 4, 8, 8), true);
    const int fixed = m.add(m.templ(tracked), Window::around(px + 4, py + 4, 8, 8), false);
    std::uniform_int_distribution<int> step(-6, 6);
    int fixed_lost = 0;
    for (int f = 0; f < 60; ++f) {
      px = std::clamp(px + step(rng) + 2, 0, 200 - 24);  // drifts right and wanders
      py = std::clamp(py + step(rng) + 1, 0, 160 - 24);
      frame = background.clone();
      patch.copyTo(frame(cv::Rect(px, py, 24, 24)));
      m.match(GrayView::of(frame));
      const MatchResult& r = m.result(tracked);
      ASSERT_EQ(r.sad, 0u) << "frame " << f;
      ASSERT_EQ(r.x, px + 4);
      ASSERT_EQ(r.y, py + 4);
      EXPECT_EQ(m.window(tracked), Window::around(px + 4, py + 4, 8, 8));
      if (m.result(fixed).x != px + 4 || m.result(fixed).y != py + 4) ++fixed_lost;
    }
    EXPECT_GT(fixed_lost, 30) << "a window that does not move loses the patch";
    EXPECT_EQ(m.window(fixed), Window::around(34, 44, 8, 8));
  }
}

TEST(Matcher, BadInputIsRejectedWithAClearError) {
  std::mt19937 rng(1);
  cv::Mat img = random_image(40, 30, rng);
  const GrayView v = GrayView::of(img);
  EXPECT_THROW(Template::capture(v, 0, 0, 12), pal::Error);
  EXPECT_THROW(Template::capture(v, 0, 0, 8, 5, 1), pal::Error);
  try {
    (void)Template::capture(v, 30, 0, 8, 2, 1);
    FAIL();
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find("(30, 0)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GrayView::of(cv::Mat(4, 4, CV_8UC3)), pal::Error);
  TemplateMatcher m(Isa::kScalar);
  EXPECT_THROW(m.set_window(3, Window{}), pal::Error);
  const int id = m.add(Template(), Window{0, 0, 3, 3});
  EXPECT_THROW(m.surface(id), pal::Error);
  m.remove(id);
  EXPECT_FALSE(m.contains(id));
  EXPECT_THROW(m.result(id), pal::Error);
  EXPECT_THROW(isa_from_name("neon"), pal::Error);
  EXPECT_EQ(isa_from_name("avx2"), Isa::kAvx2);
}

}  // namespace
}  // namespace cleaning::vision
