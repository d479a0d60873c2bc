// Our master and drive nodes over a real pal_can bus: udpmc (python-can's wire format) by
// default, each test in its own network namespace so runs never meet; or the bus that
// MOTOR_BUS_URL names (socketcan:vcan0 under scripts/vcan-run). Measures load and latencies.
#include <gtest/gtest.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <iostream>

#include "bus_runner.hpp"
#include "robots/motor/canopen/sdo.hpp"
#include "robots/motor/drive/drive_config.hpp"
#include "robots/motor/drive/drive_set.hpp"
#include "robots/motor/drive/first_order_motor.hpp"
#include "robots/motor/master/motor_master.hpp"

using namespace motor;
using namespace motor::testing;
using namespace std::chrono_literals;
using canopen::Time;
using pal::can::Frame;

namespace {
const char* bus_url() {
  const char* env = std::getenv("MOTOR_BUS_URL");
  return env ? env : "udpmc:239.74.163.2:43113";
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * v.size())) - (p > 0 ? 1 : 0));
  return v[i];
}

struct Rig {
  Rig() : motors(3) {
    master_bus = pal::can::open(bus_url());
    drive_bus = pal::can::open(bus_url());
    std::vector<drive::MotorHardware*> hw;
    for (auto& m : motors) hw.push_back(&m);
    drives = std::make_unique<drive::DriveSet>(drive::robot_drives("flo"), hw, [this](const Frame& f) {
      ++drive_frames;
      drive_bits += 47 + 8 * f.dlc;
      stuff_bits += (34 + 8 * f.dlc - 1) / 4;
      drive_bus->send(f);
    });
    master = std::make_unique<master::MotorMaster>(master::default_master_config("flo"), [this](const Frame& f) {
      if (f.id == 0x201) rpdo_sent.push_back(steady_now());
      ++frames;
      bits += 47 + 8 * f.dlc;
      stuff_bits += (34 + 8 * f.dlc - 1) / 4;
      master_bus->send(f);
    });
    last = steady_now();
    drives->power_on(last);
  }

  bool run(Time d, const std::function<bool()>& done = [] { return false; }) {
    return run_loop(
        {{master_bus.get(),
          [this](const Frame& f, Time now) {
            if (master_alive) master->on_frame(f, now);
          }},
         {drive_bus.get(),
          [this](const Frame& f, Time now) {
            if (f.id == 0x201 && !rpdo_sent.empty()) {
              rpdo_latency_us.push_back(static_cast<double>((now - rpdo_sent.front()).count()));
              rpdo_sent.pop_front();
            }
            drives->on_frame(f, now);
          }}},
        1ms,
        [this](Time now) {
          for (auto& m : motors) m.step(canopen::to_seconds(now - last));
          last = now;
          drives->update(now);
          if (master_alive) {
            master->update(now);
            // A robot controller commands every cycle; a stop clears commands, so it re-sends.
            if (commanding) master->command_wheels(left, right);
          }
        },
        d, done);
  }

  std::vector<drive::FirstOrderMotor> motors;
  std::unique_ptr<pal::can::Bus> master_bus, drive_bus;
  std::unique_ptr<drive::DriveSet> drives;
  std::unique_ptr<master::MotorMaster> master;
  Time last{0};
  bool master_alive = true;
  bool commanding = false;
  double left = 0, right = 0;
  void command(double l, double r) {
    commanding = true;
    left = l;
    right = r;
  }
  std::deque<Time> rpdo_sent;
  std::vector<double> rpdo_latency_us;
  // Frames and bits (classic CAN, 11-bit id, before stuffing: 47 + 8 * DLC) each side sent.
  uint64_t frames = 0, bits = 0;
  uint64_t drive_frames = 0, drive_bits = 0;
  uint64_t stuff_bits = 0;  // worst case: one stuff bit per 4 of the 34 + 8 * DLC stuffed bits
};

class Udpmc : public ::testing::Test {
 protected:
  void SetUp() override {
    std::cout << "bus " << bus_url() << "\n";
    if (std::getenv("MOTOR_BUS_URL")) return;  // the caller made the namespace (vcan-run)
    // A private network namespace with multicast on lo: nothing reaches a real network, and
    // concurrent test runs do not hear each other.
    ASSERT_EQ(::unshare(CLONE_NEWNET), 0) << "unshare(CLONE_NEWNET) needs root: " << std::strerror(errno);
    ASSERT_EQ(std::system("ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo"), 0);
  }
};
}  // namespace

