// One drive node through its frames: NMT, SDO server errors, PDO mapping by SDO, heartbeats,
// quick stop, fault reaction, profile velocity ramps.
#include <gtest/gtest.h>

#include "drive_fixture.hpp"
#include "robots/motor/canopen/emcy.hpp"

using namespace motor::testing;
using canopen::NmtCommand;
using canopen::NmtState;
using motor::drive::State;

namespace {
std::vector<uint8_t> heartbeat_states(const std::vector<Frame>& frames) {
  std::vector<uint8_t> out;
  for (const auto& f : frames)
    if (f.id == 0x704) out.push_back(f.data[0]);
  return out;
}
int32_t i32(const Frame& f, int at) {
  return static_cast<int32_t>(f.data[at] | (f.data[at + 1] << 8) | (f.data[at + 2] << 16) |
                              (static_cast<uint32_t>(f.data[at + 3]) << 24));
}
}  // namespace

class DriveNodeTest : public DriveFixture {};

TEST_F(DriveNodeTest, BootsIntoPreOperationalWithBootUpThenHeartbeats) {
  boot();
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(sent[0], canopen::encode_heartbeat(4, NmtState::BootUp));
  EXPECT_EQ(node.nmt_state(), NmtState::PreOperational);
  EXPECT_EQ(node.state(), State::SwitchOnDisabled);
  sent.clear();
  run(1000ms);
  EXPECT_EQ(heartbeat_states(sent), std::vector<uint8_t>(10, 0x7F));  // 100 ms period
}

TEST_F(DriveNodeTest, NmtStateMachine) {
  boot();
  nmt(NmtCommand::Start);
  EXPECT_EQ(node.nmt_state(), NmtState::Operational);
  deliver(canopen::encode_nmt(NmtCommand::Stop, 5));  // another node: ignored
  EXPECT_EQ(node.nmt_state(), NmtState::Operational);
  nmt(NmtCommand::Stop);
  EXPECT_EQ(node.nmt_state(), NmtState::Stopped);
  sent.clear();
  deliver(canopen::encode_sdo_upload_request(4, 0x1000, 0));  // no SDO while stopped
  EXPECT_TRUE(sent.empty());
  run(100ms);
  EXPECT_EQ(heartbeat_states(sent), (std::vector<uint8_t>{0x04}));
  nmt(NmtCommand::EnterPreOperational);
  EXPECT_EQ(node.nmt_state(), NmtState::PreOperational);
  deliver(canopen::encode_nmt(NmtCommand::Start, 0));  // broadcast
  EXPECT_EQ(node.nmt_state(), NmtState::Operational);

  // Reset communication restores 0x1000-0x1FFF only; reset node restores everything.
  write_ok(0x1017, 0, 250, 2);
  write_ok(0x6083, 0, 12345, 4);
  sent.clear();
  nmt(NmtCommand::ResetCommunication);
  EXPECT_EQ(sent.at(0), canopen::encode_heartbeat(4, NmtState::BootUp));
  EXPECT_EQ(node.nmt_state(), NmtState::PreOperational);
  EXPECT_EQ(node.od().get(0x1017, 0), 100u);
  EXPECT_EQ(node.od().get(0x6083, 0), 12345u);
  nmt(NmtCommand::ResetNode);
  EXPECT_EQ(node.od().get(0x6083, 0), 100000u);
  EXPECT_EQ(node.nmt_state(), NmtState::PreOperational);
  EXPECT_EQ(node.stats().rejected, 0u);
  deliver(Frame{0, false, false, false, 1, {0x01}});  // NMT with DLC 1
  EXPECT_EQ(node.stats().rejected, 1u);
  EXPECT_EQ(node.stats().last_rejection, "node 4 (test drive): NMT: frame 0x000 has DLC 1, expected 2");
}

