// The master against the drive logic in-process: bring-up, driving, odometry, drive loss
// and recovery, master loss, faults, bad frames.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bus_loop.hpp"
#include "robots/motor/canopen/emcy.hpp"
#include "robots/motor/canopen/nmt.hpp"
#include "robots/motor/canopen/sdo.hpp"

using namespace motor::testing;
using motor::master::Phase;
using motor::master::Role;
using motor::drive::State;

namespace {
bool all_ready(const BusLoop& b) { return b.master->ready(); }

struct SdoStep {
  uint16_t index;
  uint8_t sub;
  uint32_t value;
  bool upload;
};
std::vector<SdoStep> sdo_requests_to(const BusLoop& b, canopen::NodeId n) {
  std::vector<SdoStep> out;
  for (const auto& f : b.from_master(0x600 + n)) {
    auto m = canopen::decode_sdo_request(f);
    out.push_back({m->index, m->sub, m->value(), m->kind == canopen::SdoMessage::Kind::UploadRequest});
  }
  return out;
}

// Each wheel's travel on the floor since it stood at l0, r0 (rad), by the motors' truth, and
// one encoder count of it (4096 a turn).
struct WheelTravel {
  double left = 0, right = 0;
};
WheelTravel travel_since(BusLoop& b, double l0, double r0, const motor::master::MasterConfig& mc) {
  return {(b.motors[0].read().position - l0) * mc.wheel_radius, (b.motors[1].read().position - r0) * mc.wheel_radius};
}
double one_count(const motor::master::MasterConfig& mc) { return 2 * std::numbers::pi / 4096 * mc.wheel_radius; }
}  // namespace

TEST(MotorMaster, BringsEveryNodeUpInTheCiaOrder) {
  BusLoop b;
  b.power_on();
  b.run(5ms);
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s)) << b.master->health().reason;
  const Time took = b.now - Time{1005000};

  // Reset communication of each node first.
  const auto nmt = b.from_master(0x000);
  ASSERT_GE(nmt.size(), 6u);
  for (int n = 1; n <= 3; ++n) EXPECT_EQ(nmt[n - 1], canopen::encode_nmt(canopen::NmtCommand::ResetCommunication, n));
  for (int n = 1; n <= 3; ++n) EXPECT_EQ(nmt[2 + n], canopen::encode_nmt(canopen::NmtCommand::Start, n));

  // Then the SDO configuration, in order.
  const auto steps = sdo_requests_to(b, 1);
  ASSERT_EQ(steps.size(), 28u);
  EXPECT_TRUE(steps[0].upload);
  EXPECT_EQ(steps[0].index, 0x1000);
  EXPECT_EQ(steps[1].index, 0x1017);
  EXPECT_EQ(steps[1].value, 100u);
  EXPECT_EQ(steps[2].index, 0x1016);
  EXPECT_EQ(steps[2].value, (127u << 16) | 150u);
  EXPECT_EQ(steps[3].index, 0x6060);
  EXPECT_EQ(steps[3].value, 3u);
  EXPECT_EQ(steps[8].index, 0x1400);
  EXPECT_EQ(steps[8].value, 0x80000201u);
  EXPECT_EQ(steps[14].value, 0x201u);
  EXPECT_EQ(steps[27].index, 0x1801);
  EXPECT_EQ(steps[27].value, 0x40000281u);

  // And the CiA 402 walk through RPDO1 controlwords: 0x00 (no statusword yet), 0x06, 0x07, 0x0F.
  std::vector<uint16_t> cws;
  for (const auto& f : b.from_master(0x201)) {
    const uint16_t cw = static_cast<uint16_t>(f.data[0] | (f.data[1] << 8));
    if (cws.empty() || cws.back() != cw) cws.push_back(cw);
  }
  EXPECT_EQ(cws, (std::vector<uint16_t>{0x00, 0x06, 0x07, 0x0F}));

  for (size_t i = 0; i < 3; ++i) {
    auto& d = b.drives->node(i);
    EXPECT_EQ(d.state(), State::OperationEnabled);
    EXPECT_EQ(d.nmt_state(), canopen::NmtState::Operational);
    EXPECT_EQ(d.od().get(0x6060, 0), 3u);
    EXPECT_EQ(d.od().get(0x1016, 1), (127u << 16) | 150u);
    const auto& h = b.master->health().drives[i];
    EXPECT_EQ(h.phase, Phase::Operational);
    EXPECT_EQ(h.bringups, 1u);
    EXPECT_EQ(d.stats().sdo_aborts_sent, 0u);
  }
  EXPECT_LT(took, 100ms) << "bring-up took " << took.count() << " us";
  EXPECT_EQ(b.master->health().malformed, 0u);
  EXPECT_EQ(b.master->health().unknown_cob, 0u);
  EXPECT_TRUE(b.master->health().reason.empty());
}

