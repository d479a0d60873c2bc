#pragma once
// Plain configuration of the motor master, parsed apart from the runtime objects (the
// ros2_control way): the bus timing, the robot's geometry and its drive nodes.
#include <cstdint>
#include <string>
#include <vector>

#include "robots/motor/canopen/cob_id.hpp"

namespace YAML {
class Node;
}

namespace motor::master {

enum class Role { LeftWheel, RightWheel, Tool };
const char* role_name(Role r);

struct NodeSpec {
  canopen::NodeId id = 1;
  Role role = Role::LeftWheel;
  std::string name;
  double counts_per_rev = 4096.0;  // the drive's position unit per output revolution
  bool required = true;            // when not operational, the robot stops
};

struct MasterConfig {
  canopen::NodeId master_id = 127;      // heartbeat 0x77F, consumed by the drives
  uint32_t sync_period_us = 10000;      // 100 Hz control rate
  uint16_t heartbeat_ms = 100;          // the master's own heartbeat
  uint16_t drive_heartbeat_ms = 100;    // written to each drive's 0x1017
  double heartbeat_timeout_factor = 1.5; // consumer timeouts, both ways, as a multiple of the period
  uint32_t sdo_timeout_ms = 50;
  int sdo_retries = 2;
  uint32_t bootup_timeout_ms = 1000;    // resend reset communication after this
  uint32_t enable_timeout_ms = 500;     // CiA 402 walk to operation enabled
  uint32_t retry_delay_ms = 500;        // after a failed configuration
  uint32_t fault_reset_delay_ms = 500;  // a fault is shown this long before it is reset
  uint8_t rpdo_transmission_type = 255; // 255: drives apply targets at once; 1: at the next SYNC
  double wheel_radius = 0.05;           // m
  double wheel_base = 0.30;             // m, between the wheel contact points
  double odometry_variance_per_metre = 1e-4;  // m^2 of wheel travel error per m travelled
  double acceleration = 20.0;           // rad/s^2 at the wheel (0x6083)
  double deceleration = 20.0;           // rad/s^2 (0x6084)
  double quick_stop_deceleration = 80.0;  // rad/s^2 (0x6085)
  double max_wheel_velocity = 30.0;     // rad/s (0x607F); commands are clamped to it
  double max_tool_velocity = 200.0;     // rad/s
  std::vector<NodeSpec> nodes;

  const NodeSpec* node(Role r) const;
};

// The default bus of one robot ("flo": brush, "joh": vacuum) with nodes 1, 2, 3.
MasterConfig default_master_config(const std::string& robot);

// Parses a `motor_bus:` map; unknown keys and bad values throw std::invalid_argument naming
// `where` (a file name), the line and the key.
// Keys not given keep their values in `base` (a `nodes` list replaces base's nodes).
MasterConfig parse_master_config(const YAML::Node& node, const std::string& where, MasterConfig base = {});
MasterConfig load_master_config(const std::string& path);  // the file's `motor_bus` key
// Checks the cross-field rules (two wheels, unique ids, positive geometry).
void validate(const MasterConfig& c, const std::string& where);

}  // namespace motor::master