TEST_F(DriveNodeTest, SdoServerAnswersAndAbortsWithCiaCodes) {
  boot();
  auto up = canopen::decode_sdo_response(sdo_read(0x1000, 0));
  ASSERT_TRUE(up);
  EXPECT_EQ(up->kind, canopen::SdoMessage::Kind::UploadData);
  EXPECT_EQ(up->size, 4);
  EXPECT_EQ(up->value(), 0x00020192u);
  EXPECT_EQ(sdo_read(0x6041, 0).data[0], 0x4B);  // 2-byte upload
  EXPECT_EQ(abort_code(sdo_read(0x2222, 0)), 0x06020000u);      // unknown object
  EXPECT_EQ(abort_code(sdo_read(0x1018, 9)), 0x06090011u);      // unknown sub-index
  EXPECT_EQ(abort_code(sdo_write(0x6060, 0, 3, 2)), 0x06070010u);  // I8 written with 2 bytes
  EXPECT_EQ(abort_code(sdo_write(0x6041, 0, 0, 2)), 0x06010002u);  // statusword is read-only
  EXPECT_EQ(abort_code(sdo_write(0x1000, 0, 0, 4)), 0x06010002u);  // const
  EXPECT_EQ(abort_code(sdo_write(0x6060, 0, 1, 1)), 0x06090030u);  // profile position not offered
  EXPECT_EQ(abort_code(sdo_write(0x6083, 0, 0, 4)), 0x06090032u);  // zero acceleration
  EXPECT_EQ(abort_code(sdo_write(0x605A, 0, 3, 2)), 0x06090030u);  // quick stop option 3 unsupported
  EXPECT_EQ(abort_code(sdo_write(0x1016, 1, (4u << 16) | 100, 4)), 0x06040043u);  // consume itself
  // A segmented download initiate is answered, not ignored.
  sent.clear();
  deliver(Frame{0x604, false, false, false, 8, {0x21, 0x08, 0x10, 0, 20, 0, 0, 0}});
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(abort_code(sent[0]), 0x05040001u);
  EXPECT_EQ(sent[0].data[1], 0x08);  // echoes the index
  EXPECT_EQ(sent[0].data[2], 0x10);
  // An SDO frame with a wrong DLC is rejected and counted, with no answer.
  sent.clear();
  deliver(Frame{0x604, false, false, false, 4, {0x40, 0x00, 0x10, 0}});
  EXPECT_TRUE(sent.empty());
  EXPECT_EQ(node.stats().rejected, 1u);
  EXPECT_EQ(node.stats().sdo_aborts_sent, 10u);
  EXPECT_EQ(node.stats().last_abort_code, 0x05040001u);
  // Size not indicated (0x22) writes the object's own size.
  sent.clear();
  deliver(Frame{0x604, false, false, false, 8, {0x22, 0x60, 0x60, 0, 3, 0, 0, 0}});
  EXPECT_EQ(sent.at(0).data[0], 0x60);
  EXPECT_EQ(node.od().get(0x6060, 0), 3u);
}

TEST_F(DriveNodeTest, DefaultPdosOnSync) {
  boot();
  nmt(NmtCommand::Start);
  enable();
  write_ok(0x60FF, 0, 2000, 4);
  run(200ms);
  sent.clear();
  deliver(canopen::encode_sync());
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].id, 0x184u);
  EXPECT_EQ(sent[0].dlc, 6);
  const uint16_t sw = static_cast<uint16_t>(sent[0].data[0] | (sent[0].data[1] << 8));
  EXPECT_EQ(sw & 0x6F, 0x27);     // operation enabled
  EXPECT_TRUE(sw & (1u << 10));   // target reached
  EXPECT_EQ(i32(sent[0], 2), 2000);
  EXPECT_EQ(sent[1].id, 0x284u);
  EXPECT_EQ(sent[1].dlc, 4);
  EXPECT_NEAR(i32(sent[1], 0), node.rad_to_counts(motor.read().position), 1.0);
  // No PDOs in pre-operational.
  nmt(NmtCommand::EnterPreOperational);
  sent.clear();
  deliver(canopen::encode_sync());
  EXPECT_TRUE(sent.empty());
}

