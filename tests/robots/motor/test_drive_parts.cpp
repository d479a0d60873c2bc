// The drive's parts on their own: object dictionary, CiA 402 device control (every transition
// of the table), the velocity profile and the first-order motor.
#include <gtest/gtest.h>

#include <cmath>

#include "robots/motor/drive/device_control.hpp"
#include "robots/motor/drive/first_order_motor.hpp"
#include "robots/motor/drive/object_dictionary.hpp"
#include "robots/motor/drive/velocity_profile.hpp"

using namespace motor::drive;
using canopen::SdoAbort;

TEST(ObjectDictionary, AccessRightsLengthsAndValidators) {
  ObjectDictionary od;
  od.add(0x2000, 0, "ro", DataType::U16, Access::RO, 7);
  od.add(0x2001, 0, "wo", DataType::U32, Access::WO, 0);
  od.add(0x2002, 0, "const", DataType::U8, Access::Const, 1);
  auto& rw = od.add(0x2003, 0, "rw", DataType::I8, Access::RW, static_cast<uint32_t>(-5));
  int writes = 0;
  rw.validate = [](uint32_t v) -> std::optional<SdoAbort> {
    return static_cast<int8_t>(v) > 100 ? std::optional{SdoAbort::ValueTooHigh} : std::nullopt;
  };
  rw.on_write = [&](uint32_t) { ++writes; };
  od.add(0x2004, 1, "sub 1", DataType::U32, Access::RW, 0);

  EXPECT_EQ(od.sdo_read(0x2000, 0).value, 7u);
  EXPECT_EQ(od.sdo_read(0x2000, 0).size, 2);
  EXPECT_EQ(od.sdo_read(0x2001, 0).abort, SdoAbort::WriteOnly);
  EXPECT_EQ(od.sdo_read(0x2999, 0).abort, SdoAbort::NoObject);
  EXPECT_EQ(od.sdo_read(0x2004, 2).abort, SdoAbort::NoSubIndex);
  EXPECT_EQ(od.sdo_write(0x2000, 0, 1, 2), SdoAbort::ReadOnly);
  EXPECT_EQ(od.sdo_write(0x2002, 0, 1, 1), SdoAbort::ReadOnly);
  EXPECT_EQ(od.sdo_write(0x2001, 0, 1, 2), SdoAbort::LengthMismatch);
  EXPECT_EQ(od.sdo_write(0x2001, 0, 0xDEADBEEF, 4), std::nullopt);
  EXPECT_EQ(od.get(0x2001, 0), 0xDEADBEEFu);
  EXPECT_EQ(od.get_signed(0x2003, 0), -5);
  EXPECT_EQ(od.sdo_write(0x2003, 0, 101, 1), SdoAbort::ValueTooHigh);
  EXPECT_EQ(writes, 0);
  EXPECT_EQ(od.sdo_write(0x2003, 0, 0x1FF, 0), std::nullopt);  // size not indicated: masked to 1 byte
  EXPECT_EQ(od.get_signed(0x2003, 0), -1);
  EXPECT_EQ(writes, 1);
  od.restore_defaults(0x2000, 0x2FFF);
  EXPECT_EQ(od.get_signed(0x2003, 0), -5);
  EXPECT_EQ(od.get(0x2001, 0), 0u);
  EXPECT_THROW(od.add(0x2000, 0, "again", DataType::U8, Access::RW, 0), std::invalid_argument);
  EXPECT_THROW(od.get(0x3000, 0), std::out_of_range);
}

namespace {
struct Walk {
  DeviceControl dc;
  std::vector<int> seen;
  void take(const std::vector<Transition>& ts) {
    for (const auto& t : ts) seen.push_back(t.number);
  }
  void cw(uint16_t c, int16_t qs = 2, bool cleared = true) { take(dc.controlword(c, qs, cleared)); }
  State s() const { return dc.state(); }
  void to_enabled() {
    take(dc.power_on());
    cw(0x06);
    cw(0x07);
    cw(0x0F);
    ASSERT_EQ(s(), State::OperationEnabled);
    seen.clear();
  }
};
}  // namespace

