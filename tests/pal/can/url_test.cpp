// The CAN URL parser: every accepted form, and a clear error for each malformed one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pal/can/url.hpp"

namespace pal::can {
namespace {

using ::testing::HasSubstr;

TEST(CanUrl, SocketcanNamesTheInterface) {
  const Url u = parse_url("socketcan:vcan0");
  EXPECT_EQ(u.kind, Url::Kind::socketcan);
  EXPECT_EQ(u.iface, "vcan0");
  EXPECT_EQ(to_string(u), "socketcan:vcan0");
}

TEST(CanUrl, UdpmcDefaultsToPythonCansGroupAndPort) {
  for (const char* text : {"udpmc", "udpmc:239.74.163.2", "udpmc:239.74.163.2:43113"}) {
    const Url u = parse_url(text);
    EXPECT_EQ(u.kind, Url::Kind::udpmc) << text;
    EXPECT_EQ(u.group, "239.74.163.2") << text;
    EXPECT_EQ(u.port, 43113) << text;
    EXPECT_EQ(to_string(u), "udpmc:239.74.163.2:43113") << text;
  }
}

TEST(CanUrl, UdpmcTakesAnyIpv4GroupAndPort) {
  const Url u = parse_url("udpmc:224.0.0.251:1");
  EXPECT_EQ(u.group, "224.0.0.251");
  EXPECT_EQ(u.port, 1);
  EXPECT_EQ(parse_url("udpmc:239.255.255.255:65535").port, 65535);
}

TEST(CanUrl, AutoDefaultsToVcan0) {
  EXPECT_EQ(parse_url("auto").iface, "vcan0");
  EXPECT_EQ(parse_url("auto").kind, Url::Kind::automatic);
  EXPECT_EQ(parse_url("auto:can1").iface, "can1");
}

TEST(CanUrl, AutoCanNameItsUdpmcFallback) {
  const Url u = parse_url("auto:vcan1:239.74.163.2:43114");
  EXPECT_EQ(u.kind, Url::Kind::automatic);
  EXPECT_EQ(u.iface, "vcan1");
  EXPECT_EQ(u.group, "239.74.163.2");
  EXPECT_EQ(u.port, 43114);
  EXPECT_EQ(to_string(u), "auto:vcan1:239.74.163.2:43114");
  EXPECT_EQ(to_string(parse_url("auto:vcan0")), "auto:vcan0");
}

struct BadUrl {
  const char* text;
  const char* says;
};

class CanUrlError : public ::testing::TestWithParam<BadUrl> {};

TEST_P(CanUrlError, QuotesTheUrlAndSaysWhatIsWrong) {
  const BadUrl& bad = GetParam();
  try {
    parse_url(bad.text);
    FAIL() << "accepted '" << bad.text << "'";
  } catch (const UrlError& e) {
    EXPECT_THAT(e.what(), HasSubstr(std::string("CAN URL '") + bad.text + "'"));
    EXPECT_THAT(e.what(), HasSubstr(bad.says));
    EXPECT_THAT(e.what(), HasSubstr("valid forms: socketcan:IFACE, udpmc"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    EachMalformedForm, CanUrlError,
    ::testing::Values(BadUrl{"", "the URL is empty"},
                      BadUrl{"can0", "unknown bus type 'can0'"},
                      BadUrl{"slcan:/dev/ttyUSB0", "unknown bus type 'slcan'"},
                      BadUrl{"socketcan", "socketcan needs an interface"},
                      BadUrl{"socketcan:", "the interface name is empty"},
                      BadUrl{"socketcan:averyveryverylongname", "longer than 15 characters"},
                      BadUrl{"socketcan:vcan 0", "contains 'whitespace'"},
                      BadUrl{"socketcan:a/b", "contains '/'"},
                      BadUrl{"socketcan:vcan0:1", "contains ':'"},
                      BadUrl{"auto:", "the interface name is empty"},
                      BadUrl{"auto:vcan0:239.74.163.2", "fallback needs GROUP:PORT"},
                      BadUrl{"auto:vcan0:10.0.0.1:43113", "is not a multicast address"},
                      BadUrl{"auto:vcan0:239.74.163.2:1:2", "too many ':' fields"},
                      BadUrl{"udpmc:", "the multicast group is empty"},
                      BadUrl{"udpmc::43113", "the multicast group is empty"},
                      BadUrl{"udpmc:239.74.163", "is not an IPv4 address"},
                      BadUrl{"udpmc:localhost", "is not an IPv4 address"},
                      BadUrl{"udpmc:127.0.0.1", "is not a multicast address"},
                      BadUrl{"udpmc:240.0.0.1", "is not a multicast address"},
                      BadUrl{"udpmc:ff15::1", "IPv6 groups are not supported"},
                      BadUrl{"udpmc:[ff15::1]:43113", "IPv6 groups are not supported"},
                      BadUrl{"udpmc:239.74.163.2:", "the port is empty"},
                      BadUrl{"udpmc:239.74.163.2:http", "is not a decimal number"},
                      BadUrl{"udpmc:239.74.163.2:-1", "is not a decimal number"},
                      BadUrl{"udpmc:239.74.163.2:0", "outside 1..65535"},
                      BadUrl{"udpmc:239.74.163.2:65536", "outside 1..65535"},
                      BadUrl{"udpmc:239.74.163.2:123456", "is not a number from 1 to 65535"},
                      BadUrl{"udpmc:239.74.163.2:1:2", "too many ':' fields"}));

}  // namespace
}  // namespace pal::can