TEST_F(DriveNodeTest, PdoMappingBySdoWithTheCia301Procedure) {
  boot();
  // Mapping a valid PDO, or an entry while the count is not zero, is refused.
  EXPECT_EQ(abort_code(sdo_write(0x1A00, 0, 0, 1)), 0x06010000u);
  write_ok(0x1800, 1, 0xC0000184, 4);  // invalidate TPDO1
  EXPECT_EQ(abort_code(sdo_write(0x1A00, 1, 0x60640020, 4)), 0x06010000u);
  write_ok(0x1A00, 0, 0, 1);
  EXPECT_EQ(abort_code(sdo_write(0x1A00, 1, 0x22220020, 4)), 0x06020000u);  // no such object
  EXPECT_EQ(abort_code(sdo_write(0x1A00, 1, 0x10170010, 4)), 0x06040041u);  // heartbeat time: not mappable
  EXPECT_EQ(abort_code(sdo_write(0x1A00, 1, 0x60640010, 4)), 0x06040043u);  // I32 mapped as 16 bits
  write_ok(0x1A00, 1, 0x60410010, 4);  // statusword
  write_ok(0x1A00, 2, 0x60640020, 4);  // position
  write_ok(0x1A00, 3, 0x606C0020, 4);  // velocity: 80 bits
  EXPECT_EQ(abort_code(sdo_write(0x1A00, 0, 3, 1)), 0x06040042u);
  EXPECT_EQ(abort_code(sdo_write(0x1A00, 0, 9, 1)), 0x06090031u);
  write_ok(0x1A00, 0, 2, 1);
  write_ok(0x1800, 1, 0xC0000190, 4);  // still invalid: the id may change
  write_ok(0x1800, 1, 0xC0000184, 4);
  write_ok(0x1800, 1, 0x40000184, 4);  // valid again
  EXPECT_EQ(abort_code(sdo_write(0x1800, 1, 0x40000185, 4)), 0x06090030u);  // valid PDO: id fixed
  write_ok(0x1800, 2, 2, 1);  // every second SYNC
  EXPECT_EQ(abort_code(sdo_write(0x1800, 2, 252, 1)), 0x06090030u);  // RTR-only: not offered
  // RPDO: a read-only object cannot be received.
  write_ok(0x1400, 1, 0x80000204, 4);
  write_ok(0x1600, 0, 0, 1);
  EXPECT_EQ(abort_code(sdo_write(0x1600, 1, 0x60410010, 4)), 0x06040041u);
  write_ok(0x1600, 1, 0x60FF0020, 4);  // target velocity only
  write_ok(0x1600, 0, 1, 1);
  write_ok(0x1400, 1, 0x00000204, 4);

  nmt(NmtCommand::Start);
  enable();
  run(10ms);
  deliver(canopen::encode_pdo(0x204, canopen::PdoLayout{{{0x60FF, 0, 32}}}, {1234}));
  EXPECT_EQ(node.od().get_signed(0x60FF, 0), 1234);
  sent.clear();
  deliver(canopen::encode_sync());
  EXPECT_TRUE(frames_with_id(0x184).empty());  // type 2: not on the first SYNC
  deliver(canopen::encode_sync());
  auto t = frames_with_id(0x184);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].dlc, 6);  // statusword + position
  EXPECT_EQ(i32(t[0], 2), node.od().get_signed(0x6064, 0));
  // Reset communication brings the default mapping back.
  nmt(NmtCommand::ResetCommunication);
  EXPECT_EQ(node.od().get(0x1A00, 2), 0x606C0020u);
  EXPECT_EQ(node.od().get(0x1600, 0), 2u);
}

