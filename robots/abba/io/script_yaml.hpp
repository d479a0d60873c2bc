#pragma once
// A scripted world's condition script: tick -> FD -> confidence, e.g.
// `{0: {HandEmpty: 1.0}, 12: {BoardInHand: 0.0}}`. Applied at step 1 of the tick it names.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "robots/abba/core/network.hpp"
#include "robots/abba/io/load_error.hpp"

namespace abba::io {

struct Script {
  std::map<std::uint64_t, std::vector<std::pair<FdId, double>>> at;
  // Sets the FDs the script names for the network's current tick (ticks() before update).
  void apply(Network& net) const;
};

// Names must be FDs of net that can be set (scripted FDs, timers).
Script load_script_file(const std::string& path, Network& net);
Script load_script_string(const std::string& text, Network& net, const std::string& file = "<string>");

}  // namespace abba::io
