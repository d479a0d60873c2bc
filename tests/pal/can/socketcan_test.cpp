// The socketcan backend where the test runs (the host: usually without CAN). On a kernel
// without AF_CAN the error must say so and name the alternatives; with CAN, a missing
// interface must be reported as such. The vcan tests cover a working bus.
#include <sys/socket.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <string>

#include "pal/can/bus.hpp"
#include "pal/can/socketcan_bus.hpp"

#ifndef AF_CAN
#define AF_CAN 29
#endif

namespace pal::can {
namespace {

using ::testing::HasSubstr;

bool kernel_lacks_can() {
  const int s = ::socket(AF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (s >= 0) {
    ::close(s);
    return false;
  }
  return errno == EAFNOSUPPORT;
}

std::string open_error(const std::string& url) {
  try {
    open(url);
  } catch (const BusError& e) {
    return e.what();
  }
  return "(opened)";
}

TEST(SocketCan, WithoutKernelCanTheErrorSaysSoAndNamesAlternatives) {
  if (!kernel_lacks_can()) GTEST_SKIP() << "this kernel has AF_CAN; the vcan tests cover it";
  const std::string e = open_error("socketcan:vcan0");
  EXPECT_THAT(e, HasSubstr("socketcan:vcan0: this kernel has no CAN support"));
  EXPECT_THAT(e, HasSubstr("Address family not supported"));
  EXPECT_THAT(e, HasSubstr("udpmc:"));
  EXPECT_THAT(e, HasSubstr("scripts/vcan-run"));
  EXPECT_FALSE(SocketCanBus::kernel_has_can());
}

TEST(SocketCan, WithoutKernelCanAutoFallsBackToUdpmcWithANotice) {
  if (!kernel_lacks_can()) GTEST_SKIP() << "this kernel has AF_CAN";
  std::vector<std::string> notices;
  set_notice_handler([&](std::string_view n) { notices.emplace_back(n); });
  auto bus = open("auto:vcan0");
  set_notice_handler(nullptr);
  EXPECT_EQ(bus->url(), "udpmc:239.74.163.2:43113");
  ASSERT_FALSE(notices.empty());
  EXPECT_THAT(notices.front(), HasSubstr("auto: no CAN interface 'vcan0' here, using udpmc:239.74.163.2:43113"));
}

TEST(SocketCan, AMissingInterfaceIsNamed) {
  if (kernel_lacks_can()) GTEST_SKIP() << "no AF_CAN here; the vcan tests cover this";
  const std::string e = open_error("socketcan:nosuchcan7");
  EXPECT_THAT(e, HasSubstr("there is no network interface 'nosuchcan7'"));
  EXPECT_THAT(e, HasSubstr("ip link add dev nosuchcan7 type vcan"));
}

}  // namespace
}  // namespace pal::can