TEST(MotorMaster, DrivesAtCommandedSpeedsAndReadsThemBack) {
  BusLoop b;
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  b.master->command_wheels(10.0, -4.0);
  b.master->command_tool(50.0);
  b.run(3s);  // the tool needs 2.5 s at 20 rad/s^2
  EXPECT_NEAR(b.motors[0].read().velocity, 10.0, 0.01);
  EXPECT_NEAR(b.motors[1].read().velocity, -4.0, 0.01);
  EXPECT_NEAR(b.motors[2].read().velocity, 50.0, 0.05);
  const auto l = b.master->wheel(Role::LeftWheel);
  EXPECT_TRUE(l.valid);
  EXPECT_NEAR(l.velocity, 10.0, 0.01);
  EXPECT_NEAR(l.position, b.motors[0].read().position, 2 * 2 * std::numbers::pi / 4096 + 10.0 * 0.011);
  // Commands above the maximum are clamped (30 rad/s by default).
  b.master->command_wheels(100.0, 100.0);
  b.run(3s);
  EXPECT_NEAR(b.motors[0].read().velocity, 30.0, 0.01);
  // SYNC at 100 Hz.
  const auto syncs = b.from_master(0x080).size();
  EXPECT_NEAR(static_cast<double>(syncs), (b.now - Time{1000000}).count() / 10000.0, 2.0);
}

TEST(MotorMaster, RpdoTransmissionTypeOneAppliesTargetsOnTheNextSync) {
  auto mc = motor::master::default_master_config("flo");
  mc.rpdo_transmission_type = 1;
  BusLoop b(mc);
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  EXPECT_EQ(b.drives->node(0).od().get(0x1400, 2), 1u);
  b.master->command_wheels(5.0, 5.0);
  b.run(1s);
  EXPECT_NEAR(b.motors[0].read().velocity, 5.0, 0.01);
}

TEST(MotorMaster, OdometryOfAStraightLine) {
  auto mc = motor::master::default_master_config("flo");
  BusLoop b(mc);
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  b.run(50ms);
  const double l0 = b.motors[0].read().position, r0 = b.motors[1].read().position;
  b.master->command_wheels(10.0, 10.0);
  b.run(2s);
  b.master->command_wheels(0.0, 0.0);
  b.run(1s);
  const auto [dl, dr] = travel_since(b, l0, r0, mc);
  const auto o = b.master->odometry();
  const double q = one_count(mc);
  EXPECT_NEAR(dl, 1.0, 0.1);  // about 10 rad/s * 2 s * 0.05 m
  EXPECT_NEAR(o.pose.x, 0.5 * (dl + dr), 2 * q);
  EXPECT_NEAR(o.pose.y, 0.0, 1e-9);
  EXPECT_NEAR(o.pose.theta, 0.0, 1e-9);
  EXPECT_NEAR(o.distance, 0.5 * (dl + dr), 2 * q);
  // Straight ahead the x variance is exactly k * distance / 2 and theta's 2 k d / b^2.
  const double k = mc.odometry_variance_per_metre;
  EXPECT_NEAR(o.covariance(0, 0), k * o.distance / 2, 1e-12);
  EXPECT_NEAR(o.covariance(2, 2), 2 * k * o.distance / (mc.wheel_base * mc.wheel_base), 1e-12);
  EXPECT_GT(o.covariance(1, 1), 0.0);
}

