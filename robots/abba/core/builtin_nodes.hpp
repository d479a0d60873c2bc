#pragma once
// The node types of the scripted world (spec, "The scripted world") and a timer.
#include <utility>
#include <vector>

#include "robots/abba/core/nodes.hpp"

namespace abba {

// Holds its value until a script or a CM's effects set it.
class ScriptedFd final : public FeatureDetector {
 public:
  explicit ScriptedFd(double init) : value_(init) {}
  double update(const FdContext&) override { return value_; }
  bool set(double confidence, const FdContext&) override {
    value_ = confidence;
    return true;
  }

 private:
  double value_;
};

// True (1) once period_s has passed since it was last restarted, else 0. Setting it to a
// value <= 0.5 restarts it (a CM's effect {Timer: 0}); above 0.5 makes it expire now.
class TimerFd final : public FeatureDetector {
 public:
  explicit TimerFd(double period_s) : period_s_(period_s) {}
  double update(const FdContext& ctx) override;
  bool set(double confidence, const FdContext& ctx) override;
  double period_s() const { return period_s_; }

 private:
  double period_s_;
  double start_s_ = 0.0;
  bool started_ = false;
  bool expired_ = false;
};

// Applies its effects once per activation, when it has been active `duration` ticks; then
// reports Finished if `finish` (so that a CM whose effect fails still ends and is learnt
// from), else keeps running until deselected.
class ScriptedCm final : public CompetenceModule {
 public:
  ScriptedCm(std::vector<std::pair<FdId, double>> effects, int duration, bool finish)
      : effects_(std::move(effects)), duration_(duration), finish_(finish) {}
  CmStatus iterate(CmContext& ctx) override;
  // Tests change a CM's effects mid-run (an obstacle appears: its effect stops happening).
  void set_effects(std::vector<std::pair<FdId, double>> effects) { effects_ = std::move(effects); }
  const std::vector<std::pair<FdId, double>>& effects() const { return effects_; }

 private:
  std::vector<std::pair<FdId, double>> effects_;
  int duration_;
  bool finish_;
};

}  // namespace abba
