#pragma once
// A network's learnt state as YAML (counts and correlations with 17 significant digits,
// so that saving and loading is exact). Saving writes a temporary file and renames it,
// so that a robot that saves periodically never leaves a half-written file.
#include <string>

#include "robots/abba/core/learnt_state.hpp"
#include "robots/abba/io/load_error.hpp"

namespace abba::io {

std::string learnt_state_to_yaml(const LearntState& state);
LearntState learnt_state_from_yaml(const std::string& text, const std::string& file = "<string>");

void save_learnt_file(const Network& net, const std::string& path);
// Applies the saved state onto net (built from the same declaration).
void load_learnt_file(Network& net, const std::string& path, const Registry& registry);

}  // namespace abba::io
