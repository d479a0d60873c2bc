#pragma once
// Writes a drive's object dictionary as a CiA 306 EDS file, so that other tools (python
// canopen, CANopen configurators) see exactly the objects this drive implements.
#include <string>

#include "robots/motor/drive/drive_config.hpp"
#include "robots/motor/drive/object_dictionary.hpp"

namespace motor::drive {

std::string to_eds(const ObjectDictionary& od, const DriveConfig& config);

}  // namespace motor::drive
