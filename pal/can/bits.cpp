#include "pal/can/bits.hpp"

#include <cstddef>
#include <vector>

namespace pal::can {
namespace {

void push(std::vector<bool>& bits, uint32_t value, int width) {
  for (int i = width - 1; i >= 0; --i) bits.push_back(((value >> i) & 1U) != 0);
}

// SOF through the data field: the bits the CRC covers.
std::vector<bool> crc_covered_bits(const Frame& f) {
  std::vector<bool> b;
  b.reserve(100);
  const int dlc = f.dlc > 8 ? 8 : f.dlc;
  const int bytes = f.remote ? 0 : dlc;
  b.push_back(false);  // SOF, dominant
  if (f.extended) {
    push(b, (f.id >> 18) & 0x7FF, 11);  // base id
    b.push_back(true);                  // SRR, recessive
    b.push_back(true);                  // IDE, recessive
    push(b, f.id & 0x3FFFF, 18);        // id extension
    b.push_back(f.remote);              // RTR
    b.push_back(false);                 // r1
    b.push_back(false);                 // r0
  } else {
    push(b, f.id & 0x7FF, 11);
    b.push_back(f.remote);  // RTR
    b.push_back(false);     // IDE, dominant
    b.push_back(false);     // r0
  }
  push(b, static_cast<uint32_t>(dlc), 4);
  for (int i = 0; i < bytes; ++i) push(b, f.data[static_cast<size_t>(i)], 8);
  return b;
}

unsigned crc15_of(const std::vector<bool>& bits) {
  unsigned crc = 0;
  for (bool bit : bits) {
    const bool next = bit != (((crc >> 14) & 1U) != 0);
    crc = (crc << 1) & 0x7FFF;
    if (next) crc ^= 0x4599;
  }
  return crc;
}

}  // namespace

unsigned crc15(const Frame& f) { return crc15_of(crc_covered_bits(f)); }

int bits_on_wire(const Frame& f) {
  if (f.error) return 6 + 8 + 3;
  std::vector<bool> bits = crc_covered_bits(f);
  push(bits, crc15_of(bits), 15);
  // Bit stuffing: after five equal bits the transmitter inserts one of the opposite value,
  // which itself starts the next run.
  int stuffed = 0, run = 0;
  bool last = !bits.front();
  for (bool bit : bits) {
    if (bit == last) ++run;
    else { last = bit; run = 1; }
    if (run == 5) {
      ++stuffed;
      last = !bit;
      run = 1;
    }
  }
  // CRC delimiter, ACK slot, ACK delimiter, 7-bit EOF, 3-bit intermission: not stuffed.
  return static_cast<int>(bits.size()) + stuffed + 1 + 1 + 1 + 7 + 3;
}

}  // namespace pal::can