TEST(MotorMaster, OdometryOfATurnInPlace) {
  auto mc = motor::master::default_master_config("flo");
  BusLoop b(mc);
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  b.run(50ms);
  const double l0 = b.motors[0].read().position, r0 = b.motors[1].read().position;
  b.master->command_wheels(-3.0, 3.0);
  b.run(1s);
  b.master->command_wheels(0.0, 0.0);
  b.run(1s);
  const auto [dl, dr] = travel_since(b, l0, r0, mc);
  const auto o = b.master->odometry();
  const double q = one_count(mc);
  EXPECT_NEAR(o.pose.theta, (dr - dl) / mc.wheel_base, 2 * q / mc.wheel_base);
  EXPECT_NEAR(o.pose.theta, 2 * 3.0 * 1.0 * mc.wheel_radius / mc.wheel_base, 0.08);  // ~1 rad
  EXPECT_NEAR(o.pose.x, 0.0, 2 * q);
  EXPECT_NEAR(o.pose.y, 0.0, 2 * q);
}

TEST(MotorMaster, ALostDriveStopsTheRobotWithinTwoHeartbeatsAndComesBack) {
  BusLoop b;
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  b.master->command_wheels(10.0, 10.0);
  b.run(1s);
  const auto pose_before = b.master->odometry().pose;
  b.drives->node(1).power_off();  // the right wheel's drive dies
  const Time killed = b.now;
  ASSERT_TRUE(b.run_until([&] { return !b.master->ready(); }, 1s));
  const Time detected = b.now - killed;
  EXPECT_LE(detected, 200ms);  // twice the heartbeat period
  EXPECT_GT(detected, 100ms);
  const auto& h = b.master->health();
  EXPECT_TRUE(h.stopped);
  EXPECT_EQ(h.drives[1].phase, Phase::Lost);
  EXPECT_EQ(h.drives[1].losses, 1u);
  EXPECT_NE(h.reason.find("node 2 (right wheel): lost: no heartbeat for"), std::string::npos) << h.reason;
  // The other wheel is stopped by its own ramp.
  b.run(1s);
  EXPECT_NEAR(b.motors[0].read().velocity, 0.0, 1e-3);
  EXPECT_EQ(b.drives->node(0).state(), State::OperationEnabled);
  // Commands are refused while stopped.
  b.master->command_wheels(5.0, 5.0);
  b.run(100ms);
  EXPECT_NEAR(b.motors[0].read().velocity, 0.0, 1e-3);

  // The drive comes back (a new process: boot-up) and is brought up again.
  b.drives->node(1).power_on(b.now);
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s)) << b.master->health().reason;
  EXPECT_EQ(b.master->health().drives[1].bringups, 2u);
  b.master->command_wheels(10.0, 10.0);
  b.run(1s);
  EXPECT_NEAR(b.motors[1].read().velocity, 10.0, 0.01);
  // Odometry went on from where it was: no jump from the restarted encoder.
  const auto pose_after = b.master->odometry().pose;
  EXPECT_GT(pose_after.x, pose_before.x);
  EXPECT_LT(pose_after.x - pose_before.x, 1.5);
}

