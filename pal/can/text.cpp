#include "pal/can/text.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "pal/can/filter.hpp"
#include "pal/can/hex.hpp"

namespace pal::can {
namespace {

[[noreturn]] void fail(std::string_view text, std::string_view what) {
  throw std::invalid_argument(fmt::format(
      "CAN frame '{}': {} (cansend syntax: ID#DATA, ID#R[LEN]; ID is 3 hex digits, or 8 for "
      "an extended id; DATA is 0..8 bytes in hex, optionally separated by '.')",
      text, what));
}

}  // namespace

std::string CandumpFormatter::operator()(const Frame& f) {
  std::string s = fmt::format("  {}  ", name_);
  if (f.error) s += fmt::format("{:08X}", (f.id & kErrMask) | kErrFlag);
  else if (f.extended) s += fmt::format("{:08X}", f.id & kEffMask);
  else s += fmt::format("{}{:03X}", indent_sff_ ? "     " : "", f.id & kSffMask);
  if (f.extended && !f.error) indent_sff_ = true;
  const int dlc = f.dlc > 8 ? 8 : f.dlc;
  s += fmt::format("   [{}] ", dlc);
  if (f.remote) return s + " remote request";
  for (int i = 0; i < dlc; ++i) s += fmt::format(" {:02X}", f.data[static_cast<size_t>(i)]);
  if (f.error) s += "   ERRORFRAME";
  return s;
}

std::string CandumpFormatter::with_time(const Frame& f) {
  const auto sec = static_cast<long long>(f.timestamp);
  const auto usec = static_cast<long long>((f.timestamp - static_cast<double>(sec)) * 1e6 + 0.5);
  return fmt::format(" ({}.{:06})", usec >= 1000000 ? sec + 1 : sec, usec % 1000000) + (*this)(f);
}

Frame parse_cansend(std::string_view text) {
  const auto hash = text.find('#');
  if (hash == std::string_view::npos) fail(text, "no '#' between id and data");
  const std::string_view id_text = text.substr(0, hash);
  std::string_view rest = text.substr(hash + 1);
  if (id_text.size() != 3 && id_text.size() != 8)
    fail(text, fmt::format("id '{}' has {} digits; use 3 (standard) or 8 (extended)", id_text, id_text.size()));
  const auto id = parse_hex_u32(id_text);
  if (!id) fail(text, fmt::format("id '{}' is not hex", id_text));
  Frame f;
  if (id_text.size() == 8) {
    f.error = (*id & kErrFlag) != 0;
    f.extended = true;
    f.id = *id & kEffMask;
    if ((*id & ~(kEffMask | kErrFlag)) != 0) fail(text, fmt::format("id {} sets bits above bit 29", id_text));
  } else {
    if (*id > kSffMask) fail(text, fmt::format("standard id {} is above 7FF", id_text));
    f.id = *id;
  }
  if (!rest.empty() && rest.front() == '#') fail(text, "CAN FD frames ('##') are not supported");
  if (!rest.empty() && (rest.front() == 'R' || rest.front() == 'r')) {
    if (f.error) fail(text, "an error frame cannot be a remote frame");
    f.remote = true;
    rest.remove_prefix(1);
    if (rest.size() > 1 || (rest.size() == 1 && (rest[0] < '0' || rest[0] > '8')))
      fail(text, fmt::format("remote frame length '{}' is not one digit 0..8", rest));
    f.dlc = rest.empty() ? 0 : static_cast<uint8_t>(rest[0] - '0');
    return f;
  }
  size_t n = 0;
  for (size_t i = 0; i < rest.size();) {
    if (rest[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= rest.size() || rest[i + 1] == '.') fail(text, "data has an odd number of hex digits");
    const int hi = hex_digit(rest[i]), lo = hex_digit(rest[i + 1]);
    if (hi < 0 || lo < 0) fail(text, fmt::format("'{}' in the data is not hex", rest.substr(i, 2)));
    if (n == 8) fail(text, "more than 8 data bytes");
    f.data[n++] = static_cast<uint8_t>(hi << 4 | lo);
    i += 2;
  }
  f.dlc = static_cast<uint8_t>(n);
  return f;
}

std::string to_cansend(const Frame& f) {
  std::string s = f.error ? fmt::format("{:08X}#", (f.id & kEffMask) | kErrFlag)
                  : f.extended ? fmt::format("{:08X}#", f.id & kEffMask)
                               : fmt::format("{:03X}#", f.id & kSffMask);
  if (f.remote) return s + fmt::format("R{}", f.dlc);
  for (int i = 0; i < f.dlc && i < 8; ++i) s += fmt::format("{:02X}", f.data[static_cast<size_t>(i)]);
  return s;
}

}  // namespace pal::can
