#pragma once
// A square test room with walls on its edges (inner faces 5 cm in from the edge) and
// whatever robots and extra YAML a test needs, so the geometry can be worked by hand.
#include <string>

#include "sim/world/scenario.hpp"

namespace cleaning::sim::test {

inline std::string roomYaml(double size, const std::string& extra) {
  const std::string s = std::to_string(size);
  return "name: room\nseed: 5\nfloor: [0, 0, " + s + ", " + s + "]\n" +
         "walls:\n"
         "  - {from: [0, 0], to: [" + s + ", 0]}\n"
         "  - {from: [" + s + ", 0], to: [" + s + ", " + s + "]}\n"
         "  - {from: [" + s + ", " + s + "], to: [0, " + s + "]}\n"
         "  - {from: [0, " + s + "], to: [0, 0]}\n" + extra;
}

inline Scenario room(double size, const std::string& extra) { return parseScenario(roomYaml(size, extra), "room.yaml"); }

inline std::string scenarioPath(const std::string& name) {
  return std::string(CLEANING_SOURCE_DIR) + "/config/scenarios/" + name;
}

}  // namespace cleaning::sim::test
