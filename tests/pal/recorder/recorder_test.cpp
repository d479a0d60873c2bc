// The recorder: every message into a log that LCM reads back unchanged, and in lockstep
// a record that a slow recorder cannot lose, because the sim waits for it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "pal/recorder/recorder.hpp"

namespace fs = std::filesystem;

namespace {
struct Event {
  std::string channel;
  std::string data;
  int64_t timestamp;
};

std::vector<Event> read_log(const std::string& path) {
  lcm::LogFile f(path, "r");
  EXPECT_TRUE(f.good()) << path;
  std::vector<Event> out;
  while (const lcm::LogEvent* e = f.readNextEvent())
    out.push_back({e->channel, std::string(static_cast<const char*>(e->data), e->datalen), e->timestamp});
  return out;
}

std::string temp_log(const char* name) {
  return (fs::temp_directory_path() / (std::string(name) + "-" + std::to_string(::getpid()) + ".lcmlog")).string();
}

cleaning::sim_clock_t tick_msg(int64_t tick) {
  cleaning::sim_clock_t m{};
  m.tick = tick;
  m.sim_utime = tick * 10000;
  m.tick_utime = 10000;
  m.lockstep = true;
  return m;
}

// The recorder in a thread of its own, as the process runs it; `handler_delay` makes it
// slow, as a recorder waiting for a core on a busy machine is.
struct RecorderThread {
  pal::LcmNode node;
  pal::Recorder rec;
  std::atomic<bool> quit{false};
  std::thread th;
  RecorderThread(pal::Recorder::Options opt, std::chrono::microseconds handler_delay)
      : rec(node, std::move(opt)) {
    th = std::thread([this, handler_delay] {
      while (!quit) {
        if (node.handle(5) && handler_delay.count() > 0) std::this_thread::sleep_for(handler_delay);
        rec.service(pal::monotonic_us());
      }
      node.drain();
      rec.flush();
    });
  }
  ~RecorderThread() { stop(); }
  void stop() {
    quit = true;
    if (th.joinable()) th.join();
  }
};
}  // namespace

TEST(Recorder, WritesEveryMessageAsLcmReadsItBack) {
  const std::string path = temp_log("recorder-plain");
  {
    RecorderThread r({path, ".*", "recorder", false, 0.1}, std::chrono::microseconds(0));
    pal::LcmNode pub;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (int i = 0; i < 100; ++i) {
      const std::string payload = "message " + std::to_string(i) + std::string(static_cast<size_t>(i * 10), 'x');
      pub.publish_raw(i % 2 ? "ODD" : "EVEN", payload.data(), static_cast<unsigned>(payload.size()));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const auto t0 = std::chrono::steady_clock::now();
    while (r.rec.stats().events < 100 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    r.stop();
    EXPECT_EQ(r.rec.stats().events, 100);
    EXPECT_EQ(r.rec.stats().per_channel.at("ODD"), 50);
    EXPECT_EQ(r.rec.stats().per_channel.at("EVEN"), 50);
    const auto j = nlohmann::json::parse(r.rec.stats_json());
    EXPECT_EQ(j["events"], 100);
    EXPECT_EQ(j["write_errors"], 0);
  }
  const auto events = read_log(path);
  ASSERT_EQ(events.size(), 100u);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(events[i].channel, i % 2 ? "ODD" : "EVEN");
    EXPECT_EQ(events[i].data, "message " + std::to_string(i) + std::string(static_cast<size_t>(i * 10), 'x'));
    if (i) {
      EXPECT_GE(events[i].timestamp, events[i - 1].timestamp);
    }
  }
  fs::remove(path);
}

TEST(Recorder, InLockstepASlowRecorderLosesNothing) {
  // 300 ticks, each preceded by a burst of 30 messages of 2 kB from another process; the
  // recorder takes 300 us per message (about 10 ms per tick). The sim must wait for it:
  // every message and every tick is in the record, in order.
  const std::string path = temp_log("recorder-lockstep");
  constexpr int kTicks = 300, kBurst = 30;
  {
    RecorderThread r({path, ".*", "recorder", true, 0.1}, std::chrono::microseconds(300));
    pal::LcmNode sim;
    pal::LockstepCoordinator coord(sim, {{"recorder"}, 0.2, 5.0, 5.0});
    ASSERT_TRUE(coord.wait_for_participants([] { return false; }));
    pal::LcmNode pub;
    const std::string payload(2000, 'p');
    for (int t = 0; t < kTicks; ++t) {
      for (int k = 0; k < kBurst; ++k) pub.publish_raw("BURST", payload.data(), static_cast<unsigned>(payload.size()));
      ASSERT_TRUE(coord.tick(tick_msg(t), [] { return false; }));
      // The coordinator returned: the recorder has written tick t.
      ASSERT_GE(r.rec.stats().ticks, t + 1);
    }
    EXPECT_EQ(coord.dropped().size(), 0u);
    r.stop();
    EXPECT_EQ(r.rec.stats().per_channel.at("BURST"), kTicks * kBurst);
    EXPECT_EQ(r.rec.stats().tick_gaps, 0);
  }
  int ticks = 0, burst = 0, last_tick = -1;
  for (const auto& e : read_log(path)) {
    if (e.channel == "BURST") ++burst;
    if (e.channel == "SIM_CLOCK") {
      cleaning::sim_clock_t m;
      ASSERT_GE(m.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      if (m.tick == last_tick) continue;   // a tick the coordinator re-sent
      EXPECT_EQ(m.tick, last_tick + 1);
      // Every burst before this tick is already in the record.
      EXPECT_EQ(burst, (m.tick + 1) * kBurst);
      last_tick = static_cast<int>(m.tick);
      ++ticks;
    }
  }
  EXPECT_EQ(ticks, kTicks);
  EXPECT_EQ(burst, kTicks * kBurst);
  fs::remove(path);
}

TEST(Recorder, AFileThatCannotBeCreatedIsNamed) {
  pal::LcmNode node;
  try {
    pal::Recorder rec(node, {"/nonexistent-dir/run.lcmlog", ".*", "recorder", false, 0.5});
    FAIL() << "no error";
  } catch (const pal::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/run.lcmlog"), std::string::npos) << e.what();
  }
}
