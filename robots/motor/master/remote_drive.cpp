#include "robots/motor/master/remote_drive.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "robots/motor/canopen/cia402.hpp"
#include "robots/motor/canopen/pdo.hpp"
#include "robots/motor/canopen/sdo.hpp"

namespace motor::master {

namespace cia402 = canopen::cia402;
namespace cob = canopen::cob;
namespace flags = canopen::pdo_cob_flags;
using namespace std::chrono_literals;

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::WaitBootUp: return "waiting for boot-up";
    case Phase::Configuring: return "configuring";
    case Phase::Enabling: return "enabling";
    case Phase::Operational: return "operational";
    case Phase::Faulted: return "fault";
    case Phase::Lost: return "lost";
    case Phase::Failed: return "configuration failed";
  }
  return "?";
}

namespace {
// The layouts the master maps (and therefore expects).
const canopen::PdoLayout kRpdo1{{{0x6040, 0, 16}, {0x60FF, 0, 32}}};
const canopen::PdoLayout kTpdo1{{{0x6041, 0, 16}, {0x606C, 0, 32}}};
const canopen::PdoLayout kTpdo2{{{0x6064, 0, 32}}};
constexpr std::chrono::milliseconds ms(uint32_t v) { return std::chrono::milliseconds(v); }
}  // namespace

RemoteDrive::RemoteDrive(const NodeSpec& spec, const MasterConfig& config, Send send)
    : spec_(spec),
      config_(config),
      send_(std::move(send)),
      sdo_(spec.id, send_, ms(config.sdo_timeout_ms), config.sdo_retries) {
  health_.node = spec.id;
  health_.name = spec.name;
  health_.role = spec.role;
  health_.required = spec.required;
  health_.reason = "not started";
  build_steps();
}

double RemoteDrive::counts_per_rad() const { return spec_.counts_per_rev / (2.0 * std::numbers::pi); }

void RemoteDrive::build_steps() {
  const canopen::NodeId n = spec_.id;
  const bool wheel = spec_.role != Role::Tool;
  auto w = [](uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
    return SdoTransfer{false, index, sub, value, size};
  };
  auto counts = [this](double rad) { return static_cast<uint32_t>(std::lround(rad * counts_per_rad())); };
  const auto consumer_ms = static_cast<uint32_t>(std::lround(config_.heartbeat_ms * config_.heartbeat_timeout_factor));
  steps_ = {
      SdoTransfer{true, 0x1000, 0, 0, 4},  // device type: must be CiA 402
      w(0x1017, 0, config_.drive_heartbeat_ms, 2),
      w(0x1016, 1, (uint32_t{config_.master_id} << 16) | (consumer_ms & 0xFFFF), 4),
      w(0x6060, 0, 3, 1),  // profile velocity mode
      w(0x6083, 0, counts(config_.acceleration), 4),
      w(0x6084, 0, counts(config_.deceleration), 4),
      w(0x6085, 0, counts(config_.quick_stop_deceleration), 4),
      w(0x607F, 0, counts(wheel ? config_.max_wheel_velocity : config_.max_tool_velocity), 4),
      // RPDO1: controlword + target velocity. Invalidate, map, validate (CiA 301 procedure).
      w(0x1400, 1, flags::kInvalid | cob::rpdo(0, n), 4),
      w(0x1400, 2, config_.rpdo_transmission_type, 1),
      w(0x1600, 0, 0, 1),
      w(0x1600, 1, kRpdo1.entries[0].encode(), 4),
      w(0x1600, 2, kRpdo1.entries[1].encode(), 4),
      w(0x1600, 0, 2, 1),
      w(0x1400, 1, cob::rpdo(0, n), 4),
      // TPDO1: statusword + velocity actual, every SYNC.
      w(0x1800, 1, flags::kInvalid | flags::kNoRtr | cob::tpdo(0, n), 4),
      w(0x1800, 2, 1, 1),
      w(0x1A00, 0, 0, 1),
      w(0x1A00, 1, kTpdo1.entries[0].encode(), 4),
      w(0x1A00, 2, kTpdo1.entries[1].encode(), 4),
      w(0x1A00, 0, 2, 1),
      w(0x1800, 1, flags::kNoRtr | cob::tpdo(0, n), 4),
      // TPDO2: position actual, every SYNC.
      w(0x1801, 1, flags::kInvalid | flags::kNoRtr | cob::tpdo(1, n), 4),
      w(0x1801, 2, 1, 1),
      w(0x1A01, 0, 0, 1),
      w(0x1A01, 1, kTpdo2.entries[0].encode(), 4),
      w(0x1A01, 0, 1, 1),
      w(0x1801, 1, flags::kNoRtr | cob::tpdo(1, n), 4),
  };
}

