#pragma once
// A network snapshot as the ABBA_STATE message, and the channel names of a robot.
#include <cstdint>
#include <string>

#include "cleaning/abba_state_t.hpp"
#include "robots/abba/core/snapshot.hpp"

namespace abba::lcm {

// "flo" -> "ABBA_STATE_FLO" / "ABBA_COMMAND_FLO".
std::string state_channel(const std::string& robot);
std::string command_channel(const std::string& robot);

cleaning::abba_state_t to_state_message(const Snapshot& s, const std::string& robot, int64_t utime);

}  // namespace abba::lcm