TEST_F(DriveNodeTest, SynchronousRpdoWaitsForTheSyncAndAcyclicTpdoOnlyOnChange) {
  boot();
  write_ok(0x1400, 2, 1, 1);  // RPDO1 synchronous
  write_ok(0x1801, 2, 0, 1);  // TPDO2 acyclic synchronous
  nmt(NmtCommand::Start);
  write_ok(0x6060, 0, 3, 1);
  const canopen::PdoLayout rpdo1{{{0x6040, 0, 16}, {0x60FF, 0, 32}}};
  deliver(canopen::encode_pdo(0x204, rpdo1, {0x06, 0}));
  EXPECT_EQ(node.state(), State::SwitchOnDisabled);  // not yet
  sent.clear();
  deliver(canopen::encode_sync());
  EXPECT_EQ(node.state(), State::ReadyToSwitchOn);
  EXPECT_EQ(frames_with_id(0x284).size(), 1u);  // first time: sent
  sent.clear();
  deliver(canopen::encode_sync());
  EXPECT_TRUE(frames_with_id(0x284).empty());  // position unchanged: not sent
}

TEST_F(DriveNodeTest, EventTpdoWithEventTimerAndInhibitTime) {
  boot();
  write_ok(0x1801, 1, 0xC0000284, 4);
  write_ok(0x1801, 2, 255, 1);
  write_ok(0x1801, 3, 200, 2);  // inhibit 20 ms
  write_ok(0x1801, 5, 50, 2);   // event timer 50 ms
  write_ok(0x1801, 1, 0x40000284, 4);
  nmt(NmtCommand::Start);
  sent.clear();
  run(500ms);  // standing still: only the timer sends (first at once, then every 50 ms)
  EXPECT_EQ(frames_with_id(0x284).size(), 10u);
  enable();
  write_ok(0x60FF, 0, 50000, 4);
  sent.clear();
  run(500ms);  // moving: on every change, but no closer than 20 ms
  EXPECT_EQ(frames_with_id(0x284).size(), 25u);
}

TEST_F(DriveNodeTest, WrongLengthRpdoGivesEmcyAndIsSurvived) {
  boot();
  nmt(NmtCommand::Start);
  sent.clear();
  deliver(Frame{0x204, false, false, false, 3, {0x06, 0, 0}});
  EXPECT_EQ(node.stats().pdo_length_errors, 1u);
  auto e = frames_with_id(0x084);
  ASSERT_EQ(e.size(), 1u);
  auto m = canopen::decode_emcy(e[0]);
  EXPECT_EQ(m->code, canopen::emcy_code::kPdoLengthShort);
  EXPECT_EQ(m->error_register, 0x11);  // generic + communication
  EXPECT_EQ(node.od().get(0x1001, 0), 0x11u);
  deliver(Frame{0x204, false, false, false, 8, {0x06, 0, 0, 0, 0, 0, 0, 0}});
  EXPECT_EQ(canopen::decode_emcy(frames_with_id(0x084).at(0))->code, 0x8210);  // still the same error: no new EMCY
  EXPECT_EQ(node.state(), State::SwitchOnDisabled);  // not applied
  sent.clear();
  deliver(canopen::encode_pdo(0x204, canopen::PdoLayout{{{0x6040, 0, 16}, {0x60FF, 0, 32}}}, {0x06, 0}));
  EXPECT_EQ(node.state(), State::ReadyToSwitchOn);
  e = frames_with_id(0x084);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(canopen::decode_emcy(e[0])->code, 0x0000);  // error reset
  EXPECT_EQ(node.od().get(0x1001, 0), 0u);
  EXPECT_EQ(node.stats().rejected, 2u);
}

