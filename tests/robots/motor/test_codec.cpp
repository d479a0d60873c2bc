// The CANopen codec, frame by frame: every message type both ways, and malformed frames.
#include <gtest/gtest.h>

#include "robots/motor/canopen/cia402.hpp"
#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/emcy.hpp"
#include "robots/motor/canopen/heartbeat.hpp"
#include "robots/motor/canopen/nmt.hpp"
#include "robots/motor/canopen/pdo.hpp"
#include "robots/motor/canopen/sdo.hpp"
#include "robots/motor/canopen/sync.hpp"

using namespace canopen;
using pal::can::Frame;

namespace {
Frame make(uint32_t id, std::initializer_list<uint8_t> bytes) {
  Frame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(bytes.size());
  int i = 0;
  for (uint8_t b : bytes) f.data[i++] = b;
  return f;
}
}  // namespace

TEST(CobId, ClassifiesThePredefinedConnectionSet) {
  EXPECT_EQ(classify(0x000).service, Service::Nmt);
  EXPECT_EQ(classify(0x080).service, Service::Sync);
  EXPECT_EQ(classify(0x081).service, Service::Emcy);
  EXPECT_EQ(classify(0x081).node, 1);
  EXPECT_EQ(classify(0x182).service, Service::Tpdo);
  EXPECT_EQ(classify(0x182).pdo, 0);
  EXPECT_EQ(classify(0x483).pdo, 3);
  EXPECT_EQ(classify(0x203).service, Service::Rpdo);
  EXPECT_EQ(classify(0x503).pdo, 3);
  EXPECT_EQ(classify(0x5FF).service, Service::SdoResponse);
  EXPECT_EQ(classify(0x5FF).node, 127);
  EXPECT_EQ(classify(0x601).service, Service::SdoRequest);
  EXPECT_EQ(classify(0x77F).service, Service::Heartbeat);
  EXPECT_EQ(classify(0x700).service, Service::Unknown);  // node 0 does not exist
  EXPECT_EQ(classify(0x7E5).service, Service::Unknown);  // LSS, not ours
  EXPECT_EQ(classify(0x800).service, Service::Unknown);
  EXPECT_EQ(describe(0x181), "0x181 (TPDO1 of node 1)");
  EXPECT_EQ(describe(0x7E5), "0x7E5 (not in the predefined connection set)");
}

TEST(Nmt, EncodesEveryCommand) {
  const std::pair<NmtCommand, uint8_t> cmds[] = {{NmtCommand::Start, 0x01},
                                                 {NmtCommand::Stop, 0x02},
                                                 {NmtCommand::EnterPreOperational, 0x80},
                                                 {NmtCommand::ResetNode, 0x81},
                                                 {NmtCommand::ResetCommunication, 0x82}};
  for (auto [c, byte] : cmds) {
    const Frame f = encode_nmt(c, 5);
    EXPECT_EQ(f, make(0x000, {byte, 5}));
    auto m = decode_nmt(f);
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->command, c);
    EXPECT_EQ(m->node, 5);
    EXPECT_TRUE(m->addresses(5));
    EXPECT_FALSE(m->addresses(6));
  }
  EXPECT_TRUE(decode_nmt(make(0, {0x01, 0}))->addresses(42));  // node 0: all nodes
}

TEST(Nmt, RejectsMalformedFrames) {
  EXPECT_EQ(decode_nmt(make(0, {0x01})).error(), "NMT: frame 0x000 has DLC 1, expected 2");
  EXPECT_EQ(decode_nmt(make(0, {0x01, 1, 0})).error(), "NMT: frame 0x000 has DLC 3, expected 2");
  EXPECT_EQ(decode_nmt(make(0, {0x03, 1})).error(), "NMT: unknown command specifier 0x03");
  EXPECT_EQ(decode_nmt(make(0, {0x01, 200})).error(), "NMT: node id 200 is above 127");
  Frame rtr = make(0, {0x01, 1});
  rtr.remote = true;
  EXPECT_EQ(decode_nmt(rtr).error(), "NMT: frame 0x000 is a remote (RTR) frame");
  Frame ext = make(0, {0x01, 1});
  ext.extended = true;
  EXPECT_EQ(decode_nmt(ext).error(), "NMT: frame 0x0 has a 29-bit identifier, CANopen uses 11-bit");
  EXPECT_THROW(decode_nmt(make(0, {0x01})).value(), std::logic_error);
}

