#pragma once
// The predefined connection set of CiA 301: which service a COB-ID belongs to, for node n.
#include <cstdint>
#include <string>

namespace canopen {

using NodeId = uint8_t;  // 1..127
constexpr NodeId kMaxNodeId = 127;
constexpr bool valid_node_id(unsigned n) { return n >= 1 && n <= kMaxNodeId; }

namespace cob {
constexpr uint32_t kNmt = 0x000;
constexpr uint32_t kSync = 0x080;
constexpr uint32_t kEmcyBase = 0x080;
constexpr uint32_t kTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};
constexpr uint32_t kRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};
constexpr uint32_t kSdoResponseBase = 0x580;  // server -> client
constexpr uint32_t kSdoRequestBase = 0x600;   // client -> server
constexpr uint32_t kHeartbeatBase = 0x700;

constexpr uint32_t emcy(NodeId n) { return kEmcyBase + n; }
constexpr uint32_t tpdo(int pdo, NodeId n) { return kTpdoBase[pdo] + n; }  // pdo 0..3
constexpr uint32_t rpdo(int pdo, NodeId n) { return kRpdoBase[pdo] + n; }
constexpr uint32_t sdo_request(NodeId n) { return kSdoRequestBase + n; }
constexpr uint32_t sdo_response(NodeId n) { return kSdoResponseBase + n; }
constexpr uint32_t heartbeat(NodeId n) { return kHeartbeatBase + n; }
}  // namespace cob

enum class Service { Nmt, Sync, Emcy, Tpdo, Rpdo, SdoResponse, SdoRequest, Heartbeat, Unknown };

struct CobInfo {
  Service service = Service::Unknown;
  NodeId node = 0;  // 0 for NMT and SYNC
  int pdo = -1;     // 0..3 for Tpdo/Rpdo
};

// Classifies an 11-bit identifier by the predefined connection set.
CobInfo classify(uint32_t id);
const char* service_name(Service s);
std::string describe(uint32_t id);  // e.g. "0x181 (TPDO1 of node 1)"

}  // namespace canopen