TEST_F(DriveNodeTest, ProfileVelocityRampNumbers) {
  boot();
  nmt(NmtCommand::Start);
  write_ok(0x6083, 0, 100000, 4);
  write_ok(0x6084, 0, 50000, 4);
  enable();
  write_ok(0x60FF, 0, 10000, 4);
  run(50ms);
  EXPECT_NEAR(node.velocity_demand(), 5000, 1e-6);
  EXPECT_EQ(node.od().get_signed(0x606B, 0), 5000);
  EXPECT_NEAR(motor.command().velocity, node.counts_to_rad(5000), 1e-9);
  EXPECT_TRUE(motor.command().enabled);
  run(50ms);
  EXPECT_NEAR(node.velocity_demand(), 10000, 1e-6);
  write_ok(0x60FF, 0, 0, 4);
  run(100ms);
  EXPECT_NEAR(node.velocity_demand(), 5000, 1e-6);  // deceleration 50000
  // Above 0x607F the target is clamped and "internal limit active" is set.
  write_ok(0x607F, 0, 8000, 4);
  write_ok(0x60FF, 0, 20000, 4);
  run(1000ms);
  EXPECT_NEAR(node.velocity_demand(), 8000, 1e-6);
  EXPECT_TRUE(node.statusword() & (1u << 11));
  EXPECT_NEAR(motor.read().velocity, node.counts_to_rad(8000), 1e-6);
  EXPECT_EQ(node.od().get_signed(0x606C, 0), 8000);
  // Halt (bit 8) ramps to zero and stays enabled.
  controlword(0x10F);
  run(200ms);
  EXPECT_EQ(node.velocity_demand(), 0.0);
  EXPECT_EQ(node.state(), State::OperationEnabled);
  // Mode 0: no motion either.
  controlword(0x0F);
  write_ok(0x6060, 0, 0, 1);
  run(100ms);
  EXPECT_EQ(node.velocity_demand(), 0.0);
}

TEST_F(DriveNodeTest, QuickStopRampsAtQuickStopDecelerationThenSwitchesOnDisabled) {
  boot();
  nmt(NmtCommand::Start);
  write_ok(0x6085, 0, 400000, 4);
  enable();
  write_ok(0x60FF, 0, 10000, 4);
  run(200ms);
  ASSERT_NEAR(node.velocity_demand(), 10000, 1e-6);
  transitions.clear();
  controlword(0x02);
  EXPECT_EQ(node.state(), State::QuickStopActive);
  EXPECT_EQ(node.statusword() & 0x6F, 0x07);
  run(10ms);
  EXPECT_NEAR(node.velocity_demand(), 6000, 1e-6);  // 400000 * 0.01
  run(15ms);
  EXPECT_EQ(node.velocity_demand(), 0.0);  // 25 ms to stop
  run(1ms);
  EXPECT_EQ(node.state(), State::SwitchOnDisabled);
  EXPECT_FALSE(motor.command().enabled);
  EXPECT_EQ(transitions, (std::vector<int>{11, 12}));
  // Option 5: slow-down ramp (0x6084) and stay; enable operation resumes.
  write_ok(0x605A, 0, 5, 2);
  enable();
  run(200ms);
  controlword(0x02);
  run(20ms);
  EXPECT_NEAR(node.velocity_demand(), 10000 - 100000 * 0.02, 1e-6);
  run(200ms);
  EXPECT_EQ(node.state(), State::QuickStopActive);
  controlword(0x0F);
  EXPECT_EQ(node.state(), State::OperationEnabled);
}

