#include "robots/motor/canopen/cob_id.hpp"

#include <fmt/format.h>

namespace canopen {

CobInfo classify(uint32_t id) {
  if (id == cob::kNmt) return {Service::Nmt, 0, -1};
  if (id == cob::kSync) return {Service::Sync, 0, -1};
  if (id > 0x7FF) return {};
  const uint32_t fn = id & 0x780;
  const auto node = static_cast<NodeId>(id & 0x7F);
  if (node == 0) return {};
  switch (fn) {
    case 0x080: return {Service::Emcy, node, -1};
    case 0x180: return {Service::Tpdo, node, 0};
    case 0x280: return {Service::Tpdo, node, 1};
    case 0x380: return {Service::Tpdo, node, 2};
    case 0x480: return {Service::Tpdo, node, 3};
    case 0x200: return {Service::Rpdo, node, 0};
    case 0x300: return {Service::Rpdo, node, 1};
    case 0x400: return {Service::Rpdo, node, 2};
    case 0x500: return {Service::Rpdo, node, 3};
    case 0x580: return {Service::SdoResponse, node, -1};
    case 0x600: return {Service::SdoRequest, node, -1};
    case 0x700: return {Service::Heartbeat, node, -1};
    default: return {};
  }
}

const char* service_name(Service s) {
  switch (s) {
    case Service::Nmt: return "NMT";
    case Service::Sync: return "SYNC";
    case Service::Emcy: return "EMCY";
    case Service::Tpdo: return "TPDO";
    case Service::Rpdo: return "RPDO";
    case Service::SdoResponse: return "SDO response";
    case Service::SdoRequest: return "SDO request";
    case Service::Heartbeat: return "heartbeat";
    case Service::Unknown: break;
  }
  return "unknown";
}

std::string describe(uint32_t id) {
  const CobInfo c = classify(id);
  switch (c.service) {
    case Service::Nmt:
    case Service::Sync: return fmt::format("0x{:03X} ({})", id, service_name(c.service));
    case Service::Tpdo:
    case Service::Rpdo:
      return fmt::format("0x{:03X} ({}{} of node {})", id, service_name(c.service), c.pdo + 1, c.node);
    case Service::Unknown: return fmt::format("0x{:03X} (not in the predefined connection set)", id);
    default: return fmt::format("0x{:03X} ({} of node {})", id, service_name(c.service), c.node);
  }
}

}  // namespace canopen