void RemoteDrive::set_phase(Phase p, std::string reason) {
  health_.phase = p;
  health_.reason = std::move(reason);
}

void RemoteDrive::begin(Time now, const std::string& reason) {
  sdo_.cancel();
  send_(canopen::encode_nmt(canopen::NmtCommand::ResetCommunication, spec_.id));
  set_phase(Phase::WaitBootUp, reason.empty() ? "waiting for boot-up" : reason);
  deadline_ = now + ms(config_.bootup_timeout_ms);
  heartbeat_watch_ = false;
  have_statusword_ = false;
  health_.emcy_active = false;
  position_.reset();
  ++epoch_;
}

void RemoteDrive::fail(Time now, const std::string& why) {
  sdo_.cancel();
  set_phase(Phase::Failed, why);
  heartbeat_watch_ = false;
  deadline_ = now + ms(config_.retry_delay_ms);
}

void RemoteDrive::next_step(Time now) {
  if (step_ < steps_.size()) {
    sdo_.start(steps_[step_], now);
    return;
  }
  send_(canopen::encode_nmt(canopen::NmtCommand::Start, spec_.id));
  set_phase(Phase::Enabling, "walking CiA 402 to operation enabled");
  deadline_ = now + ms(config_.enable_timeout_ms);
  heartbeat_watch_ = true;
  health_.last_heartbeat = now;  // the consumer time starts now
  last_cw_ = 0;
}

void RemoteDrive::on_heartbeat(canopen::NmtState s, Time now) {
  health_.nmt = s;
  health_.last_heartbeat = now;
  if (s == canopen::NmtState::BootUp) {
    // A (re)booted node: configure it, whatever we thought it was doing.
    ++replies_;
    ++epoch_;
    position_.reset();
    have_statusword_ = false;
    health_.emcy_active = false;
    set_phase(Phase::Configuring, "configuring by SDO");
    sdo_.cancel();
    step_ = 0;
    heartbeat_watch_ = false;
    next_step(now);
    return;
  }
  switch (health_.phase) {
    case Phase::Lost:
      begin(now, fmt::format("heartbeat back ({}), bringing it up again", canopen::nmt_state_name(s)));
      break;
    case Phase::Enabling:
    case Phase::Operational:
    case Phase::Faulted:
      if (s != canopen::NmtState::Operational)
        begin(now, fmt::format("node left operational: heartbeat says {}", canopen::nmt_state_name(s)));
      break;
    default: break;
  }
}

void RemoteDrive::on_emcy(const canopen::EmcyMessage& m, Time) {
  health_.last_emcy_code = m.code;
  health_.error_register = m.error_register;
  health_.emcy_active = m.code != canopen::emcy_code::kNoError;
  if (health_.emcy_active && health_.phase == Phase::Operational)
    health_.reason = fmt::format("EMCY 0x{:04X} ({}), error register 0x{:02X}", m.code, canopen::emcy_code_text(m.code),
                                 m.error_register);
  else if (!health_.emcy_active && health_.phase == Phase::Operational)
    health_.reason.clear();
}

void RemoteDrive::on_sdo_response(const pal::can::Frame& f, Time now) {
  if (health_.phase != Phase::Configuring) return;
  auto out = sdo_.on_response(f);
  if (!out) return;
  ++replies_;
  if (!out->ok) return fail(now, out->error);
  if (steps_[step_].upload && steps_[step_].index == 0x1000 && (out->value & 0xFFFF) != 0x0192)
    return fail(now, fmt::format("device type 0x{:08X} is not a CiA 402 drive", out->value));
  ++step_;
  next_step(now);
}

std::optional<std::string> RemoteDrive::on_tpdo(int pdo, const pal::can::Frame& f, Time now) {
  if (pdo == 0) {
    auto v = canopen::decode_pdo(f, kTpdo1);
    if (!v) return v.error();
    velocity_ = canopen::sign_extend((*v)[1], 32);
    tpdo_mask_ |= 0x1;
    on_statusword(static_cast<uint16_t>((*v)[0]), now);
    return std::nullopt;
  }
  if (pdo == 1) {
    auto v = canopen::decode_pdo(f, kTpdo2);
    if (!v) return v.error();
    position_ = canopen::sign_extend((*v)[0], 32);
    ++position_samples_;
    tpdo_mask_ |= 0x2;
    return std::nullopt;
  }
  return fmt::format("TPDO{} of node {} is not mapped by this master", pdo + 1, spec_.id);
}

