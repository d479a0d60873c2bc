#pragma once
// can-utils' text forms: candump's output lines and cansend's frame syntax.
#include <string>
#include <string_view>

#include "pal/can/frame.hpp"

namespace pal::can {

// Formats frames exactly as candump 2020.11 does for one interface without options:
// "  vcan0  123   [4]  DE AD BE EF", "  vcan0  12345678   [0] ", "  vcan0  001   [2]  remote request".
// Like candump, once an extended frame was printed standard ids are indented to 8 columns.
class CandumpFormatter {
 public:
  explicit CandumpFormatter(std::string name) : name_(std::move(name)) {}
  std::string operator()(const Frame& f);
  // With "(seconds.micro) " in front, like candump -t a.
  std::string with_time(const Frame& f);

 private:
  std::string name_;
  bool indent_sff_ = false;
};

// cansend's <can_frame>: "123#DEADBEEF", "123#DE.AD.BE.EF", "12345678#00" (8 id digits:
// extended), "123#R", "123#R4" (remote, optional dlc), "20000080#..." (an 8-digit id with
// bit 29 set: error frame). Stricter than cansend: more than 8 data bytes, an odd number of
// hex digits or a standard id above 7FF are errors. CAN FD ("##") is not supported.
// Throws std::invalid_argument quoting the text and saying what is wrong.
Frame parse_cansend(std::string_view text);

// The inverse, in the canonical form (upper-case hex, no separators).
std::string to_cansend(const Frame& f);

}  // namespace pal::can
