#pragma once
// Loads a network declared in YAML (the schema, extended with params tick_s and
// steps_per_tick, markers {name, fd}, and CM keys `finish`). Every error is a LoadError
// with the file, line, column and key.
#include <memory>
#include <string>

#include "robots/abba/core/network.hpp"
#include "robots/abba/core/registry.hpp"
#include "robots/abba/io/load_error.hpp"

namespace abba::io {

std::unique_ptr<Network> load_network_file(const std::string& path, const Registry& registry);
// `file` names the text in errors.
std::unique_ptr<Network> load_network_string(const std::string& text, const Registry& registry,
                                             const std::string& file = "<string>");

}  // namespace abba::io
