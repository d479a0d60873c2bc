// How fast the simulated laboratory runs: sim seconds per wall second for the standard
// lab with both robots moving, tools on, whiskers and sonar read at 100 Hz and Joh's
// camera rendered at 30 Hz (target: at least 20), and the cost of one camera frame.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "sim/world/world.hpp"

namespace cleaning::sim {
namespace {

Scenario lab() { return loadScenario(std::string(CLEANING_SOURCE_DIR) + "/config/scenarios/lab.yaml"); }

// One sim second of a scripted run: both robots wander by changing wheel speeds.
struct LabRun {
  World w{lab()};
  int flo = w.robotIndex("flo"), joh = w.robotIndex("joh");
  double next_frame = 0;
  cv::Mat image;
  LabRun() {
    w.setTool(flo, true);
    w.setTool(joh, true);
  }
  void second(bool camera) {
    const double end = w.time() + 1.0 - 1e-9;
    while (w.time() < end) {
      const double t = w.time();
      w.setWheelCommand(flo, 5.0 + 2.0 * std::sin(0.3 * t), 5.0 - 2.0 * std::sin(0.3 * t));
      w.setWheelCommand(joh, 4.0 + 2.0 * std::cos(0.2 * t), 4.0 - 1.0 * std::cos(0.2 * t));
      benchmark::DoNotOptimize(w.whiskers(flo));
      benchmark::DoNotOptimize(w.sonar(flo));
      benchmark::DoNotOptimize(w.sonar(joh));
      benchmark::DoNotOptimize(w.bump(joh));
      for (int i = 0; i < 10; ++i) w.step();
      if (camera && w.time() >= next_frame) {
        w.renderCamera(joh, image);
        next_frame += 1.0 / w.cameraModel(joh).fps;
      }
    }
  }
};

void BM_LabSimSecond(benchmark::State& state) {
  const bool camera = state.range(0) != 0;
  LabRun run;
  for (auto _ : state) run.second(camera);
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(camera ? "camera 30 Hz" : "no camera");
}
// rtf counts wall-clock seconds (UseRealTime); the CPU column shows the process's own share.
BENCHMARK(BM_LabSimSecond)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

void BM_PhysicsStep(benchmark::State& state) {
  LabRun run;
  run.w.setWheelCommand(run.flo, 5, 4);
  run.w.setWheelCommand(run.joh, 4, 5);
  for (auto _ : state) run.w.step();
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

void BM_CameraFrame(benchmark::State& state) {
  LabRun run;
  run.w.advance(0.5);
  cv::Mat img;
  for (auto _ : state) {
    run.w.renderCamera(run.joh, img);
    benchmark::DoNotOptimize(img.data);
  }
}
BENCHMARK(BM_CameraFrame)->Unit(benchmark::kMicrosecond);

void BM_Sensors100Hz(benchmark::State& state) {  // one tick's whiskers and both sonar rings
  LabRun run;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run.w.whiskers(run.flo));
    benchmark::DoNotOptimize(run.w.sonar(run.flo));
    benchmark::DoNotOptimize(run.w.sonar(run.joh));
  }
}
BENCHMARK(BM_Sensors100Hz)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cleaning::sim
BENCHMARK_MAIN();
