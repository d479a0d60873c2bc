// The MEP benchmark at 100 times its capacity: 10,000 templates of 16x16, each searched
// +-8 px in a 320x240 frame, per frame on one core. Our engine with each ISA and OpenCV
// matchTemplate (TM_SQDIFF, one call per window over the same 17x17 positions) in the
// same run. Target: under 33.3 ms per frame (30 Hz) and ahead of OpenCV.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "vision_server/matcher/engine.hpp"

namespace cleaning::vision {
namespace {

constexpr int kWidth = 320, kHeight = 240, kSize = 16, kRadius = 8;
// The searched frame is the reference moved by this much (templates move with it).
const cv::Point kShift{-3, 2};

struct Scene {
  cv::Mat reference;            // templates are cut from this frame
  cv::Mat frame;                // the frame searched: the scene moved by kShift
  std::vector<cv::Point> at;    // each template's capture position
  std::vector<Template> templates;
};

// Carpet-like texture: noise smoothed a little, so SAD surfaces have a clear minimum.
cv::Mat texture(int w, int h, unsigned seed) {
  cv::Mat m(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(m, m, cv::Size(0, 0), 1.0);
  cv::normalize(m, m, 0, 255, cv::NORM_MINMAX);
  return m;
}

const Scene& scene(int n) {
  static Scene s;
  if (static_cast<int>(s.templates.size()) == n) return s;
  const cv::Mat big = texture(kWidth + 16, kHeight + 16, 1997);
  s.reference = big(cv::Rect(8, 8, kWidth, kHeight)).clone();
  s.frame = big(cv::Rect(8 - kShift.x, 8 - kShift.y, kWidth, kHeight)).clone();
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> ux(0, kWidth - kSize), uy(0, kHeight - kSize);
  s.at.clear();
  s.templates.clear();
  const GrayView ref = GrayView::of(s.reference);
  for (int i = 0; i < n; ++i) {
    s.at.emplace_back(ux(rng), uy(rng));
    s.templates.push_back(Template::capture(ref, s.at.back().x, s.at.back().y, kSize));
  }
  return s;
}

void BM_Engine(benchmark::State& state, Isa isa) {
  if (!isa_supported(isa)) {
    state.SkipWithError("ISA not supported by this CPU");
    return;
  }
  const int n = static_cast<int>(state.range(0));
  const Scene& s = scene(n);
  TemplateMatcher m(isa);
  for (int i = 0; i < n; ++i) m.add(s.templates[static_cast<std::size_t>(i)], Window::around(s.at[static_cast<std::size_t>(i)].x, s.at[static_cast<std::size_t>(i)].y, kRadius, kRadius));
  const GrayView frame = GrayView::of(s.frame);
  long found = 0;
  for (auto _ : state) {
    const auto& r = m.match(frame);
    benchmark::DoNotOptimize(r.data());
    found = 0;
    for (std::size_t i = 0; i < r.size(); ++i) found += r[i].x == s.at[i].x + kShift.x && r[i].y == s.at[i].y + kShift.y;
  }
  state.counters["templates"] = n;
  state.counters["templates_per_s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["correct"] = static_cast<double>(found);  // best position = true displacement
}

void BM_OpenCvMatchTemplate(benchmark::State& state) {
  cv::setNumThreads(1);  // one core, like ours
  const int n = static_cast<int>(state.range(0));
  const Scene& s = scene(n);
  std::vector<cv::Mat> templ;
  std::vector<cv::Rect> roi;
  for (int i = 0; i < n; ++i) {
    const cv::Point p = s.at[static_cast<std::size_t>(i)];
    templ.push_back(s.reference(cv::Rect(p.x, p.y, kSize, kSize)).clone());
    // Positions p-8 .. p+8 clipped to the frame, exactly as our engine clips them.
    const int x0 = std::max(0, p.x - kRadius), y0 = std::max(0, p.y - kRadius);
    const int x1 = std::min(kWidth - kSize, p.x + kRadius), y1 = std::min(kHeight - kSize, p.y + kRadius);
    roi.emplace_back(x0, y0, x1 - x0 + kSize, y1 - y0 + kSize);
  }
  cv::Mat result;
  long found = 0;
  for (auto _ : state) {
    found = 0;
    for (int i = 0; i < n; ++i) {
      cv::matchTemplate(s.frame(roi[static_cast<std::size_t>(i)]), templ[static_cast<std::size_t>(i)], result, cv::TM_SQDIFF);
      double minv;
      cv::Point minp;
      cv::minMaxLoc(result, &minv, nullptr, &minp, nullptr);
      const cv::Point at = roi[static_cast<std::size_t>(i)].tl() + minp;
      found += at == s.at[static_cast<std::size_t>(i)] + kShift;
      benchmark::DoNotOptimize(minv);
    }
  }
  state.counters["templates"] = n;
  state.counters["templates_per_s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["correct"] = static_cast<double>(found);
}

BENCHMARK_CAPTURE(BM_Engine, avx2, Isa::kAvx2)->Arg(100)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Engine, sse2, Isa::kSse2)->Arg(100)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Engine, scalar, Isa::kScalar)->Arg(100)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvMatchTemplate)->Arg(100)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cleaning::vision

int main(int argc, char** argv) {
  using namespace cleaning::vision;
  benchmark::AddCustomContext("best_isa", std::string(isa_name(best_isa())));
  benchmark::AddCustomContext("opencv", CV_VERSION);
  benchmark::AddCustomContext("opencv_ipp", cv::ipp::useIPP() ? cv::ipp::getIppVersion() : "off");
  benchmark::AddCustomContext("target_ms_per_frame", "33.3 for 10000 templates (30 Hz)");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
