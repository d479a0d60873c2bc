// The udpmc backend over real sockets on lo. Each test uses its own port so concurrent test
// runs on one host do not hear each other.
#include <arpa/inet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <string>

#include "pal/can/bus.hpp"
#include "pal/can/text.hpp"
#include "pal/can/udpmc_codec.hpp"

namespace pal::can {
namespace {

using namespace std::chrono_literals;

std::string fresh_url() {
  static std::atomic<int> n{0};
  static const int base = 20000 + static_cast<int>(std::random_device{}() % 20000);
  return "udpmc:239.74.163.2:" + std::to_string(base + n++);
}

// Sends raw bytes to the bus's group the way any peer on lo would.
void inject(const std::string& url, const std::vector<uint8_t>& bytes) {
  const auto port = static_cast<uint16_t>(std::stoi(url.substr(url.rfind(':') + 1)));
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(s, 0);
  int ttl = 0;
  ::setsockopt(s, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  ip_mreqn via{};
  via.imr_ifindex = static_cast<int>(::if_nametoindex("lo"));
  ASSERT_EQ(::setsockopt(s, IPPROTO_IP, IP_MULTICAST_IF, &via, sizeof via), 0);
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(port);
  ::inet_pton(AF_INET, "239.74.163.2", &dst.sin_addr);
  ASSERT_EQ(::sendto(s, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&dst), sizeof dst),
            static_cast<ssize_t>(bytes.size()));
  ::close(s);
}

class Udpmc : public ::testing::Test {
 protected:
  void SetUp() override {
    set_notice_handler([](std::string_view) {});  // the host's routing notice is expected here
    url = fresh_url();
    a = open(url);
    b = open(url);
  }
  void TearDown() override { set_notice_handler(nullptr); }
  std::string url;
  std::unique_ptr<Bus> a, b;
};

TEST_F(Udpmc, FramesCrossBetweenBusesUnchanged) {
  const std::vector<std::string> frames = {"123#DEADBEEF", "000#", "7FF#0011223344556677", "12345678#AA",
                                           "1FFFFFFF#R8", "001#R0", "20000080#0000000000000000"};
  const double before = static_cast<double>(::time(nullptr)) - 1;
  for (const auto& t : frames) ASSERT_TRUE(a->send(parse_cansend(t)));
  for (const auto& t : frames) {
    auto f = b->receive(2s);
    ASSERT_TRUE(f) << "lost " << t;
    EXPECT_EQ(to_cansend(*f), t);
    EXPECT_GE(f->timestamp, before);  // the kernel's receive time
    EXPECT_LE(f->timestamp, before + 10);
  }
  EXPECT_EQ(a->stats().frames_out, frames.size());
  EXPECT_EQ(b->stats().frames_in, frames.size());
  EXPECT_EQ(b->stats().malformed, 0u);
}

TEST_F(Udpmc, ASenderDoesNotHearItselfLikeSocketcan) {
  ASSERT_TRUE(a->send(parse_cansend("123#01")));
  EXPECT_TRUE(b->receive(2s));
  EXPECT_FALSE(a->receive(200ms));
}

TEST_F(Udpmc, OtherPortsAndGroupsStayApart) {
  auto other = open(fresh_url());
  auto other_group = open("udpmc:239.74.163.3:" + url.substr(url.rfind(':') + 1));
  ASSERT_TRUE(other->send(parse_cansend("111#01")));
  ASSERT_TRUE(other_group->send(parse_cansend("222#02")));
  EXPECT_FALSE(b->receive(300ms));
}

TEST_F(Udpmc, SoftwareFiltersFollowKernelRules) {
  const std::vector<Filter> filters = {parse_filter("100:700"), parse_filter("00000042:1FFFFFFF")};
  b->set_filters(filters);
  for (const char* t : {"123#01", "223#02", "1FF#03", "00000042#04", "042#05", "00000043#06"})
    ASSERT_TRUE(a->send(parse_cansend(t)));
  std::vector<std::string> got;
  while (auto f = b->receive(300ms)) got.push_back(to_cansend(*f));
  // 042 (standard) passes 00000042:1FFFFFFF too: the mask leaves out the EFF bit, as in the kernel.
  EXPECT_THAT(got, ::testing::ElementsAre("123#01", "1FF#03", "00000042#04", "042#05"));
  EXPECT_EQ(b->stats().filtered, 2u);
  b->set_filters({});
  ASSERT_TRUE(a->send(parse_cansend("223#02")));
  EXPECT_TRUE(b->receive(2s));
}

TEST_F(Udpmc, MalformedDatagramsAreRejectedCountedAndSkipped) {
  inject(url, {0xc1});
  inject(url, {});
  inject(url, {0x81, 0xa3, 'd', 'l', 'c', 0x09});  // dlc 9 without data
  inject(url, std::vector<uint8_t>(5000, 0x90));  // longer than python-can's 4096-byte buffer
  ASSERT_TRUE(a->send(parse_cansend("321#CAFE")));
  auto f = b->receive(2s);
  ASSERT_TRUE(f);
  EXPECT_EQ(to_cansend(*f), "321#CAFE");
  EXPECT_EQ(b->stats().malformed, 4u);
  EXPECT_EQ(b->stats().frames_in, 1u);
}

TEST_F(Udpmc, ReceiveHonoursItsTimeout) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(b->receive(150ms));
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, 150ms);
  EXPECT_LT(waited, 1s);
  EXPECT_FALSE(b->receive(0ms));
}

TEST_F(Udpmc, TheFdIsPollable) {
  pollfd p{b->fd(), POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 0), 0);
  ASSERT_TRUE(a->send(parse_cansend("456#")));
  EXPECT_EQ(::poll(&p, 1, 2000), 1);
  EXPECT_TRUE(b->receive(0ms));
}

TEST_F(Udpmc, KernelQueueOverflowIsCountedAsDropped) {
  // 20k frames sent without reading overflow the receive buffer. The kernel stamps its drop
  // count on each datagram it queues, so the count arrives with the first one after the drops.
  uint64_t sent = 0;
  for (int i = 0; i < 20000; ++i) sent += a->send(parse_cansend("100#0102030405060708"), 0ms) ? 1 : 0;
  uint64_t got = 0;
  while (b->receive(100ms)) ++got;
  ASSERT_TRUE(a->send(parse_cansend("101#")));
  ++sent;
  ASSERT_TRUE(b->receive(2s));
  ++got;
  const Stats s = b->stats();
  EXPECT_GT(s.dropped, 0u);
  EXPECT_EQ(got + s.dropped, sent);
}

TEST(UdpmcOpen, NamesTheUrlInErrors) {
  try {
    open("udpmc:127.0.0.1");
    FAIL();
  } catch (const UrlError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not a multicast address"));
  }
}

TEST(UdpmcOpen, BusReportsItsCanonicalUrlAndName) {
  set_notice_handler([](std::string_view) {});
  auto bus = open("udpmc");
  EXPECT_EQ(bus->url(), "udpmc:239.74.163.2:43113");
  EXPECT_EQ(bus->name(), "udpmc");
  set_notice_handler(nullptr);
}

}  // namespace
}  // namespace pal::can