TEST_F(DriveNodeTest, MotorFaultReactsSendsEmcyAndResetsOnlyWhenCleared) {
  boot();
  nmt(NmtCommand::Start);
  enable();
  write_ok(0x60FF, 0, 10000, 4);
  run(200ms);
  sent.clear();
  transitions.clear();
  motor.inject_fault(canopen::emcy_code::kOverCurrent);
  run(1ms);
  EXPECT_EQ(node.state(), State::FaultReactionActive);
  auto e = frames_with_id(0x084);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(canopen::decode_emcy(e[0])->code, 0x2310);
  EXPECT_EQ(canopen::decode_emcy(e[0])->error_register, 0x03);  // generic + current
  EXPECT_EQ(node.od().get(0x603F, 0), 0x2310u);
  run(30ms);  // quick stop ramp (default option 2): 10000 / 400000 = 25 ms
  EXPECT_EQ(node.state(), State::Fault);
  EXPECT_EQ(node.statusword() & 0x4F, 0x08);
  EXPECT_FALSE(motor.command().enabled);
  controlword(0x80);  // cause still there
  EXPECT_EQ(node.state(), State::Fault);
  motor.clear_fault();
  controlword(0x00);
  sent.clear();
  deliver(canopen::encode_sdo_download_request(4, 0x6040, 0, 0x80, 2));
  EXPECT_EQ(sent.size(), 2u);  // the EMCY, then the SDO answer
  EXPECT_EQ(node.state(), State::SwitchOnDisabled);
  EXPECT_EQ(canopen::decode_emcy(frames_with_id(0x084).at(0))->code, 0x0000);
  EXPECT_EQ(node.od().get(0x603F, 0), 0u);
  EXPECT_EQ(node.od().get(0x1001, 0), 0u);
  EXPECT_EQ(transitions, (std::vector<int>{13, 14, 15}));
}

TEST_F(DriveNodeTest, SilentMasterMakesTheDriveQuickStop) {
  boot();
  write_ok(0x1016, 1, (127u << 16) | 150, 4);
  nmt(NmtCommand::Start);
  enable();
  write_ok(0x60FF, 0, 10000, 4);
  // The master's heartbeat every 100 ms keeps the drive enabled.
  for (int i = 0; i < 5; ++i) {
    deliver(canopen::encode_heartbeat(127, NmtState::Operational));
    run(100ms);
  }
  EXPECT_EQ(node.state(), State::OperationEnabled);
  deliver(canopen::encode_heartbeat(127, NmtState::Operational));
  const Time last = now;
  sent.clear();
  run(150ms);
  EXPECT_EQ(node.state(), State::OperationEnabled);  // exactly the consumer time: not yet
  run(1ms);
  EXPECT_EQ(node.state(), State::QuickStopActive);
  EXPECT_EQ(now - last, 151ms);
  EXPECT_EQ(node.stats().heartbeat_timeouts, 1u);
  auto e = frames_with_id(0x084);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(canopen::decode_emcy(e[0])->code, 0x8130);
  EXPECT_EQ(node.nmt_state(), NmtState::PreOperational);  // 0x1029:01 = 0
  run(30ms);
  EXPECT_EQ(node.state(), State::SwitchOnDisabled);
  EXPECT_EQ(node.velocity_demand(), 0.0);
  // The master comes back: the communication error clears.
  sent.clear();
  deliver(canopen::encode_heartbeat(127, NmtState::Operational));
  EXPECT_EQ(canopen::decode_emcy(frames_with_id(0x084).at(0))->code, 0x0000);
}

TEST_F(DriveNodeTest, AbortConnectionOptionFaultAndNmtStop) {
  boot();
  write_ok(0x6007, 0, 1, 2);  // fault on connection loss
  EXPECT_EQ(abort_code(sdo_write(0x6007, 0, 4, 2)), 0x06090030u);
  nmt(NmtCommand::Start);
  enable();
  nmt(NmtCommand::Stop);
  EXPECT_EQ(node.state(), State::FaultReactionActive);
  EXPECT_EQ(node.od().get(0x603F, 0), canopen::emcy_code::kCommunication);
  run(5ms);
  EXPECT_EQ(node.state(), State::Fault);
}

TEST_F(DriveNodeTest, PowerOffFallsSilent) {
  boot();
  node.power_off();
  sent.clear();
  run(500ms);
  deliver(canopen::encode_sdo_upload_request(4, 0x1000, 0));
  EXPECT_TRUE(sent.empty());
  node.power_on(now);
  EXPECT_EQ(sent.at(0), canopen::encode_heartbeat(4, NmtState::BootUp));
}
