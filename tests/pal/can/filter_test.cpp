// Software filters follow the kernel's CAN_RAW_FILTER rules, so udpmc filters like socketcan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "pal/can/filter.hpp"
#include "pal/can/text.hpp"

namespace pal::can {
namespace {

bool pass(const std::vector<std::string>& filters, const char* frame) {
  std::vector<Filter> fs;
  for (const auto& f : filters) fs.push_back(parse_filter(f));
  return accepts(fs, parse_cansend(frame));
}

TEST(CanFilter, ParsesCandumpSyntax) {
  EXPECT_EQ(parse_filter("123:7FF"), (Filter{0x123, 0x7FF, false}));
  EXPECT_EQ(parse_filter("123~7ff"), (Filter{0x123, 0x7FF, true}));
  EXPECT_EQ(parse_filter("00000123:1FFFFFFF"), (Filter{0x80000123, 0x1FFFFFFF, false}));  // 8 digits: extended
  EXPECT_EQ(parse_filter("0:0"), (Filter{0, 0, false}));
  EXPECT_EQ(to_string(parse_filter("123~7FF")), "123~7FF");
}

TEST(CanFilter, RejectsMalformedFiltersNamingThePart) {
  EXPECT_THROW(parse_filter("123"), std::invalid_argument);
  EXPECT_THROW(parse_filter(":7FF"), std::invalid_argument);
  EXPECT_THROW(parse_filter("123:"), std::invalid_argument);
  EXPECT_THROW(parse_filter("12G:7FF"), std::invalid_argument);
  EXPECT_THROW(parse_filter("123:123456789"), std::invalid_argument);
  try {
    parse_filter("xyz:7FF");
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("id 'xyz' is not a hex number"));
  }
}

TEST(CanFilter, EmptyListPassesEverything) {
  EXPECT_TRUE(pass({}, "123#00"));
  EXPECT_TRUE(pass({}, "12345678#R"));
}

TEST(CanFilter, IdAndMask) {
  EXPECT_TRUE(pass({"123:7FF"}, "123#00"));
  EXPECT_FALSE(pass({"123:7FF"}, "124#00"));
  EXPECT_TRUE(pass({"120:7F0"}, "12F#00"));
  EXPECT_FALSE(pass({"120:7F0"}, "130#00"));
  EXPECT_TRUE(pass({"100:700", "200:700"}, "2AB#"));  // filters are ORed
  EXPECT_FALSE(pass({"100:700", "200:700"}, "3AB#"));
}

TEST(CanFilter, WithoutTheEffBitInTheMaskStandardAndExtendedIdsBothMatch) {
  // As in the kernel and candump: 123:7FF also passes extended id 0x00000123.
  EXPECT_TRUE(pass({"123:7FF"}, "00000123#00"));
  EXPECT_FALSE(pass({"123:C00007FF"}, "00000123#00"));  // EFF|RTR in the mask: standard data frames only
  EXPECT_TRUE(pass({"123:C00007FF"}, "123#00"));
  EXPECT_FALSE(pass({"123:C00007FF"}, "123#R"));
  EXPECT_TRUE(pass({"00000123:9FFFFFFF"}, "00000123#00"));
  EXPECT_FALSE(pass({"00000123:9FFFFFFF"}, "123#00"));
}

TEST(CanFilter, InvertedFiltersPassWhatDoesNotMatch) {
  EXPECT_FALSE(pass({"123~7FF"}, "123#00"));
  EXPECT_TRUE(pass({"123~7FF"}, "124#00"));
}

TEST(CanFilter, ErrorFramesAreNotSubjectToIdFilters) {
  EXPECT_TRUE(pass({"123:7FF"}, "20000004#0000000000000000"));
}

}  // namespace
}  // namespace pal::can
