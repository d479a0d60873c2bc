#include "pal/can/url.hpp"

#include <arpa/inet.h>
#include <algorithm>
#include <net/if.h>

#include <fmt/format.h>

namespace pal::can {
namespace {

constexpr std::string_view kForms =
    "valid forms: socketcan:IFACE, udpmc, udpmc:GROUP, udpmc:GROUP:PORT, auto, auto:IFACE, "
    "auto:IFACE:GROUP:PORT";

[[noreturn]] void fail(std::string_view url, std::string_view what) {
  throw UrlError(fmt::format("CAN URL '{}': {} ({})", url, what, kForms));
}

void check_iface(std::string_view url, std::string_view iface) {
  if (iface.empty()) fail(url, "the interface name is empty");
  if (iface.size() >= IFNAMSIZ)
    fail(url, fmt::format("interface name '{}' is longer than {} characters", iface, IFNAMSIZ - 1));
  for (char c : iface)
    if (c == '/' || c == ':' || c <= ' ' || c == 0x7f)
      fail(url, fmt::format("interface name '{}' contains '{}', which Linux does not allow",
                            iface, c <= ' ' ? std::string("whitespace") : std::string(1, c)));
}

std::string check_group(std::string_view url, std::string_view group) {
  if (group.empty()) fail(url, "the multicast group is empty");
  const std::string g(group);
  in_addr a{};
  if (inet_pton(AF_INET, g.c_str(), &a) != 1)
    fail(url, fmt::format("'{}' is not an IPv4 address (dotted quad)", group));
  if (!IN_MULTICAST(ntohl(a.s_addr)))
    fail(url, fmt::format("'{}' is not a multicast address (224.0.0.0/4)", group));
  return g;
}

// "ff15::1", "[ff15::1]:43113": python-can accepts IPv6 groups; we keep to IPv4 on lo.
bool looks_like_ipv6(std::string_view rest) {
  if (!rest.empty() && rest.front() == '[') return true;
  const auto n = std::count(rest.begin(), rest.end(), ':');
  if (n < 2) return false;
  in6_addr a{};
  return inet_pton(AF_INET6, std::string(rest).c_str(), &a) == 1 ||
         inet_pton(AF_INET6, std::string(rest.substr(0, rest.rfind(':'))).c_str(), &a) == 1;
}

uint16_t check_port(std::string_view url, std::string_view port) {
  if (port.empty()) fail(url, "the port is empty");
  if (port.size() > 5) fail(url, fmt::format("port '{}' is not a number from 1 to 65535", port));
  unsigned v = 0;
  for (char c : port) {
    if (c < '0' || c > '9') fail(url, fmt::format("port '{}' is not a decimal number", port));
    v = v * 10 + static_cast<unsigned>(c - '0');
  }
  if (v == 0 || v > 65535) fail(url, fmt::format("port {} is outside 1..65535", v));
  return static_cast<uint16_t>(v);
}

}  // namespace

Url parse_url(std::string_view text) {
  if (text.empty()) fail(text, "the URL is empty");
  const auto colon = text.find(':');
  const std::string_view scheme = text.substr(0, colon);
  const bool has_rest = colon != std::string_view::npos;
  const std::string_view rest = has_rest ? text.substr(colon + 1) : std::string_view{};
  Url url;
  if (scheme == "socketcan") {
    if (!has_rest) fail(text, "socketcan needs an interface, e.g. socketcan:vcan0");
    url.kind = Url::Kind::socketcan;
    check_iface(text, rest);
    url.iface = rest;
  } else if (scheme == "auto") {
    // auto:IFACE[:GROUP:PORT]: the udpmc fallback may be given, so that two robots whose
    // interfaces are missing do not end up on the same udpmc bus.
    url.kind = Url::Kind::automatic;
    const auto c2 = has_rest ? rest.find(':') : std::string_view::npos;
    const std::string_view iface = has_rest ? rest.substr(0, c2) : kDefaultAutoInterface;
    check_iface(text, iface);
    url.iface = iface;
    if (c2 != std::string_view::npos) {
      const std::string_view fb = rest.substr(c2 + 1);
      const auto c3 = fb.find(':');
      if (c3 == std::string_view::npos) fail(text, "auto's udpmc fallback needs GROUP:PORT");
      url.group = check_group(text, fb.substr(0, c3));
      const std::string_view port = fb.substr(c3 + 1);
      if (port.find(':') != std::string_view::npos) fail(text, "too many ':' fields after auto");
      url.port = check_port(text, port);
    }
  } else if (scheme == "udpmc") {
    url.kind = Url::Kind::udpmc;
    if (has_rest) {
      if (looks_like_ipv6(rest)) fail(text, "IPv6 groups are not supported; use an IPv4 group in 224.0.0.0/4");
      const auto c2 = rest.find(':');
      url.group = check_group(text, rest.substr(0, c2));
      if (c2 != std::string_view::npos) {
        const std::string_view port = rest.substr(c2 + 1);
        if (port.find(':') != std::string_view::npos) fail(text, "too many ':' fields after udpmc");
        url.port = check_port(text, port);
      }
    }
  } else {
    fail(text, fmt::format("unknown bus type '{}'", scheme));
  }
  return url;
}

std::string to_string(const Url& url) {
  switch (url.kind) {
    case Url::Kind::socketcan: return "socketcan:" + url.iface;
    case Url::Kind::automatic:
      if (url.group == kDefaultUdpmcGroup && url.port == kDefaultUdpmcPort) return "auto:" + url.iface;
      return fmt::format("auto:{}:{}:{}", url.iface, url.group, url.port);
    case Url::Kind::udpmc: break;
  }
  return fmt::format("udpmc:{}:{}", url.group, url.port);
}

}  // namespace pal::can
