#pragma once
// Plain configuration of one drive node, parsed apart from the runtime objects.
#include <cstdint>
#include <string>
#include <vector>

#include "robots/motor/canopen/cob_id.hpp"

namespace motor::drive {

struct DriveConfig {
  canopen::NodeId node_id = 1;
  std::string name = "drive";
  double counts_per_rev = 4096.0;            // position unit: encoder increments per output revolution
  uint16_t heartbeat_ms = 100;               // 0x1017 after reset
  uint32_t max_profile_velocity = 400000;    // 0x607F, increments/s
  uint32_t profile_acceleration = 100000;    // 0x6083, increments/s^2
  uint32_t profile_deceleration = 100000;    // 0x6084
  uint32_t quick_stop_deceleration = 400000; // 0x6085
  uint16_t velocity_window = 20;             // 0x606D, increments/s, for "target reached"
  uint32_t vendor_id = 0;                    // 0x1018:01..04
  uint32_t product_code = 0x402;
  uint32_t revision = 1;
  uint32_t serial = 0;
};

// The three drives of one robot's bus: node 1 left wheel, 2 right wheel, 3 the tool
// (Flo's brush, Joh's vacuum fan). Throws std::invalid_argument for another robot name.
std::vector<DriveConfig> robot_drives(const std::string& robot);

}  // namespace motor::drive
