#pragma once
// Joh's controller without I/O: per control tick it takes the sensors, brings what vision
// and radio said up to date, runs one deterministic tick of its ABBA network and returns the
// command of the active CM. main.cpp feeds it from LCM and the motor bus; tests feed it
// directly.
#include <memory>
#include <optional>
#include <string>

#include "cleaning/vision_track_t.hpp"
#include "robots/abba/core/network.hpp"
#include "robots/abba/core/registry.hpp"
#include "robots/joh/blackboard.hpp"
#include "robots/joh/config.hpp"

namespace joh {

class Brain {
 public:
  // Loads the network file (errors name file:line:column and key).
  Brain(const JohConfig& cfg, const std::string& network_path);

  Command step(const Sensors& s);
  // A request to the vision server to track Flo, when one is due: at the start, and again
  // when vision is up but no pose of Flo has come for a while (the server restarted).
  std::optional<cleaning::vision_track_t> track_request();

  Perception& perception() { return bb_.per; }
  Blackboard& blackboard() { return bb_; }
  abba::Network& network() { return *net_; }
  const abba::Registry& registry() const { return registry_; }
  std::string active() const;  // "" when none

 private:
  Blackboard bb_;
  abba::Registry registry_;
  std::unique_ptr<abba::Network> net_;
  void detect_stuck();
  void detect_approach();
  double last_t_ = 0, scan_theta_ = 0;
  int closing_scans_ = 0;  // scans in a row with an echo closing (detect_approach)
  Pose last_odo_;
  bool have_last_ = false;
  double last_track_request_ = -1e9;
  bool requested_ = false;
};

}  // namespace joh
