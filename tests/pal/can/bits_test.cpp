// Bits per frame for bus load: checked against an independent bit-by-bit stuffing encoder.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "pal/can/bits.hpp"
#include "pal/can/text.hpp"

namespace pal::can {
namespace {

// The frame as a '0'/'1' string, SOF through CRC, built separately from bits.cpp.
std::string unstuffed(const Frame& f) {
  auto bin = [](uint32_t v, int w) {
    std::string s;
    for (int i = w - 1; i >= 0; --i) s += ((v >> i) & 1U) ? '1' : '0';
    return s;
  };
  std::string s = "0";
  if (f.extended) s += bin(f.id >> 18, 11) + "11" + bin(f.id & 0x3FFFF, 18) + (f.remote ? "1" : "0") + "00";
  else s += bin(f.id, 11) + (f.remote ? "1" : "0") + "00";
  s += bin(f.dlc, 4);
  if (!f.remote)
    for (int i = 0; i < f.dlc; ++i) s += bin(f.data[static_cast<size_t>(i)], 8);
  return s + bin(crc15(f), 15);
}

// Inserts a complement after every five equal bits, as a transmitter does.
std::string stuff(const std::string& in) {
  std::string out;
  int run = 0;
  char last = 'x';
  for (char c : in) {
    out += c;
    run = c == last ? run + 1 : 1;
    last = c;
    if (run == 5) {
      const char s = c == '0' ? '1' : '0';
      out += s;
      last = s;
      run = 1;
    }
  }
  return out;
}

// CRC-15 register over a bit string; a frame's bits followed by its CRC leave zero.
unsigned crc_over(const std::string& bits) {
  unsigned crc = 0;
  for (char c : bits) {
    const bool next = (c == '1') != (((crc >> 14) & 1U) != 0);
    crc = (crc << 1) & 0x7FFF;
    if (next) crc ^= 0x4599;
  }
  return crc;
}

TEST(CanBits, CrcLeavesAZeroRemainder) {
  for (const char* t : {"123#DEADBEEF", "000#", "7FF#FFFFFFFFFFFFFFFF", "12345678#0011223344556677", "1FFFFFFF#R3"}) {
    EXPECT_EQ(crc_over(unstuffed(parse_cansend(t))), 0u) << t;
  }
  EXPECT_EQ(crc15(parse_cansend("000#")), 0u);  // all-zero bits leave the register at zero
  EXPECT_NE(crc15(parse_cansend("001#")), 0u);
}

TEST(CanBits, MatchesAnIndependentStuffingEncoder) {
  std::mt19937 rng(7);
  for (int k = 0; k < 2000; ++k) {
    Frame f;
    f.extended = rng() & 1;
    f.remote = (rng() % 8) == 0;
    f.id = static_cast<uint32_t>(rng()) & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    f.dlc = static_cast<uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<uint8_t>((rng() % 4 == 0) ? 0 : rng());  // zeros stuff a lot
    const std::string stuffed = stuff(unstuffed(f));
    EXPECT_EQ(stuffed.find("000000"), std::string::npos);
    EXPECT_EQ(stuffed.find("111111"), std::string::npos);
    EXPECT_EQ(bits_on_wire(f), static_cast<int>(stuffed.size()) + 13) << to_cansend(f);
  }
}

TEST(CanBits, KnownBounds) {
  // Unstuffed sizes: 47 + 8n bits (standard), 67 + 8n (extended), with the 3-bit intermission.
  const Frame alternating = parse_cansend("555#5555555555555555");
  EXPECT_GE(bits_on_wire(alternating), 47 + 64);
  const Frame zeros = parse_cansend("000#0000000000000000");
  EXPECT_GT(bits_on_wire(zeros), bits_on_wire(alternating));
  EXPECT_LE(bits_on_wire(zeros), 47 + 64 + (34 + 64 - 1) / 4);  // the stuffing worst case
  EXPECT_EQ(bits_on_wire(parse_cansend("20000004#0000000000000000")), 17);
}

}  // namespace
}  // namespace pal::can
