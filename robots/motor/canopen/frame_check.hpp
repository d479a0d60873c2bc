#pragma once
// Shared shape checks for received frames: one place that words the rejection messages.
#include <optional>
#include <string>

#include "pal/can/frame.hpp"

namespace canopen {

// Returns a message when `f` is not a standard data frame with a DLC in [min_dlc, max_dlc].
std::optional<std::string> check_shape(const pal::can::Frame& f, const char* what, int min_dlc, int max_dlc);

}  // namespace canopen
