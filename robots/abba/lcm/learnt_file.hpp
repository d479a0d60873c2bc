#pragma once
// The learnt-state file of a robot's network: written atomically and durably (temporary
// file, fsync, rename), and loaded at start with a corrupt file moved aside rather than
// silently overwritten by the next save.
#include <string>

#include "robots/abba/core/network.hpp"
#include "robots/abba/core/registry.hpp"

namespace abba::lcm {

// Writes text to path through path + ".tmp" and a rename; throws pal::Error naming the
// file and the system error.
void write_file_atomic(const std::string& path, const std::string& text);

// The name a corrupt file is renamed to: path + ".corrupt", or ".corrupt.1", ".corrupt.2",
// ... so that an earlier one is never replaced.
std::string corrupt_aside_name(const std::string& path);

// Loads path onto net when it exists; returns false when it does not. A file that cannot
// be read or does not fit the network is renamed aside and a pal::Error is thrown naming
// the file, the line and key where known, and where it was moved.
bool load_learnt_or_set_aside(Network& net, const std::string& path, const Registry& registry);

}  // namespace abba::lcm