TEST(Sync, WithAndWithoutCounter) {
  EXPECT_EQ(encode_sync(), make(0x080, {}));
  EXPECT_EQ(encode_sync(7), make(0x080, {7}));
  EXPECT_FALSE(decode_sync(make(0x080, {}))->counter.has_value());
  EXPECT_EQ(*decode_sync(make(0x080, {240}))->counter, 240);
  EXPECT_EQ(decode_sync(make(0x080, {0})).error(), "SYNC: counter 0 outside 1..240");
  EXPECT_EQ(decode_sync(make(0x080, {1, 2})).error(), "SYNC: frame 0x080 has DLC 2, expected 0..1");
}

TEST(Heartbeat, EveryStateAndBadOnes) {
  for (auto s : {NmtState::BootUp, NmtState::Stopped, NmtState::Operational, NmtState::PreOperational}) {
    const Frame f = encode_heartbeat(9, s);
    EXPECT_EQ(f, make(0x709, {static_cast<uint8_t>(s)}));
    auto m = decode_heartbeat(f);
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->node, 9);
    EXPECT_EQ(m->state, s);
  }
  EXPECT_EQ(decode_heartbeat(make(0x709, {0x05, 0})).error(), "heartbeat: frame 0x709 has DLC 2, expected 1");
  EXPECT_EQ(decode_heartbeat(make(0x709, {0x85})).error(),
            "heartbeat: node 9 reports state 0x85, not one of 0x00/0x04/0x05/0x7F");
  EXPECT_FALSE(decode_heartbeat(make(0x189, {0x05})));
}

TEST(Emcy, RoundTripAndLength) {
  EmcyMessage m;
  m.node = 3;
  m.code = emcy_code::kOverCurrent;
  m.error_register = error_register::kGeneric | error_register::kCurrent;
  m.vendor = {1, 2, 3, 4, 5};
  const Frame f = encode_emcy(m);
  EXPECT_EQ(f, make(0x083, {0x10, 0x23, 0x03, 1, 2, 3, 4, 5}));
  auto d = decode_emcy(f);
  ASSERT_TRUE(d) << d.error();
  EXPECT_EQ(d->node, 3);
  EXPECT_EQ(d->code, 0x2310);
  EXPECT_EQ(d->error_register, 0x03);
  EXPECT_EQ(d->vendor[4], 5);
  EXPECT_EQ(decode_emcy(make(0x083, {0x10, 0x23, 0x03})).error(), "EMCY: frame 0x083 has DLC 3, expected 8");
  EXPECT_STREQ(emcy_code_text(0x8130), "heartbeat error");
  EXPECT_STREQ(emcy_code_text(0x0000), "error reset");
  EXPECT_STREQ(emcy_code_text(0x1234), "unlisted");
}