TEST_F(Udpmc, BringUpDrivingOdometryAndTimings) {
  Rig r;
  const Time t0 = steady_now();
  r.master->start(t0);
  ASSERT_TRUE(r.run(3s, [&] { return r.master->ready(); })) << r.master->health().reason;
  std::cout << "bring-up over " << bus_url() << ": " << canopen::to_seconds(steady_now() - t0) * 1e3 << " ms\n";

  std::vector<double> sync_to_tpdos_us;
  r.master->set_cycle_observer(
      [&](const master::CycleTiming& c) { sync_to_tpdos_us.push_back(static_cast<double>((*c.all_tpdos - c.sync_sent).count())); });
  r.rpdo_latency_us.clear();
  const double l0 = r.motors[0].read().position, r0 = r.motors[1].read().position;
  r.command(10.0, 10.0);
  r.master->command_tool(20.0);
  // Bus load: every frame either side sends in 3 s of steady operation.
  const uint64_t f0 = r.frames, b0 = r.bits, df0 = r.drive_frames, db0 = r.drive_bits;
  const uint64_t s0 = r.master->health().syncs_sent, st0 = r.stuff_bits;
  r.run(2s);
  r.command(0.0, 0.0);
  r.master->command_tool(0.0);
  r.run(1s);
  ASSERT_TRUE(r.master->ready()) << r.master->health().reason;

  const auto o = r.master->odometry();
  const double dl = (r.motors[0].read().position - l0) * 0.05, dr = (r.motors[1].read().position - r0) * 0.05;
  const double q = 2 * M_PI / 4096 * 0.05;
  EXPECT_NEAR(dl, 1.0, 0.15);
  EXPECT_NEAR(o.pose.x, 0.5 * (dl + dr), 4 * q);
  EXPECT_NEAR(o.pose.theta, (dr - dl) / 0.3, 4 * q / 0.3);
  EXPECT_GT(o.covariance(0, 0), 0.0);

  ASSERT_GT(sync_to_tpdos_us.size(), 200u);
  ASSERT_GT(r.rpdo_latency_us.size(), 200u);
  const double s50 = percentile(sync_to_tpdos_us, 0.5), s99 = percentile(sync_to_tpdos_us, 0.99);
  const double p50 = percentile(r.rpdo_latency_us, 0.5), p99 = percentile(r.rpdo_latency_us, 0.99);
  // Per SYNC cycle, then at the nominal 100 Hz: a loaded machine may stretch a cycle, the
  // bus traffic per cycle is what the load is made of.
  const double cycles = static_cast<double>(r.master->health().syncs_sent - s0);
  const double master_fps = (r.frames - f0) / cycles * 100, master_bps = (r.bits - b0) / cycles * 100;
  const double drive_fps = (r.drive_frames - df0) / cycles * 100, drive_bps = (r.drive_bits - db0) / cycles * 100;
  const double stuff_bps = (r.stuff_bits - st0) / cycles * 100;
  std::cout << "SYNC -> all TPDOs (us): median " << s50 << ", p99 " << s99 << " (" << sync_to_tpdos_us.size()
            << " cycles)\n";
  std::cout << "RPDO sent -> drive applied (us): median " << p50 << ", p99 " << p99 << "\n";
  std::cout << "bus load: master " << master_fps << " frames/s, drives " << drive_fps << " frames/s, "
            << (master_bps + drive_bps) / 1e3 << " kbit/s unstuffed = "
            << 100.0 * (master_bps + drive_bps) / 1e6 << " % of 1 Mbit/s, "
            << 100.0 * (master_bps + drive_bps) / 5e5 << " % of 500 kbit/s; with worst-case bit stuffing "
            << 100.0 * (master_bps + drive_bps + stuff_bps) / 1e6 << " % of 1 Mbit/s\n";
  RecordProperty("sync_to_tpdos_median_us", std::to_string(s50));
  RecordProperty("sync_to_tpdos_p99_us", std::to_string(s99));
  RecordProperty("rpdo_apply_median_us", std::to_string(p50));
  RecordProperty("rpdo_apply_p99_us", std::to_string(p99));
  EXPECT_LT(s50, 5000.0);  // well inside the 10 ms cycle
  EXPECT_LT(p50, 5000.0);
  EXPECT_NEAR(master_fps, 100 * 4 + 10, 15);      // 3 RPDOs + SYNC per cycle, heartbeat at 10 Hz
  EXPECT_NEAR(drive_fps, 3 * (2 * 100 + 10), 20);  // 2 TPDOs per SYNC and a heartbeat, per node
  EXPECT_EQ(r.master->health().malformed, 0u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(r.drives->node(i).stats().rejected, 0u);
}

TEST_F(Udpmc, DriveLossStopsTheRobotAndItResumes) {
  Rig r;
  r.master->start(steady_now());
  ASSERT_TRUE(r.run(3s, [&] { return r.master->ready(); })) << r.master->health().reason;
  r.command(10.0, 10.0);
  r.run(500ms);
  const Time killed = steady_now();
  r.drives->node(1).power_off();
  ASSERT_TRUE(r.run(1s, [&] { return !r.master->ready(); }));
  const Time detected = steady_now() - killed;
  std::cout << "drive killed -> robot stopped: " << canopen::to_seconds(detected) * 1e3 << " ms\n";
  EXPECT_LE(detected, 200ms);
  EXPECT_NE(r.master->health().reason.find("node 2 (right wheel): lost"), std::string::npos);
  r.run(1s);
  EXPECT_NEAR(r.motors[0].read().velocity, 0.0, 0.01);
  r.drives->node(1).power_on(steady_now());
  ASSERT_TRUE(r.run(3s, [&] { return r.master->ready(); })) << r.master->health().reason;
  r.command(5.0, 5.0);
  r.run(1s);
  EXPECT_TRUE(r.master->ready()) << r.master->health().reason;
  EXPECT_EQ(r.master->health().drives[0].losses, 0u) << "a false loss: the loop stalled";
  EXPECT_NEAR(r.motors[1].read().velocity, 5.0, 0.05) << "node 2 state " << canopen::cia402::state_name(r.drives->node(1).state());
}

TEST_F(Udpmc, SilentMasterQuickStopsTheDrives) {
  Rig r;
  r.master->start(steady_now());
  ASSERT_TRUE(r.run(3s, [&] { return r.master->ready(); })) << r.master->health().reason;
  r.master->command_wheels(10.0, 10.0);
  r.run(1s);
  const Time killed = steady_now();
  r.master_alive = false;
  ASSERT_TRUE(r.run(1s, [&] { return r.drives->node(0).state() != drive::State::OperationEnabled; }));
  const Time reacted = steady_now() - killed;
  std::cout << "master silent -> drive quick stop: " << canopen::to_seconds(reacted) * 1e3 << " ms\n";
  EXPECT_LE(reacted, 200ms);
  r.run(300ms);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(r.drives->node(i).state(), drive::State::SwitchOnDisabled);
}

TEST_F(Udpmc, BadFramesAreRejectedCountedAndSurvived) {
  Rig r;
  auto probe = pal::can::open(bus_url());
  r.master->start(steady_now());
  ASSERT_TRUE(r.run(3s, [&] { return r.master->ready(); })) << r.master->health().reason;
  probe->send(Frame{0x201, false, false, false, 2, {0x0F, 0}});           // RPDO1 too short
  probe->send(Frame{0x181, false, false, false, 2, {0x27, 0}});           // TPDO1 too short
  probe->send(Frame{0x6A5, false, false, false, 8, {1, 2, 3, 4, 5, 6, 7, 8}});  // SDO to node 37: nobody
  probe->send(Frame{0x7E5, false, false, false, 8, {}});                  // LSS: unknown COB-ID
  probe->send(canopen::encode_sdo_upload_request(1, 0x2222, 0));          // unknown object
  probe->send(canopen::encode_sdo_download_request(1, 0x6060, 0, 3, 4));  // wrong size
  std::vector<uint32_t> aborts;
  r.run(300ms);
  while (auto f = probe->receive(0ns)) {
    if (f->id != 0x581) continue;
    auto m = canopen::decode_sdo_response(*f);
    if (m && m->kind == canopen::SdoMessage::Kind::Abort) aborts.push_back(m->abort_code);
  }
  EXPECT_EQ(aborts, (std::vector<uint32_t>{0x06020000, 0x06070010}));
  EXPECT_EQ(r.drives->node(0).stats().pdo_length_errors, 1u);
  EXPECT_GE(r.master->health().malformed, 1u);
  EXPECT_GE(r.master->health().unknown_cob, 1u);
  EXPECT_GE(r.drives->unclaimed_frames(), 2u);
  r.command(5.0, 5.0);
  r.run(1s);
  EXPECT_TRUE(r.master->ready()) << r.master->health().reason;
  EXPECT_EQ(r.master->health().drives[0].losses, 0u) << "a false loss: the loop stalled";
  EXPECT_NEAR(r.motors[0].read().velocity, 5.0, 0.05);
}
