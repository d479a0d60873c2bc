#include "robots/motor/canopen/frame_check.hpp"

#include <fmt/format.h>

namespace canopen {

std::optional<std::string> check_shape(const pal::can::Frame& f, const char* what, int min_dlc, int max_dlc) {
  if (f.error) return fmt::format("{}: frame 0x{:X} is an error frame", what, f.id);
  if (f.extended) return fmt::format("{}: frame 0x{:X} has a 29-bit identifier, CANopen uses 11-bit", what, f.id);
  if (f.remote) return fmt::format("{}: frame 0x{:03X} is a remote (RTR) frame", what, f.id);
  if (f.dlc < min_dlc || f.dlc > max_dlc) {
    if (min_dlc == max_dlc)
      return fmt::format("{}: frame 0x{:03X} has DLC {}, expected {}", what, f.id, f.dlc, min_dlc);
    return fmt::format("{}: frame 0x{:03X} has DLC {}, expected {}..{}", what, f.id, f.dlc, min_dlc, max_dlc);
  }
  return std::nullopt;
}

}  // namespace canopen
