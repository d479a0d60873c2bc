// The SocketCAN backend on a real kernel CAN stack: run by scripts/vcan-run (vcan0, vcan1 up).
// Kernel filters, timestamps, the pollable fd, interface checks and auto's choice.
#include <net/if.h>
#include <poll.h>
#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>

#include "pal/can/bus.hpp"
#include "pal/can/text.hpp"

namespace pal::can {
namespace {

using namespace std::chrono_literals;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> drain(Bus& bus, std::chrono::milliseconds quiet = 300ms) {
  std::vector<std::string> got;
  while (auto f = bus.receive(quiet)) got.push_back(to_cansend(*f));
  return got;
}

std::string open_error(const std::string& url) {
  try {
    open(url);
  } catch (const BusError& e) {
    return e.what();
  }
  return "(opened)";
}

class Vcan : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream type("/sys/class/net/vcan0/type");
    int t = 0;
    type >> t;
    ASSERT_EQ(t, 280) << "vcan0 is not a CAN device here: run this test under scripts/vcan-run";
    tx = open("socketcan:vcan0");
    rx = open("socketcan:vcan0");
  }
  std::unique_ptr<Bus> tx, rx;
};

TEST_F(Vcan, FramesArriveUnchangedWithKernelTimestamps) {
  const std::vector<std::string> frames = {"123#DEADBEEF", "000#", "7FF#0011223344556677", "12345678#AA",
                                           "1FFFFFFF#R8", "001#R0", "00000001#"};
  const double now = static_cast<double>(std::time(nullptr));
  for (const auto& t : frames) ASSERT_TRUE(tx->send(parse_cansend(t)));
  for (const auto& t : frames) {
    auto f = rx->receive(2s);
    ASSERT_TRUE(f) << "lost " << t;
    EXPECT_EQ(to_cansend(*f), t);
    EXPECT_NEAR(f->timestamp, now, 5.0);
  }
  EXPECT_EQ(rx->stats().frames_in, frames.size());
  EXPECT_EQ(tx->stats().frames_out, frames.size());
  EXPECT_FALSE(tx->receive(100ms)) << "a raw socket does not receive its own frames by default";
}

TEST_F(Vcan, KernelFiltersDropFramesBeforeUserSpace) {
  rx->set_filters(std::vector<Filter>{parse_filter("100:700"), parse_filter("00000042:1FFFFFFF")});
  for (const char* t : {"123#01", "223#02", "1FF#03", "00000042#04", "042#05", "00000043#06"})
    ASSERT_TRUE(tx->send(parse_cansend(t)));
  // 042 passes 00000042:1FFFFFFF too, since that mask leaves out the EFF bit.
  EXPECT_THAT(drain(*rx), ElementsAre("123#01", "1FF#03", "00000042#04", "042#05"));
  EXPECT_EQ(rx->stats().filtered, 0u) << "the kernel filtered, not us";
  EXPECT_EQ(rx->stats().frames_in, 4u);
}

TEST_F(Vcan, KernelFiltersMatchTheSoftwareFiltersRules) {
  // Same filters and frames as the udpmc software filters: the two backends must agree.
  const std::vector<std::string> filter_sets[] = {{"123:7FF"}, {"123:C00007FF"}, {"00000123:9FFFFFFF"}, {"123~7FF"},
                                                  {"120:7F0", "300:700"}};
  const std::vector<std::string> frames = {"123#00", "00000123#00", "123#R0", "124#00", "12F#", "3AB#", "00000124#"};
  for (const auto& set : filter_sets) {
    std::vector<Filter> fs;
    for (const auto& s : set) fs.push_back(parse_filter(s));
    rx->set_filters(fs);
    std::vector<std::string> expected;
    for (const auto& t : frames) {
      if (accepts(fs, parse_cansend(t))) expected.push_back(t);
      ASSERT_TRUE(tx->send(parse_cansend(t)));
    }
    EXPECT_EQ(drain(*rx, 200ms), expected) << "filters " << ::testing::PrintToString(set);
  }
}

TEST_F(Vcan, EmptyFilterListReceivesEverythingAgain) {
  rx->set_filters(std::vector<Filter>{parse_filter("7FF:7FF")});
  ASSERT_TRUE(tx->send(parse_cansend("123#01")));
  EXPECT_TRUE(drain(*rx, 200ms).empty());
  rx->set_filters({});
  ASSERT_TRUE(tx->send(parse_cansend("123#01")));
  EXPECT_THAT(drain(*rx, 200ms), ElementsAre("123#01"));
}

TEST_F(Vcan, TheFdIsPollableAndNonBlocking) {
  pollfd p{rx->fd(), POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 0), 0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(rx->receive(0ms));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 50ms);
  ASSERT_TRUE(tx->send(parse_cansend("456#")));
  EXPECT_EQ(::poll(&p, 1, 2000), 1);
  EXPECT_TRUE(rx->receive(0ms));
}

TEST_F(Vcan, InterfacesAreSeparateBuses) {
  auto other = open("socketcan:vcan1");
  ASSERT_TRUE(other->send(parse_cansend("111#11")));
  EXPECT_FALSE(rx->receive(200ms));
  EXPECT_EQ(other->name(), "vcan1");
  EXPECT_EQ(other->url(), "socketcan:vcan1");
}

TEST(VcanOpen, AutoChoosesSocketcanWhenTheInterfaceExists) {
  std::vector<std::string> notices;
  set_notice_handler([&](std::string_view n) { notices.emplace_back(n); });
  auto bus = open("auto:vcan0");
  auto fallback = open("auto:vcan7");
  set_notice_handler(nullptr);
  EXPECT_EQ(bus->url(), "socketcan:vcan0");
  EXPECT_EQ(fallback->url(), "udpmc:239.74.163.2:43113");
  ASSERT_EQ(notices.size(), 1u) << "only the fallback notices, the namespace routes multicast to lo";
  EXPECT_THAT(notices[0], HasSubstr("no CAN interface 'vcan7'"));
}

TEST(VcanOpen, AMissingInterfaceIsNamed) {
  EXPECT_THAT(open_error("socketcan:vcan7"), HasSubstr("socketcan:vcan7: there is no network interface 'vcan7'"));
}

TEST(VcanOpen, ANonCanInterfaceIsRefused) {
  EXPECT_THAT(open_error("socketcan:lo"), HasSubstr("'lo' is not a CAN interface (link type 772, CAN is 280)"));
}

TEST(VcanOpen, ADownInterfaceIsReported) {
  ASSERT_EQ(std::system("ip link set down vcan1"), 0);
  const std::string e = open_error("socketcan:vcan1");
  ASSERT_EQ(std::system("ip link set up vcan1"), 0);
  EXPECT_THAT(e, HasSubstr("interface 'vcan1' is down (ip link set up vcan1)"));
}

}  // namespace
}  // namespace pal::can
