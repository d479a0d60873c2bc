#include <gtest/gtest.h>

#include <vector>

#include "pal/core/error.hpp"
#include "pal/core/periodic.hpp"

namespace {
// A fake clock for task durations, so the tests are exact.
struct FakeElapsed {
  int64_t t = 0;
  std::function<int64_t()> fn() { return [this] { return t; }; }
};
}  // namespace

TEST(PeriodicTask, RunsOncePerPeriodAtTheDeadlines) {
  std::vector<int64_t> runs;
  pal::PeriodicTask t("t", 100.0, [&](int64_t now) { runs.push_back(now); });
  EXPECT_EQ(t.period_us(), 10000);
  FakeElapsed e;
  t.start(0);
  for (int64_t now = 0; now <= 50000; now += 1000) t.poll(now, e.fn());
  EXPECT_EQ(runs, (std::vector<int64_t>{0, 10000, 20000, 30000, 40000, 50000}));
  EXPECT_EQ(t.stats().runs, 6);
  EXPECT_EQ(t.stats().overruns, 0);
  EXPECT_DOUBLE_EQ(t.stats().jitter_us.max, 0.0);
}

TEST(PeriodicTask, LateStartsCountAsJitterAndSkippedPeriods) {
  int n = 0;
  pal::PeriodicTask t("t", 100.0, [&](int64_t) { ++n; });
  FakeElapsed e;
  t.start(0);
  t.poll(3000, e.fn());            // 3 ms late
  EXPECT_EQ(n, 1);
  EXPECT_DOUBLE_EQ(t.stats().jitter_us.max, 3000.0);
  EXPECT_EQ(t.next_deadline_us(), 10000);
  t.poll(35000, e.fn());           // due at 10000: 25 ms late, periods 20000 and 30000 missed
  EXPECT_EQ(n, 2);
  EXPECT_EQ(t.stats().skipped, 2);
  EXPECT_EQ(t.stats().overruns, 1);
  EXPECT_EQ(t.next_deadline_us(), 40000);
  EXPECT_DOUBLE_EQ(t.stats().jitter_us.mean, (3000.0 + 25000.0) / 2);
}

TEST(PeriodicTask, ARunLongerThanItsPeriodIsAnOverrun) {
  FakeElapsed e;
  pal::PeriodicTask t("t", 1000.0, [&](int64_t) { e.t += 1500; });   // 1.5 ms in a 1 ms period
  t.start(0);
  t.poll(0, e.fn());
  EXPECT_EQ(t.stats().overruns, 1);
  EXPECT_DOUBLE_EQ(t.stats().duration_us.mean, 1500.0);
}

TEST(PeriodicTask, RejectsBadRates) {
  auto f = [](int64_t) {};
  EXPECT_THROW(pal::PeriodicTask("a", 0.0, f), pal::Error);
  EXPECT_THROW(pal::PeriodicTask("b", -5.0, f), pal::Error);
  EXPECT_THROW(pal::PeriodicTask("c", 1e9, f), pal::Error);
  try {
    pal::PeriodicTask("named", 0.0, f);
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'named'"), std::string::npos);
  }
}

TEST(TaskSet, NextDeadlineIsTheEarliest) {
  pal::TaskSet s;
  int a = 0, b = 0;
  s.add("a", 100.0, [&](int64_t) { ++a; });
  s.add("b", 10.0, [&](int64_t) { ++b; });
  FakeElapsed e;
  s.start(0);
  for (int64_t now = 0; now < 1000000; now += 5000) s.poll(now, e.fn());
  EXPECT_EQ(a, 100);
  EXPECT_EQ(b, 10);
  EXPECT_EQ(s.next_deadline_us(), 1000000);
  EXPECT_EQ(s.totals().runs, 110);
}
