// `live_view`: the operator's view of a run, from LCM alone: in a window where there is a
// display, or as a PNG rewritten every second (--png FILE) for a headless machine.
#include <filesystem>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "pal/unit/unit.hpp"
#include "sim/world/scenario.hpp"
#include "unix_host/gui/view.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("live_view", "live_view: the lab, the robots, their behaviours and the processes, live");
  std::string scenario = pal::config_dir() + "/scenarios/lab.yaml";
  std::string png;
  double ppm = 60;
  m.app().add_option("--scenario", scenario, "the run's scenario (for the floor plan)")->capture_default_str();
  m.app().add_option("--png", png, "write the view to this PNG every second instead of a window");
  m.app().add_option("--px-per-m", ppm, "scale")->capture_default_str();
  std::unique_ptr<unix_host::LiveView> view;
  bool window = false;
  return m.run(argc, argv, [&](pal::Unit& u) {
    auto& p = u.params();
    const double fps = p.get<double>("fps", 10.0);
    view = std::make_unique<unix_host::LiveView>(cleaning::sim::loadScenario(scenario), ppm);
    auto& l = u.lcm();
    l.subscribe<cleaning::sim_truth_t>("SIM_TRUTH", [&](const auto& x, const std::string&, int64_t) { view->on_truth(x); });
    l.subscribe<cleaning::sim_litter_t>("SIM_LITTER", [&](const auto& x, const std::string&, int64_t) { view->on_litter(x); });
    l.subscribe<cleaning::sim_metrics_t>("SIM_METRICS", [&](const auto& x, const std::string&, int64_t) { view->on_metrics(x); });
    l.subscribe<cleaning::sim_clock_t>("SIM_CLOCK", [&](const auto& x, const std::string&, int64_t) { view->on_clock(x); }, 1000);
    l.subscribe<cleaning::abba_state_t>("ABBA_STATE_.*", [&](const auto& x, const std::string&, int64_t) { view->on_abba(x); });
    l.subscribe<cleaning::health_t>("HEALTH", [&](const auto& x, const std::string&, int64_t) { view->on_health(x); }, 100);
    window = png.empty() && std::getenv("DISPLAY") != nullptr;
    if (png.empty() && !window) throw pal::Error("no display: give --png FILE to write the view to a file");
    int64_t last_png = -1000000000;
    u.every(fps, "render", [&, window, last_png](int64_t now) mutable {
      const cv::Mat img = view->render();
      if (window) {
        cv::imshow("robot cleaning", img);
        if (cv::waitKey(1) == 27) u.stop();
      } else if (now - last_png >= 1000000) {
        last_png = now;
        const std::string tmp = png + ".tmp.png";
        cv::imwrite(tmp, img);
        std::filesystem::rename(tmp, png);   // readers never see half a picture
      }
    });
  });
}
