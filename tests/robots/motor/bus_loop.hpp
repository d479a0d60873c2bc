#pragma once
// The master and one robot's drive set in one process: frames pass through a queue,
// delivered within the same 1 ms tick. Deterministic: no clock, no sockets.
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "robots/motor/drive/drive_config.hpp"
#include "robots/motor/drive/drive_set.hpp"
#include "robots/motor/drive/first_order_motor.hpp"
#include "robots/motor/master/motor_master.hpp"

namespace motor::testing {

using namespace std::chrono_literals;
using canopen::Time;
using pal::can::Frame;

struct BusLoop {
  explicit BusLoop(master::MasterConfig mc = master::default_master_config("flo"),
                   std::vector<drive::DriveConfig> dc = drive::robot_drives("flo"))
      : motors(3) {
    std::vector<drive::MotorHardware*> hw;
    for (auto& m : motors) hw.push_back(&m);
    drives = std::make_unique<drive::DriveSet>(dc, hw, [this](const Frame& f) { queue.push_back({false, f}); });
    master = std::make_unique<master::MotorMaster>(mc, [this](const Frame& f) { queue.push_back({true, f}); });
  }

  void power_on() { drives->power_on(now); }
  void start() { master->start(now); }

  void tick() {
    now += 1ms;
    for (auto& m : motors) m.step(0.001);
    drives->update(now);
    if (master_alive) master->update(now);
    deliver();
  }
  void run(Time d) {
    const Time end = now + d;
    while (now < end) tick();
  }
  // Runs until `pred` holds or `limit` passes; returns whether it held.
  bool run_until(const std::function<bool()>& pred, Time limit) {
    const Time end = now + limit;
    while (now < end) {
      tick();
      if (pred()) return true;
    }
    return false;
  }

  void deliver() {
    while (!queue.empty()) {
      auto [from_master, f] = queue.front();
      queue.pop_front();
      log.push_back({from_master, now, f});
      if (from_master) {
        if (master_alive) drives->on_frame(f, now);
      } else {
        if (tamper && !tamper(f)) continue;
        if (master_alive) master->on_frame(f, now);
      }
    }
  }

  std::vector<Frame> from_master(uint32_t id) const {
    std::vector<Frame> out;
    for (const auto& e : log)
      if (e.from_master && e.frame.id == id) out.push_back(e.frame);
    return out;
  }

  struct Entry {
    bool from_master;
    Time at;
    Frame frame;
  };
  Time now{1000000};
  std::vector<drive::FirstOrderMotor> motors;
  std::unique_ptr<drive::DriveSet> drives;
  std::unique_ptr<master::MotorMaster> master;
  std::deque<std::pair<bool, Frame>> queue;
  std::vector<Entry> log;
  bool master_alive = true;
  // Sees (and may change) each drive frame before the master; false drops it.
  std::function<bool(Frame&)> tamper;
};

}  // namespace motor::testing
