#pragma once
// CAN bus URLs: "socketcan:IFACE", "udpmc[:GROUP[:PORT]]", "auto[:IFACE]".
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pal::can {

inline constexpr std::string_view kDefaultUdpmcGroup = "239.74.163.2";  // python-can's IPv4 default
inline constexpr uint16_t kDefaultUdpmcPort = 43113;
inline constexpr std::string_view kDefaultAutoInterface = "vcan0";

struct UrlError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct Url {
  enum class Kind { socketcan, udpmc, automatic };
  Kind kind = Kind::udpmc;
  std::string iface;                                // socketcan, automatic
  std::string group{kDefaultUdpmcGroup};            // udpmc, and automatic's fallback
  uint16_t port = kDefaultUdpmcPort;
  bool operator==(const Url&) const = default;
};

// Throws UrlError whose message quotes the URL, says what is wrong and shows the valid forms.
Url parse_url(std::string_view text);

std::string to_string(const Url& url);

}  // namespace pal::can
