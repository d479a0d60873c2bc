#include "robots/motor/drive/drive_config.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace motor::drive {

std::vector<DriveConfig> robot_drives(const std::string& robot) {
  if (robot != "flo" && robot != "joh")
    throw std::invalid_argument(fmt::format("robot '{}' is not one of flo, joh", robot));
  DriveConfig left;
  left.node_id = 1;
  left.name = "left wheel";
  left.serial = robot == "flo" ? 0x0F1001 : 0x0A1001;
  DriveConfig right = left;
  right.node_id = 2;
  right.name = "right wheel";
  right.serial += 1;
  DriveConfig tool = left;
  tool.node_id = 3;
  tool.name = robot == "flo" ? "brush" : "vacuum";
  tool.serial += 2;
  tool.product_code = robot == "flo" ? 0x4021 : 0x4022;
  tool.max_profile_velocity = robot == "flo" ? 200000 : 600000;  // a fan spins faster than a brush
  return {left, right, tool};
}

}  // namespace motor::drive
