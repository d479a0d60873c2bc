#include "robots/motor/drive/drive_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robots/motor/canopen/cia402.hpp"
#include "robots/motor/canopen/heartbeat.hpp"
#include "robots/motor/canopen/sdo.hpp"
#include "robots/motor/canopen/sync.hpp"

namespace motor::drive {

using canopen::SdoAbort;
namespace cob = canopen::cob;
namespace flags = canopen::pdo_cob_flags;
namespace sw = canopen::cia402::sw;

namespace {
using A = Access;
using T = DataType;
using Abort = std::optional<SdoAbort>;

// CiA 402 objects this drive implements.
constexpr uint16_t kErrorCode = 0x603F;
constexpr uint16_t kAbortConnection = 0x6007;
constexpr uint16_t kControlword = 0x6040;
constexpr uint16_t kStatusword = 0x6041;
constexpr uint16_t kQuickStopOption = 0x605A;
constexpr uint16_t kFaultReactionOption = 0x605E;
constexpr uint16_t kModes = 0x6060;
constexpr uint16_t kModesDisplay = 0x6061;
constexpr uint16_t kPositionActual = 0x6064;
constexpr uint16_t kVelocityDemand = 0x606B;
constexpr uint16_t kVelocityActual = 0x606C;
constexpr uint16_t kVelocityWindow = 0x606D;
constexpr uint16_t kMaxProfileVelocity = 0x607F;
constexpr uint16_t kProfileAcceleration = 0x6083;
constexpr uint16_t kProfileDeceleration = 0x6084;
constexpr uint16_t kQuickStopDeceleration = 0x6085;
constexpr uint16_t kTargetVelocity = 0x60FF;
constexpr uint16_t kSupportedModes = 0x6502;
constexpr int8_t kProfileVelocityMode = 3;

uint16_t comm_index(int pdo, bool receive) { return static_cast<uint16_t>((receive ? 0x1400 : 0x1800) + pdo); }
uint16_t map_index(int pdo, bool receive) { return static_cast<uint16_t>((receive ? 0x1600 : 0x1A00) + pdo); }

uint8_t error_class_bits(uint16_t code) {
  switch (code >> 12) {
    case 0x2: return canopen::error_register::kCurrent;
    case 0x3: return canopen::error_register::kVoltage;
    case 0x4: return canopen::error_register::kTemperature;
    case 0x8: return canopen::error_register::kCommunication;
    default: return canopen::error_register::kManufacturer;
  }
}

Abort positive(uint32_t v) { return v == 0 ? Abort{SdoAbort::ValueTooLow} : std::nullopt; }
}  // namespace

DriveNode::DriveNode(DriveConfig config, MotorHardware& hardware, Send send)
    : config_(std::move(config)), hw_(hardware), send_(std::move(send)) {
  if (!canopen::valid_node_id(config_.node_id))
    throw std::invalid_argument(fmt::format("drive '{}': node id {} outside 1..127", config_.name, config_.node_id));
  if (!(config_.counts_per_rev > 0))
    throw std::invalid_argument(fmt::format("drive '{}': counts_per_rev {} must be > 0", config_.name,
                                            config_.counts_per_rev));
  build_dictionary();
  rebuild_pdos();
}

double DriveNode::counts_to_rad(double counts) const { return counts * 2.0 * std::numbers::pi / config_.counts_per_rev; }
double DriveNode::rad_to_counts(double rad) const { return rad * config_.counts_per_rev / (2.0 * std::numbers::pi); }

// ---------------------------------------------------------------- object dictionary

void DriveNode::build_dictionary() {
  const canopen::NodeId n = config_.node_id;
  od_.add(0x1000, 0, "device type", T::U32, A::Const, 0x00020192);  // CiA 402, servo drive
  od_.add(0x1001, 0, "error register", T::U8, A::RO, 0, true);
  od_.add(0x1005, 0, "COB-ID SYNC", T::U32, A::RW, cob::kSync).validate = [](uint32_t v) -> Abort {
    if (v & (1u << 30)) return SdoAbort::ValueRange;  // this device cannot produce SYNC
    if (v & flags::kExtended) return SdoAbort::ValueRange;
    return std::nullopt;
  };
  od_.add(0x1014, 0, "COB-ID EMCY", T::U32, A::RO, cob::emcy(n));
  od_.add(0x1016, 0, "consumer heartbeat time: entries", T::U8, A::Const, 1);
  auto& consumer = od_.add(0x1016, 1, "consumer heartbeat time", T::U32, A::RW, 0);
  consumer.validate = [n](uint32_t v) -> Abort {
    const unsigned node = (v >> 16) & 0xFF;
    if (v >> 24) return SdoAbort::ValueRange;  // reserved bits
    if (node != 0 && !canopen::valid_node_id(node)) return SdoAbort::ValueRange;
    if (node == n && (v & 0xFFFF)) return SdoAbort::ParameterIncompatible;  // consuming itself
    return std::nullopt;
  };
  consumer.on_write = [this](uint32_t) {
    consumer_last_.reset();  // consumption starts with the next heartbeat received
    consumer_lost_ = false;
    set_error_flag(heartbeat_error_, false, 0);
  };
  od_.add(0x1017, 0, "producer heartbeat time", T::U16, A::RW, config_.heartbeat_ms).on_write = [this](uint32_t ms) {
    next_heartbeat_ = now_ + std::chrono::milliseconds(ms);
  };
  od_.add(0x1018, 0, "identity: entries", T::U8, A::Const, 4);
  od_.add(0x1018, 1, "vendor-ID", T::U32, A::RO, config_.vendor_id);
  od_.add(0x1018, 2, "product code", T::U32, A::RO, config_.product_code);
  od_.add(0x1018, 3, "revision number", T::U32, A::RO, config_.revision);
  od_.add(0x1018, 4, "serial number", T::U32, A::RO, config_.serial);
  od_.add(0x1029, 0, "error behaviour: entries", T::U8, A::Const, 1);
  od_.add(0x1029, 1, "communication error", T::U8, A::RW, 0).validate = [](uint32_t v) -> Abort {
    return v > 2 ? Abort{SdoAbort::ValueRange} : std::nullopt;  // 0 pre-operational, 1 no change, 2 stopped
  };
  for (int i = 0; i < 4; ++i) add_pdo_objects(i, true);
  for (int i = 0; i < 4; ++i) add_pdo_objects(i, false);

  od_.add(kAbortConnection, 0, "abort connection option code", T::I16, A::RW, abort_connection_option::kQuickStop)
      .validate = [](uint32_t v) -> Abort { return v > 3 ? Abort{SdoAbort::ValueRange} : std::nullopt; };
  od_.add(kErrorCode, 0, "error code", T::U16, A::RO, 0, true);
  od_.add(kControlword, 0, "controlword", T::U16, A::RW, 0, true).on_write = [this](uint32_t v) {
    on_controlword(static_cast<uint16_t>(v));
  };
  od_.add(kStatusword, 0, "statusword", T::U16, A::RO, 0, true);
  od_.add(kQuickStopOption, 0, "quick stop option code", T::I16, A::RW, quick_stop_option::kQuickStopRamp).validate =
      [](uint32_t v) -> Abort {
    return quick_stop_option::supported(static_cast<int16_t>(v)) ? std::nullopt : Abort{SdoAbort::ValueRange};
  };
  od_.add(kFaultReactionOption, 0, "fault reaction option code", T::I16, A::RW, fault_reaction_option::kQuickStopRamp)
      .validate = [](uint32_t v) -> Abort {
    return fault_reaction_option::supported(static_cast<int16_t>(v)) ? std::nullopt : Abort{SdoAbort::ValueRange};
  };
  od_.add(kModes, 0, "modes of operation", T::I8, A::RW, 0, true).validate = [](uint32_t v) -> Abort {
    const auto mode = static_cast<int8_t>(v);
    return (mode == 0 || mode == kProfileVelocityMode) ? std::nullopt : Abort{SdoAbort::ValueRange};
  };
  od_.add(kModesDisplay, 0, "modes of operation display", T::I8, A::RO, 0, true);
  od_.add(kPositionActual, 0, "position actual value", T::I32, A::RO, 0, true);
  od_.add(kVelocityDemand, 0, "velocity demand value", T::I32, A::RO, 0, true);
  od_.add(kVelocityActual, 0, "velocity actual value", T::I32, A::RO, 0, true);
  od_.add(kVelocityWindow, 0, "velocity window", T::U16, A::RW, config_.velocity_window);
  od_.add(kMaxProfileVelocity, 0, "max profile velocity", T::U32, A::RW, config_.max_profile_velocity).validate = positive;
  od_.add(kProfileAcceleration, 0, "profile acceleration", T::U32, A::RW, config_.profile_acceleration).validate = positive;
  od_.add(kProfileDeceleration, 0, "profile deceleration", T::U32, A::RW, config_.profile_deceleration).validate = positive;
  od_.add(kQuickStopDeceleration, 0, "quick stop deceleration", T::U32, A::RW, config_.quick_stop_deceleration).validate =
      positive;
  od_.add(kTargetVelocity, 0, "target velocity", T::I32, A::RW, 0, true);
  od_.add(kSupportedModes, 0, "supported drive modes", T::U32, A::RO, 1u << 2);  // pv
}

void DriveNode::add_pdo_objects(int i, bool receive) {
  const canopen::NodeId n = config_.node_id;
  const uint16_t comm = comm_index(i, receive);
  const uint16_t map = map_index(i, receive);
  // Defaults: RPDO1 = controlword + target velocity; TPDO1 = statusword + velocity actual,
  // TPDO2 = position actual, both on every SYNC. The others exist but are not valid.
  std::vector<uint32_t> mapping;
  if (receive && i == 0) mapping = {0x60400010, 0x60FF0020};
  if (!receive && i == 0) mapping = {0x60410010, 0x606C0020};
  if (!receive && i == 1) mapping = {0x60640020};
  const uint32_t base = receive ? cob::rpdo(i, n) : (cob::tpdo(i, n) | flags::kNoRtr);
  const uint32_t cob_default = mapping.empty() ? (base | flags::kInvalid) : base;

  auto rebuild = [this](uint32_t) { rebuild_pdos(); };
  od_.add(comm, 0, "highest sub-index", T::U8, A::Const, receive ? 2 : 5);
  auto& c = od_.add(comm, 1, "COB-ID used by PDO", T::U32, A::RW, cob_default);
  c.validate = [this, i, receive](uint32_t v) { return validate_pdo_cob(i, receive, v); };
  c.on_write = rebuild;
  auto& t = od_.add(comm, 2, "transmission type", T::U8, A::RW, receive ? 255 : 1);
  t.validate = [](uint32_t v) -> Abort {
    return (v <= 240 || v == 254 || v == 255) ? std::nullopt : Abort{SdoAbort::ValueRange};  // no RTR types
  };
  t.on_write = rebuild;
  if (!receive) {
    od_.add(comm, 3, "inhibit time", T::U16, A::RW, 0).on_write = rebuild;
    od_.add(comm, 5, "event timer", T::U16, A::RW, 0).on_write = rebuild;
  }
  auto& count = od_.add(map, 0, "number of mapped objects", T::U8, A::RW, static_cast<uint32_t>(mapping.size()));
  count.validate = [this, i, receive](uint32_t v) { return validate_mapping_count(i, receive, v); };
  count.on_write = rebuild;
  for (int k = 1; k <= canopen::kMaxMappedObjects; ++k) {
    const uint32_t def = k <= static_cast<int>(mapping.size()) ? mapping[k - 1] : 0;
    auto& e = od_.add(map, static_cast<uint8_t>(k), fmt::format("mapped object {}", k), T::U32, A::RW, def);
    e.validate = [this, i, receive](uint32_t v) { return validate_mapping_entry(i, receive, v); };
  }
}

Abort DriveNode::validate_pdo_cob(int i, bool receive, uint32_t v) const {
  if (v & flags::kExtended) return SdoAbort::ValueRange;  // 29-bit PDOs are not supported
  const uint32_t old = od_.get(comm_index(i, receive), 1);
  const bool was_valid = !(old & flags::kInvalid);
  const bool valid = !(v & flags::kInvalid);
  if (valid && (v & flags::kIdMask) == 0) return SdoAbort::ValueRange;
  // CiA 301: the CAN-ID of a valid PDO may not change; invalidate it first.
  if (was_valid && valid && (v & flags::kIdMask) != (old & flags::kIdMask)) return SdoAbort::ValueRange;
  return std::nullopt;
}

Abort DriveNode::validate_mapping_count(int i, bool receive, uint32_t v) const {
  if (v > canopen::kMaxMappedObjects) return SdoAbort::ValueTooHigh;
  if (!(od_.get(comm_index(i, receive), 1) & flags::kInvalid)) return SdoAbort::UnsupportedAccess;  // PDO valid
  int bits = 0;
  for (uint32_t k = 1; k <= v; ++k) {
    const uint32_t e = od_.get(map_index(i, receive), static_cast<uint8_t>(k));
    if (e == 0) return SdoAbort::ParameterIncompatible;  // an empty entry inside the count
    bits += static_cast<int>(e & 0xFF);
  }
  if (bits > 8 * canopen::kMaxPdoBytes) return SdoAbort::PdoLengthExceeded;
  return std::nullopt;
}

Abort DriveNode::validate_mapping_entry(int i, bool receive, uint32_t v) const {
  if (od_.get(map_index(i, receive), 0) != 0) return SdoAbort::UnsupportedAccess;  // disable mapping first
  if (v == 0) return std::nullopt;
  const auto m = canopen::MappingEntry::decode(v);
  const ObjectDictionary::Entry* e = od_.find(m.index, m.sub);
  if (!e) return SdoAbort::NoObject;
  if (!e->mappable) return SdoAbort::NotMappable;
  if (receive && (e->access == A::RO || e->access == A::Const)) return SdoAbort::NotMappable;
  if (!receive && e->access == A::WO) return SdoAbort::NotMappable;
  if (m.bits != 8 * size_of(e->type)) return SdoAbort::ParameterIncompatible;
  return std::nullopt;
}

void DriveNode::rebuild_pdos() {
  for (int receive = 0; receive < 2; ++receive) {
    for (int i = 0; i < 4; ++i) {
      Pdo& p = receive ? rpdo_[i] : tpdo_[i];
      const uint16_t comm = comm_index(i, receive);
      const uint32_t cobv = od_.get(comm, 1);
      p.valid = !(cobv & flags::kInvalid);
      p.cob_id = cobv & flags::kIdMask;
      p.transmission_type = static_cast<uint8_t>(od_.get(comm, 2));
      p.layout.entries.clear();
      const uint32_t count = od_.get(map_index(i, receive), 0);
      for (uint32_t k = 1; k <= count; ++k)
        p.layout.entries.push_back(canopen::MappingEntry::decode(od_.get(map_index(i, receive), static_cast<uint8_t>(k))));
      if (p.layout.entries.empty()) p.valid = false;  // nothing to transfer
      p.sync_count = 0;
      p.pending.reset();
      p.last_sent.reset();
      if (!receive) p.next_event = now_ + std::chrono::milliseconds(od_.get(comm, 5));
    }
  }
}

// ---------------------------------------------------------------- NMT and lifecycle

void DriveNode::power_on(Time now) {
  now_ = now;
  powered_ = true;
  last_update_ = now;
  reset_application();
  reset_communication(now);
}

void DriveNode::power_off() {
  powered_ = false;
  nmt_ = canopen::NmtState::BootUp;
  profile_.reset();
  hw_.write({0.0, false});
}

void DriveNode::reset_application() {
  od_.restore_defaults(0x2000, 0xFFFF);
  control_ = DeviceControl{};
  record(control_.power_on());
  profile_.reset();
  device_fault_ = 0;
  limit_active_ = false;
  hw_.write({0.0, false});
}

void DriveNode::reset_communication(Time now) {
  od_.restore_defaults(0x1000, 0x1FFF);
  rebuild_pdos();
  consumer_last_.reset();
  consumer_lost_ = false;
  heartbeat_error_ = false;
  pdo_error_ = false;
  od_.set(0x1001, 0, error_register());
  send(canopen::encode_heartbeat(config_.node_id, canopen::NmtState::BootUp));
  nmt_ = canopen::NmtState::PreOperational;
  next_heartbeat_ = now + std::chrono::milliseconds(od_.get(0x1017, 0));
}

void DriveNode::on_nmt(const pal::can::Frame& f, Time now) {
  auto m = canopen::decode_nmt(f);
  if (!m) return reject(m.error());
  if (!m->addresses(config_.node_id)) {
    ++stats_.ignored;
    return;
  }
  using canopen::NmtCommand;
  using canopen::NmtState;
  switch (m->command) {
    case NmtCommand::Start: nmt_ = NmtState::Operational; break;
    case NmtCommand::Stop:
      abort_connection(canopen::emcy_code::kCommunication);
      nmt_ = NmtState::Stopped;
      break;
    case NmtCommand::EnterPreOperational: nmt_ = NmtState::PreOperational; break;
    case NmtCommand::ResetNode:
      reset_application();
      reset_communication(now);
      break;
    case NmtCommand::ResetCommunication:
      abort_connection(canopen::emcy_code::kCommunication);
      reset_communication(now);
      break;
  }
}

// ---------------------------------------------------------------- frames in

bool DriveNode::on_frame(const pal::can::Frame& f, Time now) {
  now_ = now;
  if (!powered_) return false;
  ++stats_.frames;
  const canopen::NodeId n = config_.node_id;
  if (f.error || f.extended) {  // not CANopen traffic (29-bit) or a controller error report
    ++stats_.ignored;
    return false;
  }
  if (f.id == cob::kNmt) {
    const size_t before = stats_.ignored;
    on_nmt(f, now);
    return stats_.ignored == before;
  }
  if (f.id == (od_.get(0x1005, 0) & flags::kIdMask)) {
    on_sync(f, now);
    return true;
  }
  if (f.id == cob::sdo_request(n)) {
    on_sdo(f);
    return true;
  }
  const uint32_t consumer = od_.get(0x1016, 1);
  if ((consumer & 0xFFFF) != 0 && f.id == cob::heartbeat(static_cast<canopen::NodeId>((consumer >> 16) & 0x7F))) {
    on_heartbeat(f, now);
    return true;
  }
  for (int i = 0; i < 4; ++i) {
    if (rpdo_[i].valid && rpdo_[i].cob_id == f.id) {
      on_rpdo(i, f);
      return true;
    }
  }
  for (const Pdo& p : tpdo_) {
    if (p.valid && p.cob_id == f.id && f.remote) {
      reject(fmt::format("TPDO 0x{:03X}: remote request, but this PDO does not allow RTR", f.id));
      return true;
    }
  }
  ++stats_.ignored;
  return false;
}

void DriveNode::on_sync(const pal::can::Frame& f, Time now) {
  auto m = canopen::decode_sync(f);
  if (!m) return reject(m.error());
  ++stats_.syncs;
  if (nmt_ != canopen::NmtState::Operational) return;
  for (Pdo& p : rpdo_) {
    if (p.valid && p.pending) {
      apply_rpdo(p, *p.pending);
      p.pending.reset();
    }
  }
  read_hardware();
  refresh_status();
  for (Pdo& p : tpdo_) {
    if (!p.valid || !canopen::is_synchronous(p.transmission_type)) continue;
    std::vector<uint32_t> values = sample(p);
    if (p.transmission_type == 0) {  // acyclic synchronous: at a SYNC, when the data changed
      if (!p.last_sent || *p.last_sent != values) send_tpdo(p, values, now);
    } else if (++p.sync_count >= p.transmission_type) {
      p.sync_count = 0;
      send_tpdo(p, values, now);
    }
  }
}

void DriveNode::on_sdo(const pal::can::Frame& f) {
  using Kind = canopen::SdoMessage::Kind;
  if (nmt_ != canopen::NmtState::PreOperational && nmt_ != canopen::NmtState::Operational) {
    ++stats_.ignored;  // no SDO in stopped
    return;
  }
  auto m = canopen::decode_sdo_request(f);
  if (!m) return reject(m.error());
  ++stats_.sdo_requests;
  const canopen::NodeId n = config_.node_id;
  auto abort = [&](SdoAbort a) {
    ++stats_.sdo_aborts_sent;
    stats_.last_abort_code = canopen::code(a);
    send(canopen::encode_sdo_abort(cob::sdo_response(n), m->index, m->sub, canopen::code(a)));
  };
  switch (m->kind) {
    case Kind::DownloadRequest:
      if (auto a = od_.sdo_write(m->index, m->sub, m->value(), m->size)) return abort(*a);
      send(canopen::encode_sdo_download_ack(n, m->index, m->sub));
      return;
    case Kind::UploadRequest: {
      const SdoReadResult r = od_.sdo_read(m->index, m->sub);
      if (r.abort) return abort(*r.abort);
      send(canopen::encode_sdo_upload_data(n, m->index, m->sub, r.value, r.size));
      return;
    }
    case Kind::Abort: return;  // expedited transfers have no state to drop
    default: return abort(SdoAbort::CommandSpecifier);
  }
}

void DriveNode::on_rpdo(int i, const pal::can::Frame& f) {
  if (nmt_ != canopen::NmtState::Operational) {
    ++stats_.ignored;
    return;
  }
  Pdo& p = rpdo_[i];
  const int want = p.layout.bytes();
  if (!f.remote && f.dlc != want) {
    ++stats_.pdo_length_errors;
    set_error_flag(pdo_error_, true,
                   f.dlc < want ? canopen::emcy_code::kPdoLengthShort : canopen::emcy_code::kPdoLengthExceeded);
    return reject(fmt::format("RPDO{} 0x{:03X}: DLC {} but {} bytes are mapped", i + 1, f.id, f.dlc, want));
  }
  auto values = canopen::decode_pdo(f, p.layout);
  if (!values) return reject(values.error());
  set_error_flag(pdo_error_, false, 0);
  if (canopen::is_synchronous(p.transmission_type)) p.pending = *values;
  else apply_rpdo(p, *values);
}

void DriveNode::apply_rpdo(const Pdo& p, const std::vector<uint32_t>& values) {
  ++stats_.rpdos_applied;
  for (size_t k = 0; k < values.size(); ++k) {
    const auto& e = p.layout.entries[k];
    if (auto a = od_.local_write(e.index, e.sub, values[k]))
      stats_.last_rejection = fmt::format("RPDO value 0x{:X} for 0x{:04X}:{:02X} refused: {}", values[k], e.index, e.sub,
                                          canopen::sdo_abort_text(canopen::code(*a)));
  }
}

void DriveNode::on_heartbeat(const pal::can::Frame& f, Time now) {
  auto m = canopen::decode_heartbeat(f);
  if (!m) return reject(m.error());
  consumer_last_ = now;
  if (consumer_lost_) {
    consumer_lost_ = false;
    set_error_flag(heartbeat_error_, false, 0);
  }
}

// ---------------------------------------------------------------- frames out

void DriveNode::send(const pal::can::Frame& f) {
  if (send_) send_(f);
}

void DriveNode::reject(std::string why) {
  ++stats_.rejected;
  stats_.last_rejection = fmt::format("node {} ({}): {}", config_.node_id, config_.name, why);
}

std::vector<uint32_t> DriveNode::sample(const Pdo& p) const {
  std::vector<uint32_t> v;
  v.reserve(p.layout.entries.size());
  for (const auto& e : p.layout.entries) v.push_back(od_.get(e.index, e.sub));
  return v;
}

void DriveNode::send_tpdo(Pdo& p, const std::vector<uint32_t>& values, Time now) {
  send(canopen::encode_pdo(p.cob_id, p.layout, values));
  p.last_sent = values;
  p.last_sent_time = now;
  ++stats_.tpdos_sent;
}

uint8_t DriveNode::error_register() const {
  uint8_t r = 0;
  if (device_fault_) r |= canopen::error_register::kGeneric | error_class_bits(device_fault_);
  if (heartbeat_error_ || pdo_error_) r |= canopen::error_register::kGeneric | canopen::error_register::kCommunication;
  return r;
}

void DriveNode::emcy(uint16_t code) {
  od_.set(0x1001, 0, error_register());
  if (nmt_ != canopen::NmtState::PreOperational && nmt_ != canopen::NmtState::Operational) return;
  canopen::EmcyMessage m;
  m.node = config_.node_id;
  m.code = code;
  m.error_register = error_register();
  send(canopen::encode_emcy(m));
  ++stats_.emcys_sent;
}

void DriveNode::set_error_flag(bool& flag, bool on, uint16_t code) {
  if (on == flag) return;
  flag = on;
  emcy(on ? code : canopen::emcy_code::kNoError);
}

// ---------------------------------------------------------------- device control

void DriveNode::record(const std::vector<Transition>& ts) {
  if (!observer_) return;
  for (const auto& t : ts) observer_(t);
}

void DriveNode::on_controlword(uint16_t cw) {
  const bool cleared = hw_.read().fault == 0 && !(device_fault_ == canopen::emcy_code::kHeartbeatError && consumer_lost_);
  const auto qs = static_cast<int16_t>(od_.get_signed(kQuickStopOption, 0));
  const auto ts = control_.controlword(cw, qs, cleared);
  record(ts);
  for (const auto& t : ts) {
    if (t.number == 15) {
      device_fault_ = 0;
      od_.set(kErrorCode, 0, 0);
      emcy(canopen::emcy_code::kNoError);
    }
  }
  refresh_status();
}

void DriveNode::raise_fault(uint16_t code) {
  if (control_.state() == State::FaultReactionActive || control_.state() == State::Fault) return;
  device_fault_ = code;
  od_.set(kErrorCode, 0, code);
  record(control_.fault());
  emcy(code);
  if (od_.get_signed(kFaultReactionOption, 0) == fault_reaction_option::kDisableDrive) {
    profile_.reset();
    record(control_.stop_complete(0));
  }
  refresh_status();
}

void DriveNode::abort_connection(uint16_t cause) {
  if (control_.state() != State::OperationEnabled) return;
  const auto qs = static_cast<int16_t>(od_.get_signed(kQuickStopOption, 0));
  switch (od_.get_signed(kAbortConnection, 0)) {
    case abort_connection_option::kFault: raise_fault(cause); break;
    case abort_connection_option::kDisableVoltage: record(control_.command(Command::DisableVoltage, qs)); break;
    case abort_connection_option::kQuickStop: record(control_.command(Command::QuickStop, qs)); break;
    default: break;
  }
}

void DriveNode::read_hardware() {
  const HardwareState s = hw_.read();
  od_.set(kPositionActual, 0, static_cast<uint32_t>(static_cast<int64_t>(std::llround(rad_to_counts(s.position)))));
  od_.set(kVelocityActual, 0, static_cast<uint32_t>(static_cast<int32_t>(std::lround(rad_to_counts(s.velocity)))));
  if (s.fault && !device_fault_) raise_fault(s.fault);
}

void DriveNode::run_profile(double dt) {
  const double accel = od_.get(kProfileAcceleration, 0);
  const double decel = od_.get(kProfileDeceleration, 0);
  const double qs_decel = od_.get(kQuickStopDeceleration, 0);
  limit_active_ = false;
  switch (control_.state()) {
    case State::OperationEnabled: {
      const bool pv = od_.get_signed(kModes, 0) == kProfileVelocityMode;
      const bool halt = od_.get(kControlword, 0) & canopen::cia402::cw::kHaltBit;
      double target = (pv && !halt) ? od_.get_signed(kTargetVelocity, 0) : 0.0;
      const double vmax = od_.get(kMaxProfileVelocity, 0);
      if (std::abs(target) > vmax) {
        limit_active_ = true;
        target = std::copysign(vmax, target);
      }
      profile_.step(target, accel, decel, dt);
      break;
    }
    case State::QuickStopActive: {
      const auto opt = static_cast<int16_t>(od_.get_signed(kQuickStopOption, 0));
      const double d = (opt == quick_stop_option::kSlowDownRamp || opt == quick_stop_option::kSlowDownRampStay)
                           ? decel
                           : qs_decel;
      profile_.step(0.0, d, d, dt);
      if (profile_.demand() == 0.0) record(control_.stop_complete(opt));
      break;
    }
    case State::FaultReactionActive: {
      const auto opt = od_.get_signed(kFaultReactionOption, 0);
      const double d = opt == fault_reaction_option::kSlowDownRamp ? decel : qs_decel;
      if (opt == fault_reaction_option::kDisableDrive) profile_.reset();
      else profile_.step(0.0, d, d, dt);
      if (profile_.demand() == 0.0) record(control_.stop_complete(0));
      break;
    }
    default: profile_.reset(); break;
  }
  const State s = control_.state();
  const bool enabled = s == State::OperationEnabled || s == State::QuickStopActive || s == State::FaultReactionActive;
  hw_.write({counts_to_rad(profile_.demand()), enabled});
}

uint16_t DriveNode::statusword() const {
  const State s = control_.state();
  uint16_t w = canopen::cia402::statusword_state_bits(s) | sw::kRemote;
  if (s == State::ReadyToSwitchOn || s == State::SwitchedOn || s == State::OperationEnabled ||
      s == State::QuickStopActive)
    w |= sw::kVoltageEnabled;
  if (heartbeat_error_ || pdo_error_) w |= sw::kWarning;
  const double window = od_.get(kVelocityWindow, 0);
  const double actual = od_.get_signed(kVelocityActual, 0);
  if (s == State::OperationEnabled) {
    double target = od_.get_signed(kModes, 0) == kProfileVelocityMode ? od_.get_signed(kTargetVelocity, 0) : 0.0;
    const double vmax = od_.get(kMaxProfileVelocity, 0);
    target = std::clamp(target, -vmax, vmax);
    if (std::abs(actual - target) <= window) w |= sw::kTargetReached;
    if (limit_active_) w |= sw::kInternalLimit;
  }
  if (std::abs(actual) <= window) w |= sw::kSpeedZero;
  return w;
}

void DriveNode::refresh_status() {
  od_.set(kStatusword, 0, statusword());
  od_.set(kModesDisplay, 0, od_.get(kModes, 0));
  od_.set(kVelocityDemand, 0, static_cast<uint32_t>(static_cast<int32_t>(std::lround(profile_.demand()))));
  od_.set(0x1001, 0, error_register());
}

// ---------------------------------------------------------------- time

void DriveNode::update(Time now) {
  now_ = now;
  if (!powered_) return;
  double dt = last_update_ ? canopen::to_seconds(now - *last_update_) : 0.0;
  if (dt < 0) dt = 0;
  last_update_ = now;

  read_hardware();

  // Heartbeat consumer: the master is lost when its heartbeat is overdue.
  const uint32_t consumer = od_.get(0x1016, 1);
  const auto timeout = std::chrono::milliseconds(consumer & 0xFFFF);
  if (timeout.count() > 0 && consumer_last_ && !consumer_lost_ && now - *consumer_last_ > timeout) {
    consumer_lost_ = true;
    ++stats_.heartbeat_timeouts;
    set_error_flag(heartbeat_error_, true, canopen::emcy_code::kHeartbeatError);
    abort_connection(canopen::emcy_code::kHeartbeatError);
    const uint32_t behaviour = od_.get(0x1029, 1);
    if (nmt_ == canopen::NmtState::Operational && behaviour == 0) nmt_ = canopen::NmtState::PreOperational;
    if (behaviour == 2) nmt_ = canopen::NmtState::Stopped;
  }

  run_profile(dt);
  refresh_status();

  const auto period = std::chrono::milliseconds(od_.get(0x1017, 0));
  if (period.count() > 0 && now >= next_heartbeat_) {
    send(canopen::encode_heartbeat(config_.node_id, nmt_));
    next_heartbeat_ += period;
    if (next_heartbeat_ <= now) next_heartbeat_ = now + period;  // after a long gap, do not burst
  }

  if (nmt_ == canopen::NmtState::Operational) {
    for (int i = 0; i < 4; ++i) {
      Pdo& p = tpdo_[i];
      if (!p.valid || canopen::is_synchronous(p.transmission_type)) continue;
      const auto inhibit = Time{od_.get(comm_index(i, false), 3) * 100};  // multiples of 100 us
      const auto event = std::chrono::milliseconds(od_.get(comm_index(i, false), 5));
      std::vector<uint32_t> values = sample(p);
      const bool timer = event.count() > 0 && now >= p.next_event;
      const bool changed = !p.last_sent || *p.last_sent != values;
      if ((timer || changed) && (!p.last_sent || now - p.last_sent_time >= inhibit)) {
        send_tpdo(p, values, now);
        if (event.count() > 0) p.next_event = now + event;
      }
    }
  }
}

}  // namespace motor::drive
