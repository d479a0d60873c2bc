#pragma once
// The network's observable state in one plain struct (what ABBA_STATE carries).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace abba {

struct Snapshot {
  std::uint64_t tick = 0;  // ticks done
  std::uint64_t step = 0;  // spreading steps done
  double theta = 0.0;
  std::string active;  // "" when none
  std::vector<std::string> cm;
  std::vector<double> activation;
  std::vector<std::uint8_t> ready;
  std::vector<std::array<double, 6>> inputs;  // the six terms of the last step
  std::vector<std::string> fd;
  std::vector<double> confidence;
  struct Corr {
    std::int32_t cm;  // index into cm
    std::int32_t fd;  // index into fd
    double w;
  };
  std::vector<Corr> corr;          // non-zero correlations
  std::vector<std::string> goals;  // "X", "!X", with " (permanent)" where so
};

}  // namespace abba
