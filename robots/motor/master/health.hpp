#pragma once
// What the master tells the robot about its drives: per node, where bring-up stands, the
// CiA 402 state, the last EMCY and why it is not usable; for the robot, whether it may move.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "robots/motor/canopen/cia402.hpp"
#include "robots/motor/canopen/nmt.hpp"
#include "robots/motor/canopen/time.hpp"
#include "robots/motor/master/master_config.hpp"

namespace motor::master {

enum class Phase {
  WaitBootUp,   // reset communication sent, waiting for the boot-up message
  Configuring,  // SDO writes of heartbeat, mode and PDO mappings
  Enabling,     // NMT started, walking CiA 402 to operation enabled
  Operational,  // operation enabled: follows targets
  Faulted,      // the drive reports a fault; reset after fault_reset_delay
  Lost,         // no heartbeat within the consumer time
  Failed,       // configuration failed; retried after retry_delay
};
const char* phase_name(Phase p);

struct DriveHealth {
  canopen::NodeId node = 0;
  std::string name;
  Role role = Role::LeftWheel;
  bool required = true;
  Phase phase = Phase::WaitBootUp;
  canopen::cia402::State state = canopen::cia402::State::Unknown;
  uint16_t statusword = 0;
  std::optional<canopen::NmtState> nmt;  // from the last heartbeat
  canopen::Time last_heartbeat{0};
  bool emcy_active = false;
  uint16_t last_emcy_code = 0;
  uint8_t error_register = 0;
  uint32_t bringups = 0;  // times it reached operation enabled after a bring-up
  uint32_t losses = 0;    // heartbeat losses
  std::string reason;     // why it is not operational, empty when it is
  bool ok() const { return phase == Phase::Operational && !emcy_active; }
};

struct MasterHealth {
  bool ready = false;    // every required node operational: the robot may move
  bool stopped = true;   // targets forced to zero
  std::string reason;    // the first reason a required node gives
  std::vector<DriveHealth> drives;
  uint64_t frames_in = 0;
  uint64_t unknown_cob = 0;  // identifiers of no configured node or service
  uint64_t malformed = 0;    // known identifiers with a wrong DLC, RTR, bad content
  uint64_t syncs_sent = 0;
  uint64_t emcys = 0;
  uint64_t sdo_timeouts = 0;
  std::string last_malformed;
};

}  // namespace motor::master
