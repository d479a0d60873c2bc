#pragma once
// One drive node on a captured bus, with a first-order motor, stepped in 1 ms ticks.
#include <gtest/gtest.h>

#include <vector>

#include "robots/motor/canopen/heartbeat.hpp"
#include "robots/motor/canopen/nmt.hpp"
#include "robots/motor/canopen/pdo.hpp"
#include "robots/motor/canopen/sdo.hpp"
#include "robots/motor/canopen/sync.hpp"
#include "robots/motor/drive/drive_node.hpp"
#include "robots/motor/drive/first_order_motor.hpp"

namespace motor::testing {

using namespace std::chrono_literals;
using canopen::Time;
using pal::can::Frame;

class DriveFixture : public ::testing::Test {
 protected:
  explicit DriveFixture(drive::DriveConfig cfg = make_config())
      : node(cfg, motor, [this](const Frame& f) { sent.push_back(f); }) {
    node.set_transition_observer([this](const drive::Transition& t) { transitions.push_back(t.number); });
  }

  static drive::DriveConfig make_config() {
    drive::DriveConfig c;
    c.node_id = 4;
    c.name = "test drive";
    return c;
  }

  void boot() {
    node.power_on(now);
    node.update(now);
  }
  // Advances time in 1 ms steps, stepping the motor and the node.
  void run(Time d) {
    const Time end = now + d;
    while (now < end) {
      now += 1ms;
      motor.step(0.001);
      node.update(now);
    }
  }
  void deliver(const Frame& f) { node.on_frame(f, now); }

  // SDO through the bus; returns the response frame.
  Frame sdo_write(uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
    sent.clear();
    deliver(canopen::encode_sdo_download_request(4, index, sub, value, size));
    EXPECT_EQ(sent.size(), 1u);
    return sent.empty() ? Frame{} : sent.back();
  }
  Frame sdo_read(uint16_t index, uint8_t sub) {
    sent.clear();
    deliver(canopen::encode_sdo_upload_request(4, index, sub));
    EXPECT_EQ(sent.size(), 1u);
    return sent.empty() ? Frame{} : sent.back();
  }
  // Returns the abort code of a response, 0 when it is not an abort.
  static uint32_t abort_code(const Frame& f) {
    auto m = canopen::decode_sdo_response(f);
    return (m && m->kind == canopen::SdoMessage::Kind::Abort) ? m->abort_code : 0;
  }
  void write_ok(uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
    const Frame r = sdo_write(index, sub, value, size);
    ASSERT_EQ(abort_code(r), 0u) << std::hex << "write 0x" << index << ":" << int(sub) << " aborted 0x"
                                 << abort_code(r);
  }
  void nmt(canopen::NmtCommand c) { deliver(canopen::encode_nmt(c, 4)); }
  void controlword(uint16_t cw) { write_ok(0x6040, 0, cw, 2); }
  void enable() {
    write_ok(0x6060, 0, 3, 1);
    controlword(0x06);
    controlword(0x07);
    controlword(0x0F);
    ASSERT_EQ(node.state(), drive::State::OperationEnabled);
  }
  std::vector<Frame> frames_with_id(uint32_t id) const {
    std::vector<Frame> out;
    for (const auto& f : sent)
      if (f.id == id) out.push_back(f);
    return out;
  }

  Time now{1000000};  // 1 s
  drive::FirstOrderMotor motor;
  std::vector<Frame> sent;
  std::vector<int> transitions;
  drive::DriveNode node;
};

}  // namespace motor::testing