void RemoteDrive::on_statusword(uint16_t sw, Time now) {
  health_.statusword = sw;
  health_.state = cia402::state_from_statusword(sw);
  have_statusword_ = true;
  const auto s = health_.state;
  const bool fault = s == cia402::State::Fault || s == cia402::State::FaultReactionActive;
  switch (health_.phase) {
    case Phase::Enabling:
      if (s == cia402::State::OperationEnabled) {
        ++health_.bringups;
        set_phase(Phase::Operational, health_.emcy_active ? health_.reason : "");
      } else if (fault) {
        set_phase(Phase::Faulted, fmt::format("fault (statusword 0x{:04X}, last EMCY 0x{:04X})", sw,
                                              health_.last_emcy_code));
        fault_since_ = now;
        next_fault_reset_ = now + ms(config_.fault_reset_delay_ms);
      }
      break;
    case Phase::Operational:
      if (fault) {
        set_phase(Phase::Faulted, fmt::format("fault (statusword 0x{:04X}, EMCY 0x{:04X} {})", sw,
                                              health_.last_emcy_code, canopen::emcy_code_text(health_.last_emcy_code)));
        fault_since_ = now;
        next_fault_reset_ = now + ms(config_.fault_reset_delay_ms);
      } else if (s != cia402::State::OperationEnabled) {
        set_phase(Phase::Enabling, fmt::format("drive left operation enabled: {}", cia402::state_name(s)));
        deadline_ = now + ms(config_.enable_timeout_ms);
      }
      break;
    case Phase::Faulted:
      if (!fault) {
        set_phase(Phase::Enabling, "fault reset, enabling again");
        deadline_ = now + ms(config_.enable_timeout_ms);
      }
      break;
    default: break;
  }
}

void RemoteDrive::update(Time now) {
  if (health_.phase == Phase::Configuring) {
    if (auto out = sdo_.update(now)) fail(now, out->error);
  }
  const auto hb_timeout = std::chrono::microseconds(
      std::llround(config_.drive_heartbeat_ms * config_.heartbeat_timeout_factor * 1000.0));
  if (heartbeat_watch_ && now - health_.last_heartbeat > hb_timeout) {
    heartbeat_watch_ = false;
    ++health_.losses;
    set_phase(Phase::Lost, fmt::format("no heartbeat for {} ms", std::chrono::duration_cast<std::chrono::milliseconds>(
                                                                         now - health_.last_heartbeat)
                                                                         .count()));
    return;
  }
  switch (health_.phase) {
    case Phase::WaitBootUp:
      if (now >= deadline_) begin(now, fmt::format("no boot-up within {} ms", config_.bootup_timeout_ms));
      break;
    case Phase::Failed:
      if (now >= deadline_) begin(now, "retrying after: " + health_.reason);
      break;
    case Phase::Enabling:
      if (now >= deadline_)
        begin(now, fmt::format("did not reach operation enabled within {} ms (state: {})", config_.enable_timeout_ms,
                               cia402::state_name(health_.state)));
      break;
    default: break;
  }
}

bool RemoteDrive::expects_tpdos() const {
  return health_.phase == Phase::Enabling || health_.phase == Phase::Operational || health_.phase == Phase::Faulted;
}

std::optional<pal::can::Frame> RemoteDrive::rpdo(int32_t target, Time now) {
  if (!expects_tpdos()) return std::nullopt;
  uint16_t cw = cia402::cw::kDisableVoltage;
  if (have_statusword_) {
    if (health_.phase == Phase::Faulted) {
      // Hold the fault visible, then one rising edge of bit 7 per fault_reset_delay.
      if (health_.state == cia402::State::Fault && now >= next_fault_reset_) {
        cw = cia402::cw::kFaultResetBit;
        next_fault_reset_ = now + ms(config_.fault_reset_delay_ms);
      }
    } else {
      cw = cia402::next_controlword_towards_enabled(health_.state, last_cw_);
    }
  }
  last_cw_ = cw;
  const int32_t t = (health_.phase == Phase::Operational && cw == cia402::cw::kEnableOperation) ? target : 0;
  return canopen::encode_pdo(cob::rpdo(0, spec_.id), kRpdo1, {cw, static_cast<uint32_t>(t)});
}

}  // namespace motor::master
