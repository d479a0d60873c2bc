#pragma once
// Fixed-rate tasks. The schedule is driven from outside (a wall-clock loop or sim
// ticks), so the same task runs identically in real time and in lockstep.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pal/core/stats.hpp"

namespace pal {

struct TaskStats {
  int64_t runs = 0;
  int64_t overruns = 0;      // runs that started more than one period late, or ran longer than one
  int64_t skipped = 0;       // periods skipped to catch up
  RunningStats jitter_us;    // lateness of each start against its deadline
  RunningStats duration_us;
};

class PeriodicTask {
 public:
  using Fn = std::function<void(int64_t now_us)>;
  PeriodicTask(std::string name, double rate_hz, Fn fn);

  const std::string& name() const { return name_; }
  int64_t period_us() const { return period_us_; }
  int64_t next_deadline_us() const { return next_us_; }
  const TaskStats& stats() const { return stats_; }

  // Starts the schedule at `start_us` (first run due then).
  void start(int64_t start_us);
  // Runs the task if due at `now_us`; `elapsed_us` measures its duration.
  // Returns true if it ran. A task late by several periods runs once and the
  // missed periods are counted as skipped (catching up would only add load).
  bool poll(int64_t now_us, const std::function<int64_t()>& elapsed_clock_us);

 private:
  std::string name_;
  int64_t period_us_;
  Fn fn_;
  int64_t next_us_ = 0;
  bool started_ = false;
  TaskStats stats_;
};

// Several tasks sharing one loop.
class TaskSet {
 public:
  PeriodicTask& add(std::string name, double rate_hz, PeriodicTask::Fn fn);
  void start(int64_t start_us);
  // Runs every due task; returns the number that ran.
  int poll(int64_t now_us, const std::function<int64_t()>& elapsed_clock_us);
  // The earliest next deadline, or INT64_MAX with no task.
  int64_t next_deadline_us() const;
  const std::vector<PeriodicTask>& tasks() const { return tasks_; }
  TaskStats totals() const;

 private:
  std::vector<PeriodicTask> tasks_;
};

}  // namespace pal