TEST(MotorMaster, AWheelsTravelWhileItsDriveWasLostIsCountedWhenItComesBackWithoutRestarting) {
  // The right wheel's frames are cut for 300 ms while spinning (a cable fault, or a heartbeat
  // missed under load): the master stops and brings the drive up again by NMT Reset
  // Communication, after which the drive's position counter goes on (CiA 301). What the wheel
  // rolled meanwhile, ramping down, is in that counter and must reach the odometry.
  const auto mc = motor::master::default_master_config("flo");
  BusLoop b(mc);
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  const double l0 = b.motors[0].read().position, r0 = b.motors[1].read().position;
  b.master->command_wheels(-8.0, 8.0);
  b.run(1s);
  bool cut = true;
  b.tamper = [&](Frame& f) { return !(cut && (f.id & 0x7F) == 2); };
  ASSERT_TRUE(b.run_until([&] { return !b.master->ready(); }, 1s));
  b.run(300ms);
  cut = false;
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s)) << b.master->health().reason;
  EXPECT_EQ(b.master->health().drives[1].bringups, 2u);
  b.master->command_wheels(-8.0, 8.0);
  b.run(500ms);
  b.master->command_wheels(0.0, 0.0);
  b.run(1s);
  const auto [dl, dr] = travel_since(b, l0, r0, mc);
  const double q = one_count(mc);
  EXPECT_NEAR(b.master->odometry().pose.theta, std::remainder((dr - dl) / mc.wheel_base, 2 * std::numbers::pi),
              4 * q / mc.wheel_base);
}

TEST(MotorMaster, ADriveThatReturnsWithoutBootUpIsResetAndBroughtUp) {
  BusLoop b;
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  // Drop node 3's frames for 300 ms (a cable fault), then let them through again.
  bool cut = true;
  b.tamper = [&](Frame& f) { return !(cut && (f.id & 0x7F) == 3); };
  ASSERT_TRUE(b.run_until([&] { return !b.master->ready(); }, 1s));
  EXPECT_EQ(b.master->health().drives[2].phase, Phase::Lost);
  b.run(300ms);
  cut = false;
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s)) << b.master->health().reason;
  EXPECT_EQ(b.master->health().drives[2].bringups, 2u);
}

TEST(MotorMaster, ASilentMasterMakesAllDrivesQuickStopWithinTwoHeartbeats) {
  BusLoop b;
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  b.master->command_wheels(20.0, 20.0);
  b.run(2s);
  // The master is killed: nothing from it any more.
  Time last_heartbeat{0};
  for (const auto& e : b.log)
    if (e.from_master && e.frame.id == 0x77F) last_heartbeat = e.at;
  b.master_alive = false;
  ASSERT_TRUE(b.run_until(
      [&] {
        for (size_t i = 0; i < 3; ++i)
          if (b.drives->node(i).state() == State::OperationEnabled) return false;
        return true;
      },
      1s));
  EXPECT_LE(b.now - last_heartbeat, 200ms);
  EXPECT_EQ(b.drives->node(0).state(), State::QuickStopActive);
  b.run(400ms);  // 20 rad/s at the quick stop deceleration of 80 rad/s^2: 250 ms
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(b.drives->node(i).state(), State::SwitchOnDisabled);
    EXPECT_EQ(b.drives->node(i).stats().heartbeat_timeouts, 1u);
    EXPECT_EQ(b.drives->node(i).velocity_demand(), 0.0);
    EXPECT_FALSE(b.motors[i].command().enabled);  // power stage off: the wheel coasts out
  }
}

TEST(MotorMaster, AFaultStopsTheRobotReportsTheEmcyAndIsResetWhenCleared) {
  BusLoop b;
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  b.master->command_wheels(10.0, 10.0);
  b.run(500ms);
  b.motors[0].inject_fault(canopen::emcy_code::kOverCurrent);
  ASSERT_TRUE(b.run_until([&] { return !b.master->ready(); }, 100ms));
  b.run(100ms);
  const auto& h = b.master->health();
  EXPECT_EQ(h.drives[0].phase, Phase::Faulted);
  EXPECT_EQ(h.drives[0].last_emcy_code, 0x2310);
  EXPECT_EQ(h.drives[0].error_register, 0x03);
  EXPECT_NE(h.reason.find("EMCY 0x2310 over-current"), std::string::npos) << h.reason;
  b.run(1s);  // resets are tried but the cause persists
  EXPECT_EQ(b.drives->node(0).state(), State::Fault);
  EXPECT_NEAR(b.motors[1].read().velocity, 0.0, 1e-3);
  b.motors[0].clear_fault();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s)) << b.master->health().reason;
  EXPECT_FALSE(b.master->health().drives[0].emcy_active);
  EXPECT_EQ(b.master->health().drives[0].last_emcy_code, 0x0000);
}

