#pragma once
// How long a frame occupies a classic CAN bus, for bus-load figures.
#include "pal/can/frame.hpp"

namespace pal::can {

// Bits on the wire from start of frame through the 3-bit intermission, with the stuff bits
// this frame's actual id, dlc, data and CRC-15 need (so 8 bytes of 0x00 cost more than 0x55).
// An error frame counts as error flag + delimiter + intermission (6 + 8 + 3 bits).
int bits_on_wire(const Frame& f);

// The CRC-15 (polynomial 0x4599) the frame carries; exposed for tests.
unsigned crc15(const Frame& f);

}  // namespace pal::can
