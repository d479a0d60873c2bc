#include "pal/core/periodic.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "pal/core/error.hpp"

namespace pal {

PeriodicTask::PeriodicTask(std::string name, double rate_hz, Fn fn)
    : name_(std::move(name)), fn_(std::move(fn)) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw Error("periodic task '{}': rate must be a positive number of Hz, got {}", name_, rate_hz);
  period_us_ = static_cast<int64_t>(std::llround(1e6 / rate_hz));
  if (period_us_ < 1) throw Error("periodic task '{}': rate {} Hz is above 1 MHz", name_, rate_hz);
}

void PeriodicTask::start(int64_t start_us) {
  next_us_ = start_us;
  started_ = true;
}

bool PeriodicTask::poll(int64_t now_us, const std::function<int64_t()>& elapsed_clock_us) {
  if (!started_) start(now_us);
  if (now_us < next_us_) return false;
  const int64_t late = now_us - next_us_;
  stats_.jitter_us.add(static_cast<double>(late));
  const int64_t t0 = elapsed_clock_us();
  fn_(now_us);
  const int64_t took = elapsed_clock_us() - t0;
  stats_.duration_us.add(static_cast<double>(took));
  ++stats_.runs;
  if (late >= period_us_ || took > period_us_) ++stats_.overruns;
  const int64_t missed = late / period_us_;
  stats_.skipped += missed;
  next_us_ += (missed + 1) * period_us_;
  return true;
}

PeriodicTask& TaskSet::add(std::string name, double rate_hz, PeriodicTask::Fn fn) {
  tasks_.emplace_back(std::move(name), rate_hz, std::move(fn));
  return tasks_.back();
}

void TaskSet::start(int64_t start_us) {
  for (auto& t : tasks_) t.start(start_us);
}

int TaskSet::poll(int64_t now_us, const std::function<int64_t()>& elapsed_clock_us) {
  int ran = 0;
  for (auto& t : tasks_) ran += t.poll(now_us, elapsed_clock_us) ? 1 : 0;
  return ran;
}

int64_t TaskSet::next_deadline_us() const {
  int64_t next = std::numeric_limits<int64_t>::max();
  for (const auto& t : tasks_) next = std::min(next, t.next_deadline_us());
  return next;
}

TaskStats TaskSet::totals() const {
  TaskStats s;
  for (const auto& t : tasks_) {
    const auto& x = t.stats();
    s.runs += x.runs;
    s.overruns += x.overruns;
    s.skipped += x.skipped;
    if (x.jitter_us.count) {
      // Merge means weighted by count; max of maxima.
      const int64_t n = s.jitter_us.count + x.jitter_us.count;
      s.jitter_us.mean = (s.jitter_us.mean * s.jitter_us.count + x.jitter_us.mean * x.jitter_us.count) / n;
      s.jitter_us.max = s.jitter_us.count ? std::max(s.jitter_us.max, x.jitter_us.max) : x.jitter_us.max;
      s.jitter_us.count = n;
    }
  }
  return s;
}

}  // namespace pal