TEST(MotorMaster, CountsAndSurvivesBadFrames) {
  BusLoop b;
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  b.master->on_frame(Frame{0x181, false, false, false, 3, {1, 2, 3}}, b.now);  // TPDO1 too short
  b.master->on_frame(Frame{0x701, false, false, false, 2, {5, 0}}, b.now);     // heartbeat too long
  b.master->on_frame(Frame{0x7E5, false, false, false, 8, {}}, b.now);         // LSS: unknown here
  b.master->on_frame(Frame{0x185, false, false, false, 6, {}}, b.now);         // node 5 is not ours
  const auto& h = b.master->health();
  EXPECT_EQ(h.malformed, 2u);
  EXPECT_EQ(h.unknown_cob, 2u);
  EXPECT_EQ(h.last_malformed, "heartbeat: frame 0x701 has DLC 2, expected 1");
  b.master->command_wheels(5.0, 5.0);
  b.run(1s);
  EXPECT_TRUE(b.master->ready());
  EXPECT_NEAR(b.motors[0].read().velocity, 5.0, 0.01);
}

TEST(MotorMaster, ANonCia402DeviceIsRefusedAndRetried) {
  BusLoop b;
  b.power_on();
  b.start();
  // Node 3 claims to be a generic I/O device (CiA 401).
  b.tamper = [](Frame& f) {
    if (f.id == 0x583 && f.data[0] == 0x43 && f.data[1] == 0x00 && f.data[2] == 0x10) f.data[4] = 0x91, f.data[5] = 0x01;
    return true;
  };
  b.run(200ms);
  const auto& h = b.master->health();
  EXPECT_FALSE(h.ready);
  EXPECT_EQ(h.drives[2].phase, Phase::Failed);
  EXPECT_EQ(h.drives[2].reason, "device type 0x00020191 is not a CiA 402 drive");
  EXPECT_EQ(h.drives[0].phase, Phase::Operational);
  b.tamper = nullptr;
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
}

TEST(MotorMaster, SdoTimeoutIsRetriedThenAbortedAndReported) {
  BusLoop b;
  b.power_on();
  b.run(5ms);  // the power-on boot-up is over before the master starts
  b.start();
  b.tamper = [](Frame& f) { return f.id != 0x583; };  // node 3 never answers SDOs
  b.run(300ms);
  const auto& h = b.master->health();
  EXPECT_EQ(h.drives[2].phase, Phase::Failed);
  EXPECT_EQ(h.drives[2].reason, "SDO read 0x1000:00 on node 3: no answer after 3 attempts");
  EXPECT_EQ(h.sdo_timeouts, 1u);
  const auto to3 = b.from_master(0x603);
  ASSERT_EQ(to3.size(), 4u);  // 3 attempts, then the abort
  auto m = canopen::decode_sdo_request(to3[3]);
  EXPECT_EQ(m->kind, canopen::SdoMessage::Kind::Abort);
  EXPECT_EQ(m->abort_code, 0x05040000u);
}

TEST(MotorMaster, ReportsEveryCycleWhenAllTpdosAreIn) {
  BusLoop b;
  b.power_on();
  b.start();
  ASSERT_TRUE(b.run_until([&] { return all_ready(b); }, 2s));
  int complete = 0;
  b.master->set_cycle_observer([&](const motor::master::CycleTiming& c) {
    ++complete;
    EXPECT_EQ(*c.all_tpdos - c.sync_sent, Time{0});  // same tick in-process
  });
  b.run(1s);
  EXPECT_EQ(complete, 100);
}
