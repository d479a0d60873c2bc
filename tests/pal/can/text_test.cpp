// candump's output format and cansend's input syntax (checked against can-utils 2020.11
// output; the vcan tests compare with the real candump byte for byte).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pal/can/text.hpp"

namespace pal::can {
namespace {

using ::testing::HasSubstr;

TEST(Candump, FormatsLikeCandump) {
  CandumpFormatter fmt("vcan0");
  EXPECT_EQ(fmt(parse_cansend("123#DEADBEEF")), "  vcan0  123   [4]  DE AD BE EF");
  EXPECT_EQ(fmt(parse_cansend("7FF#")), "  vcan0  7FF   [0] ");
  EXPECT_EQ(fmt(parse_cansend("001#R")), "  vcan0  001   [0]  remote request");
  EXPECT_EQ(fmt(parse_cansend("001#R5")), "  vcan0  001   [5]  remote request");
  EXPECT_EQ(fmt(parse_cansend("12345678#0011223344556677")), "  vcan0  12345678   [8]  00 11 22 33 44 55 66 77");
  EXPECT_EQ(fmt(parse_cansend("1FFFFFFF#R3")), "  vcan0  1FFFFFFF   [3]  remote request");
  // After an extended frame, candump indents standard ids to the same width.
  EXPECT_EQ(fmt(parse_cansend("123#1122334455667788")), "  vcan0       123   [8]  11 22 33 44 55 66 77 88");
}

TEST(Candump, AbsoluteTimestampsLikeCandumpDashTA) {
  CandumpFormatter fmt("vcan0");
  Frame f = parse_cansend("123#DEADBEEF");
  f.timestamp = 1797140116.312661;
  EXPECT_EQ(fmt.with_time(f), " (1797140116.312661)  vcan0  123   [4]  DE AD BE EF");
}

TEST(Cansend, ParsesEveryForm) {
  Frame f = parse_cansend("123#DEADBEEF");
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.dlc, 4);
  EXPECT_EQ(f.data[0], 0xDE);
  EXPECT_EQ(f.data[3], 0xEF);
  EXPECT_EQ(parse_cansend("5A1#11.2233.44556677.88"), parse_cansend("5A1#1122334455667788"));
  f = parse_cansend("1F334455#1122");
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x1F334455u);
  f = parse_cansend("00000123#R3");
  EXPECT_TRUE(f.extended && f.remote);
  EXPECT_EQ(f.dlc, 3);
  f = parse_cansend("123#r");
  EXPECT_TRUE(f.remote);
  EXPECT_EQ(f.dlc, 0);
  f = parse_cansend("5AA#");
  EXPECT_EQ(f.dlc, 0);
  f = parse_cansend("20000080#0000000000000000");
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, 0x80u);
  for (const char* t : {"123#DEADBEEF", "12345678#00", "123#R4", "7FF#", "20000080#0000000000000000"})
    EXPECT_EQ(to_cansend(parse_cansend(t)), t);
}

struct Bad {
  const char* text;
  const char* says;
};

class CansendError : public ::testing::TestWithParam<Bad> {};

TEST_P(CansendError, SaysWhatIsWrong) {
  try {
    parse_cansend(GetParam().text);
    FAIL() << "accepted " << GetParam().text;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(std::string("CAN frame '") + GetParam().text + "'"));
    EXPECT_THAT(e.what(), HasSubstr(GetParam().says));
  }
}

INSTANTIATE_TEST_SUITE_P(
    EachMalformedFrame, CansendError,
    ::testing::Values(Bad{"123DEADBEEF", "no '#'"}, Bad{"5#", "has 1 digits"}, Bad{"1234#", "has 4 digits"},
                      Bad{"12G#", "is not hex"}, Bad{"800#", "above 7FF"}, Bad{"40000000#", "above bit 29"},
                      Bad{"123##1", "CAN FD"}, Bad{"123#R9", "not one digit 0..8"}, Bad{"123#R12", "not one digit"},
                      Bad{"123#ABC", "odd number"}, Bad{"123#A.B", "odd number"}, Bad{"123#GG", "not hex"},
                      Bad{"123#112233445566778899", "more than 8 data bytes"},
                      Bad{"20000080#R", "cannot be a remote frame"}));

}  // namespace
}  // namespace pal::can
