#pragma once
// The operator's live view (the UNIX host's GUI in the original): the lab from above with
// the robots, people and litter as the sim reports them, each robot's active behaviour and
// activations from its ABBA network, and every process's health.
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cleaning/abba_state_t.hpp"
#include "cleaning/health_t.hpp"
#include "cleaning/sim_clock_t.hpp"
#include "cleaning/sim_litter_t.hpp"
#include "cleaning/sim_metrics_t.hpp"
#include "cleaning/sim_truth_t.hpp"
#include "sim/world/floor_plan.hpp"
#include "sim/world/scenario.hpp"

namespace unix_host {

class LiveView {
 public:
  LiveView(const cleaning::sim::Scenario& scenario, double px_per_m);

  void on_truth(const cleaning::sim_truth_t& m);
  void on_litter(const cleaning::sim_litter_t& m) { litter_ = m; have_litter_ = true; }
  void on_metrics(const cleaning::sim_metrics_t& m) { metrics_ = m; have_metrics_ = true; }
  void on_clock(const cleaning::sim_clock_t& m) { clock_ = m; have_clock_ = true; }
  void on_abba(const cleaning::abba_state_t& m) { abba_[m.robot] = m; }
  void on_health(const cleaning::health_t& m) { health_[m.name] = m; }

  // The picture now.
  cv::Mat render() const;

 private:
  cv::Point px(double x, double y) const;
  void draw_panel(cv::Mat& img) const;

  cleaning::sim::Scenario scenario_;
  double ppm_;
  cv::Mat background_;   // floor, wall zone, furniture: drawn once
  int panel_w_ = 330;
  cleaning::sim_truth_t truth_;
  bool have_truth_ = false;
  std::map<std::string, std::vector<cv::Point>> trails_;
  cleaning::sim_litter_t litter_;
  bool have_litter_ = false;
  cleaning::sim_metrics_t metrics_;
  bool have_metrics_ = false;
  cleaning::sim_clock_t clock_;
  bool have_clock_ = false;
  std::map<std::string, cleaning::abba_state_t> abba_;
  std::map<std::string, cleaning::health_t> health_;
};

}  // namespace unix_host