TEST(Sdo, ExpeditedDownloadRequestsOfEachSize) {
  EXPECT_EQ(encode_sdo_download_request(2, 0x6060, 0, 3, 1), make(0x602, {0x2F, 0x60, 0x60, 0, 3, 0, 0, 0}));
  EXPECT_EQ(encode_sdo_download_request(2, 0x1017, 0, 100, 2), make(0x602, {0x2B, 0x17, 0x10, 0, 100, 0, 0, 0}));
  EXPECT_EQ(encode_sdo_download_request(2, 0x2000, 1, 0xABCDEF, 3),
            make(0x602, {0x27, 0x00, 0x20, 1, 0xEF, 0xCD, 0xAB, 0}));
  EXPECT_EQ(encode_sdo_download_request(2, 0x60FF, 0, 0xFFFFFF9C, 4),
            make(0x602, {0x23, 0xFF, 0x60, 0, 0x9C, 0xFF, 0xFF, 0xFF}));
  // Bytes beyond the size are zero, whatever the value held.
  EXPECT_EQ(encode_sdo_download_request(2, 0x6060, 0, 0x1234, 1), make(0x602, {0x2F, 0x60, 0x60, 0, 0x34, 0, 0, 0}));
  EXPECT_THROW(encode_sdo_download_request(2, 0x6060, 0, 0, 5), std::invalid_argument);
  for (uint8_t size = 1; size <= 4; ++size) {
    auto m = decode_sdo_request(encode_sdo_download_request(5, 0x1234, 0x56, 0x11223344, size));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->kind, SdoMessage::Kind::DownloadRequest);
    EXPECT_EQ(m->index, 0x1234);
    EXPECT_EQ(m->sub, 0x56);
    EXPECT_EQ(m->size, size);
    EXPECT_EQ(m->value(), 0x11223344u & (size == 4 ? 0xFFFFFFFFu : (1u << (8 * size)) - 1));
  }
  // e=1, s=0: size not indicated.
  auto m = decode_sdo_request(make(0x605, {0x22, 0x40, 0x60, 0, 0x0F, 0, 0, 0}));
  EXPECT_EQ(m->kind, SdoMessage::Kind::DownloadRequest);
  EXPECT_EQ(m->size, 0);
  EXPECT_EQ(m->value(), 0x0Fu);
}

TEST(Sdo, UploadAndResponses) {
  EXPECT_EQ(encode_sdo_upload_request(1, 0x1000, 0), make(0x601, {0x40, 0x00, 0x10, 0, 0, 0, 0, 0}));
  EXPECT_EQ(decode_sdo_request(encode_sdo_upload_request(1, 0x1000, 0))->kind, SdoMessage::Kind::UploadRequest);
  EXPECT_EQ(encode_sdo_download_ack(1, 0x1017, 0), make(0x581, {0x60, 0x17, 0x10, 0, 0, 0, 0, 0}));
  EXPECT_EQ(decode_sdo_response(encode_sdo_download_ack(1, 0x1017, 0))->kind, SdoMessage::Kind::DownloadAck);
  const uint8_t cmd[] = {0, 0x4F, 0x4B, 0x47, 0x43};
  for (uint8_t size = 1; size <= 4; ++size) {
    const Frame f = encode_sdo_upload_data(1, 0x6041, 0, 0x00000637, size);
    EXPECT_EQ(f.data[0], cmd[size]);
    auto m = decode_sdo_response(f);
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->kind, SdoMessage::Kind::UploadData);
    EXPECT_EQ(m->size, size);
    EXPECT_EQ(m->value(), size == 1 ? 0x37u : 0x637u);
  }
}

TEST(Sdo, AbortCarriesTheCodeBothWays) {
  const Frame a = encode_sdo_abort(0x581, 0x6041, 0, code(SdoAbort::ReadOnly));
  EXPECT_EQ(a, make(0x581, {0x80, 0x41, 0x60, 0, 0x02, 0x00, 0x01, 0x06}));
  auto m = decode_sdo_response(a);
  EXPECT_EQ(m->kind, SdoMessage::Kind::Abort);
  EXPECT_EQ(m->abort_code, 0x06010002u);
  auto c = decode_sdo_request(encode_sdo_abort(0x601, 0x1000, 0, code(SdoAbort::Timeout)));
  EXPECT_EQ(c->kind, SdoMessage::Kind::Abort);
  EXPECT_EQ(c->abort_code, 0x05040000u);
}