TEST(DeviceControl, PowerOnTakesTransitions0And1) {
  Walk w;
  EXPECT_EQ(w.s(), State::NotReadyToSwitchOn);
  w.take(w.dc.power_on());
  EXPECT_EQ(w.seen, (std::vector<int>{0, 1}));
  EXPECT_EQ(w.s(), State::SwitchOnDisabled);
}

TEST(DeviceControl, EnableSequence2_3_4) {
  Walk w;
  w.take(w.dc.power_on());
  w.seen.clear();
  w.cw(0x06);
  EXPECT_EQ(w.s(), State::ReadyToSwitchOn);
  w.cw(0x07);
  EXPECT_EQ(w.s(), State::SwitchedOn);
  w.cw(0x0F);
  EXPECT_EQ(w.s(), State::OperationEnabled);
  EXPECT_EQ(w.seen, (std::vector<int>{2, 3, 4}));
  // Enable operation straight from ready to switch on takes 3 and 4 at once.
  Walk v;
  v.take(v.dc.power_on());
  v.cw(0x06);
  v.seen.clear();
  v.cw(0x0F);
  EXPECT_EQ(v.seen, (std::vector<int>{3, 4}));
}

TEST(DeviceControl, Transitions5_6_7_8_9_10) {
  {
    Walk w;
    w.to_enabled();
    w.cw(0x07);  // disable operation
    EXPECT_EQ(w.s(), State::SwitchedOn);
    w.cw(0x06);  // shutdown
    EXPECT_EQ(w.s(), State::ReadyToSwitchOn);
    w.cw(0x00);  // disable voltage
    EXPECT_EQ(w.s(), State::SwitchOnDisabled);
    EXPECT_EQ(w.seen, (std::vector<int>{5, 6, 7}));
  }
  {
    Walk w;  // 7 by quick stop
    w.to_enabled();
    w.cw(0x06);
    w.cw(0x02);
    EXPECT_EQ(w.seen, (std::vector<int>{8, 7}));
    EXPECT_EQ(w.s(), State::SwitchOnDisabled);
  }
  {
    Walk w;
    w.to_enabled();
    w.cw(0x00);
    EXPECT_EQ(w.seen, (std::vector<int>{9}));
    EXPECT_EQ(w.s(), State::SwitchOnDisabled);
  }
  for (uint16_t c : {0x00, 0x02}) {  // 10 by disable voltage or quick stop
    Walk w;
    w.to_enabled();
    w.cw(0x07);
    w.cw(c);
    EXPECT_EQ(w.seen, (std::vector<int>{5, 10}));
    EXPECT_EQ(w.s(), State::SwitchOnDisabled);
  }
}

TEST(DeviceControl, QuickStop11_12_16) {
  {
    Walk w;  // option 2: ramp, then 12 when the stop completes
    w.to_enabled();
    w.cw(0x02, 2);
    EXPECT_EQ(w.s(), State::QuickStopActive);
    w.cw(0x0F, 2);  // enable operation is not allowed to leave with option 2
    EXPECT_EQ(w.s(), State::QuickStopActive);
    w.take(w.dc.stop_complete(2));
    EXPECT_EQ(w.s(), State::SwitchOnDisabled);
    EXPECT_EQ(w.seen, (std::vector<int>{11, 12}));
  }
  {
    Walk w;  // option 6: stays in quick stop active; 16 back to operation enabled
    w.to_enabled();
    w.cw(0x02, 6);
    w.take(w.dc.stop_complete(6));
    EXPECT_EQ(w.s(), State::QuickStopActive);
    w.cw(0x0F, 6);
    EXPECT_EQ(w.s(), State::OperationEnabled);
    EXPECT_EQ(w.seen, (std::vector<int>{11, 16}));
  }
  {
    Walk w;  // option 5, left by disable voltage (12)
    w.to_enabled();
    w.cw(0x02, 5);
    w.cw(0x00, 5);
    EXPECT_EQ(w.seen, (std::vector<int>{11, 12}));
  }
  {
    Walk w;  // option 0: disable drive function, 11 and 12 at once
    w.to_enabled();
    w.cw(0x02, 0);
    EXPECT_EQ(w.seen, (std::vector<int>{11, 12}));
    EXPECT_EQ(w.s(), State::SwitchOnDisabled);
  }
}

