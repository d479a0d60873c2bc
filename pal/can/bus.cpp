#include "pal/can/bus.hpp"

#include <mutex>

#include <fmt/format.h>

#include "pal/can/socketcan_bus.hpp"
#include "pal/can/udpmc_bus.hpp"
#include "pal/can/url.hpp"

namespace pal::can {
namespace {

std::mutex notice_mutex;
NoticeHandler notice_handler;

}  // namespace

void set_notice_handler(NoticeHandler handler) {
  std::lock_guard lock(notice_mutex);
  notice_handler = std::move(handler);
}

void notice(std::string_view text) {
  std::lock_guard lock(notice_mutex);
  if (notice_handler) notice_handler(text);
  else fmt::print(stderr, "pal::can: {}\n", text);
}

std::unique_ptr<Bus> open(std::string_view text) {
  const Url url = parse_url(text);
  switch (url.kind) {
    case Url::Kind::socketcan:
      return std::make_unique<SocketCanBus>(url.iface);
    case Url::Kind::udpmc:
      return std::make_unique<UdpmcBus>(url.group, url.port);
    case Url::Kind::automatic:
      break;
  }
  if (SocketCanBus::interface_exists(url.iface)) return std::make_unique<SocketCanBus>(url.iface);
  notice(fmt::format("auto: no CAN interface '{}' here, using udpmc:{}:{} (python-can udp_multicast) instead",
                     url.iface, url.group, url.port));
  return std::make_unique<UdpmcBus>(url.group, url.port);
}

}  // namespace pal::can