TEST(Sdo, EveryAbortCodeWeEmitHasItsCiaValueAndText) {
  const std::pair<SdoAbort, uint32_t> table[] = {
      {SdoAbort::Timeout, 0x05040000},           {SdoAbort::CommandSpecifier, 0x05040001},
      {SdoAbort::UnsupportedAccess, 0x06010000}, {SdoAbort::WriteOnly, 0x06010001},
      {SdoAbort::ReadOnly, 0x06010002},          {SdoAbort::NoObject, 0x06020000},
      {SdoAbort::NotMappable, 0x06040041},       {SdoAbort::PdoLengthExceeded, 0x06040042},
      {SdoAbort::ParameterIncompatible, 0x06040043}, {SdoAbort::LengthMismatch, 0x06070010},
      {SdoAbort::NoSubIndex, 0x06090011},        {SdoAbort::ValueRange, 0x06090030},
      {SdoAbort::ValueTooHigh, 0x06090031},      {SdoAbort::ValueTooLow, 0x06090032},
  };
  for (auto [a, v] : table) {
    EXPECT_EQ(code(a), v);
    EXPECT_STRNE(sdo_abort_text(v), "unlisted abort code") << std::hex << v;
    auto m = decode_sdo_response(encode_sdo_abort(0x585, 0x2000, 1, v));
    EXPECT_EQ(m->abort_code, v);
  }
  EXPECT_STREQ(sdo_abort_text(0x06020000), "object does not exist in the object dictionary");
  EXPECT_STREQ(sdo_abort_text(0x12345678), "unlisted abort code");
}

TEST(Sdo, SegmentedAndBlockAreUnsupportedNotMisread) {
  // Initiate segmented download (e=0, s=1) and block download (ccs 6).
  EXPECT_EQ(decode_sdo_request(make(0x601, {0x21, 0x08, 0x10, 0, 10, 0, 0, 0}))->kind, SdoMessage::Kind::Unsupported);
  EXPECT_EQ(decode_sdo_request(make(0x601, {0xC6, 0x08, 0x10, 0, 10, 0, 0, 0}))->kind, SdoMessage::Kind::Unsupported);
  EXPECT_EQ(decode_sdo_request(make(0x601, {0x00, 0, 0, 0, 0, 0, 0, 0}))->kind, SdoMessage::Kind::Unsupported);
  // Segmented upload response (e=0).
  EXPECT_EQ(decode_sdo_response(make(0x581, {0x41, 0x08, 0x10, 0, 20, 0, 0, 0}))->kind,
            SdoMessage::Kind::Unsupported);
}

TEST(Sdo, RejectsWrongDlcAndWrongDirection) {
  EXPECT_EQ(decode_sdo_request(make(0x601, {0x40, 0x00, 0x10, 0})).error(),
            "SDO request: frame 0x601 has DLC 4, expected 8");
  EXPECT_EQ(decode_sdo_response(make(0x581, {0x60, 0x17, 0x10, 0, 0, 0, 0})).error(),
            "SDO response: frame 0x581 has DLC 7, expected 8");
  EXPECT_EQ(decode_sdo_request(encode_sdo_download_ack(1, 0x1017, 0)).error(),
            "SDO request: 0x581 (SDO response of node 1) is not an SDO request COB-ID");
}

TEST(Pdo, MappingEntriesEncodeAsCia301) {
  constexpr MappingEntry e{0x60FF, 0, 32};
  EXPECT_EQ(e.encode(), 0x60FF0020u);
  EXPECT_EQ(MappingEntry::decode(0x60410010), (MappingEntry{0x6041, 0, 16}));
  EXPECT_EQ(MappingEntry::decode(0x20010208), (MappingEntry{0x2001, 2, 8}));
}

TEST(Pdo, PacksLittleEndianInMappingOrder) {
  const PdoLayout layout{{{0x6041, 0, 16}, {0x606C, 0, 32}}};
  EXPECT_EQ(layout.bytes(), 6);
  const Frame f = encode_pdo(0x181, layout, {0x0637, static_cast<uint32_t>(-1000)});
  EXPECT_EQ(f, make(0x181, {0x37, 0x06, 0x18, 0xFC, 0xFF, 0xFF}));
  auto v = decode_pdo(f, layout);
  ASSERT_TRUE(v) << v.error();
  EXPECT_EQ((*v)[0], 0x0637u);
  EXPECT_EQ(sign_extend((*v)[1], 32), -1000);
  EXPECT_EQ(sign_extend(0xFF, 8), -1);
  EXPECT_EQ(sign_extend(0x7F, 8), 127);
  EXPECT_EQ(sign_extend(0x8000, 16), -32768);
  EXPECT_EQ(decode_pdo(make(0x181, {0x37, 0x06, 0x18, 0xFC, 0xFF}), layout).error(),
            "PDO: frame 0x181 has DLC 5, expected 6");
  EXPECT_EQ(decode_pdo(make(0x181, {0x37, 0x06, 0x18, 0xFC, 0xFF, 0xFF, 0}), layout).error(),
            "PDO: frame 0x181 has DLC 7, expected 6");
  EXPECT_THROW(encode_pdo(0x181, layout, {1}), std::invalid_argument);
  EXPECT_THROW(encode_pdo(0x181, PdoLayout{{{0x6041, 0, 12}}}, {1}), std::invalid_argument);
}