TEST(DeviceControl, Fault13_14_15OnTheRisingEdgeOnly) {
  Walk w;
  w.to_enabled();
  w.take(w.dc.fault());
  EXPECT_EQ(w.s(), State::FaultReactionActive);
  w.take(w.dc.fault());  // a second fault during the reaction changes nothing
  w.cw(0x0F);            // commands are ignored during the reaction
  EXPECT_EQ(w.s(), State::FaultReactionActive);
  w.take(w.dc.stop_complete(2));
  EXPECT_EQ(w.s(), State::Fault);
  w.cw(0x80, 2, /*cleared=*/false);  // cause still present: no reset
  EXPECT_EQ(w.s(), State::Fault);
  w.cw(0x80, 2, true);  // bit 7 still high: no edge
  EXPECT_EQ(w.s(), State::Fault);
  w.cw(0x00);
  w.cw(0x80);
  EXPECT_EQ(w.s(), State::SwitchOnDisabled);
  EXPECT_EQ(w.seen, (std::vector<int>{13, 14, 15}));
  // 13 from a state with the power stage off.
  Walk v;
  v.take(v.dc.power_on());
  v.seen.clear();
  v.take(v.dc.fault());
  EXPECT_EQ(v.seen, (std::vector<int>{13}));
}

TEST(VelocityProfile, RampNumbers) {
  VelocityProfile p;
  p.step(10000, 100000, 50000, 0.05);  // speeding up: 100000 * 0.05
  EXPECT_DOUBLE_EQ(p.demand(), 5000);
  p.step(10000, 100000, 50000, 0.10);  // reaches the target, no overshoot
  EXPECT_DOUBLE_EQ(p.demand(), 10000);
  p.step(4000, 100000, 50000, 0.02);  // slowing down at the deceleration
  EXPECT_DOUBLE_EQ(p.demand(), 9000);
  // Reversal: 9000 -> 0 at 50000 takes 0.18 s, the remaining 0.02 s accelerate at 100000.
  p.step(-10000, 100000, 50000, 0.20);
  EXPECT_NEAR(p.demand(), -2000, 1e-9);
  p.step(-10000, 100000, 50000, 1.0);
  EXPECT_DOUBLE_EQ(p.demand(), -10000);
}

TEST(FirstOrderMotor, FollowsAsAFirstOrderLagAndIntegratesExactly) {
  FirstOrderMotor m({0.02, 0.5, 60.0});
  m.write({10.0, true});
  for (int i = 0; i < 20; ++i) m.step(0.001);  // one time constant
  EXPECT_NEAR(m.read().velocity, 10.0 * (1 - std::exp(-1.0)), 1e-9);
  // Position is the integral: 10 (t - tau (1 - e^{-t/tau})) at t = tau.
  EXPECT_NEAR(m.read().position, 10.0 * (0.02 - 0.02 * (1 - std::exp(-1.0))), 1e-9);
  m.write({100.0, true});  // clamped to max_velocity
  m.step(10.0);
  EXPECT_NEAR(m.read().velocity, 60.0, 1e-9);
  m.write({100.0, false});  // coasting with coast_tau
  m.step(0.5);
  EXPECT_NEAR(m.read().velocity, 60.0 * std::exp(-1.0), 1e-9);
  m.inject_fault(0x2310);
  EXPECT_EQ(m.read().fault, 0x2310);
  EXPECT_THROW(FirstOrderMotor({0.0, 0.5, 1.0}), std::invalid_argument);
}
