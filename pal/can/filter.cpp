#include "pal/can/filter.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "pal/can/hex.hpp"

namespace pal::can {

uint32_t raw_id(const Frame& f) {
  uint32_t id = f.id & (f.extended ? kEffMask : kSffMask);
  if (f.extended) id |= kEffFlag;
  if (f.remote) id |= kRtrFlag;
  return id;
}

bool matches(const Filter& filter, const Frame& f) {
  // Same normalisation as the kernel's can_rcv_list_find() (net/can/af_can.c).
  uint32_t mask = filter.can_mask & ~kErrFlag;
  uint32_t id = filter.can_id & ~kErrFlag;
  if ((mask & kEffFlag) && !(id & kEffFlag)) mask &= (kSffMask | kEffFlag | kRtrFlag);
  id &= mask;
  const bool hit = (raw_id(f) & mask) == id;
  return filter.inverted ? !hit : hit;
}

bool accepts(std::span<const Filter> filters, const Frame& f) {
  if (filters.empty() || f.error) return true;
  for (const Filter& filter : filters)
    if (matches(filter, f)) return true;
  return false;
}

Filter parse_filter(std::string_view text) {
  const auto sep = text.find_first_of(":~");
  if (sep == std::string_view::npos)
    throw std::invalid_argument(fmt::format("CAN filter '{}': expected ID:MASK or ID~MASK in hex", text));
  const std::string_view id_text = text.substr(0, sep);
  const std::string_view mask_text = text.substr(sep + 1);
  Filter f;
  auto id = parse_hex_u32(id_text);
  auto mask = parse_hex_u32(mask_text);
  if (!id) throw std::invalid_argument(fmt::format("CAN filter '{}': id '{}' is not a hex number of at most 8 digits", text, id_text));
  if (!mask) throw std::invalid_argument(fmt::format("CAN filter '{}': mask '{}' is not a hex number of at most 8 digits", text, mask_text));
  f.can_id = *id;
  f.can_mask = *mask;
  if (id_text.size() == 8) f.can_id |= kEffFlag;  // candump's rule for extended ids
  f.inverted = text[sep] == '~';
  return f;
}

std::string to_string(const Filter& f) {
  return fmt::format("{:X}{}{:X}", f.can_id, f.inverted ? '~' : ':', f.can_mask);
}

}  // namespace pal::can