namespace cia = canopen::cia402;

TEST(Cia402, StatuswordDecodesEveryStateWithNoiseBits) {
  const std::pair<uint16_t, cia::State> rows[] = {
      {0x0000, cia::State::NotReadyToSwitchOn}, {0x0040, cia::State::SwitchOnDisabled},
      {0x0021, cia::State::ReadyToSwitchOn},    {0x0023, cia::State::SwitchedOn},
      {0x0027, cia::State::OperationEnabled},   {0x0007, cia::State::QuickStopActive},
      {0x000F, cia::State::FaultReactionActive}, {0x0008, cia::State::Fault},
  };
  for (auto [sw, st] : rows) {
    EXPECT_EQ(cia::state_from_statusword(sw), st) << std::hex << sw;
    // Voltage enabled, remote, target reached, warning do not change the state.
    EXPECT_EQ(cia::state_from_statusword(sw | 0x0690), st) << std::hex << sw;
    EXPECT_EQ(cia::state_from_statusword(cia::statusword_state_bits(st)), st);
  }
  EXPECT_EQ(cia::state_from_statusword(0x0001), cia::State::Unknown);
}

TEST(Cia402, ControlwordCommands) {
  EXPECT_EQ(cia::command_from_controlword(0x06), cia::Command::Shutdown);
  EXPECT_EQ(cia::command_from_controlword(0x0E), cia::Command::Shutdown);  // bit 3 is "don't care"
  EXPECT_EQ(cia::command_from_controlword(0x07), cia::Command::SwitchOn);
  EXPECT_EQ(cia::command_from_controlword(0x0F), cia::Command::EnableOperation);
  EXPECT_EQ(cia::command_from_controlword(0x10F), cia::Command::EnableOperation);  // halt bit
  EXPECT_EQ(cia::command_from_controlword(0x00), cia::Command::DisableVoltage);
  EXPECT_EQ(cia::command_from_controlword(0x0D), cia::Command::DisableVoltage);  // bit 1 clear
  EXPECT_EQ(cia::command_from_controlword(0x02), cia::Command::QuickStop);
  EXPECT_EQ(cia::command_from_controlword(0x0B), cia::Command::QuickStop);
  EXPECT_EQ(cia::command_from_controlword(0x80), cia::Command::FaultReset);
  for (auto c : {cia::Command::Shutdown, cia::Command::SwitchOn, cia::Command::EnableOperation,
                 cia::Command::DisableVoltage, cia::Command::QuickStop, cia::Command::FaultReset})
    EXPECT_EQ(cia::command_from_controlword(cia::controlword_for(c)), c) << cia::command_name(c);
}

TEST(Cia402, MasterWalkTowardsEnabled) {
  using S = cia::State;
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::SwitchOnDisabled, 0), 0x06);
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::ReadyToSwitchOn, 0x06), 0x07);
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::SwitchedOn, 0x07), 0x0F);
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::OperationEnabled, 0x0F), 0x0F);
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::QuickStopActive, 0x0F), 0x00);
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::Fault, 0x00), 0x80);
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::Fault, 0x80), 0x00);  // make the next edge
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::FaultReactionActive, 0x0F), 0x00);
  EXPECT_EQ(cia::next_controlword_towards_enabled(S::NotReadyToSwitchOn, 0), 0x00);
}
